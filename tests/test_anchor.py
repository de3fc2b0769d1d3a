"""The anchor holds a phase's centre of mass at rest and leaves its internal motion alone."""
import numpy as np
import pytest

from conftest import case_from, still_water
from sphkit.simulation import Simulation


def stepped(anchored: bool):
    """Still water whose particles move at random about a mean of (0.3, -0.2) m/s, one after_step."""
    sim = Simulation(case_from(still_water(**({"anchor": {"phase": "water"}} if anchored else {}))))
    sim.setup()
    P = sim.particles
    water = P["mobile"] == 1
    rng = np.random.default_rng(7)
    P["u"][water] = rng.normal(0.0, 0.05, (water.sum(), 2)) + [0.3, -0.2]
    u0 = P["u"].copy()
    sim.after_step()
    return sim, water, u0


def test_the_anchor_removes_the_mean_velocity_and_nothing_else():
    """The water's momentum is zero after the step; every particle's velocity moved by the same
    vector, the mean it had (its motion relative to the others untouched); the impulse it
    reports is the momentum it took. Wrong input: without the anchor the mean stays."""
    sim, water, u0 = stepped(True)
    P = sim.particles
    m = P["m"][water]
    mean0 = (m[:, None] * u0[water]).sum(axis=0) / m.sum()
    assert np.abs((m[:, None] * P["u"][water]).sum(axis=0)).max() < 1e-14 * (m[:, None] * np.abs(u0[water])).sum()
    np.testing.assert_allclose(u0[water] - P["u"][water], np.broadcast_to(mean0, (water.sum(), 2)), rtol=1e-12)
    assert np.array_equal(P["u"][~water], u0[~water])
    impulse = sim.diagnostics()["anchor_impulse"]["value"]
    assert impulse == pytest.approx(np.linalg.norm(m.sum() * mean0), rel=1e-12)
    free, water, u0 = stepped(False)
    np.testing.assert_array_equal(free.particles["u"][water], u0[water])
