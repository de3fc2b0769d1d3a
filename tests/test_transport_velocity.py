"""Transport velocity: a background pressure that orders a disordered lattice through the
advection alone, without moving the fluid."""
import numpy as np
import pytest

from conftest import case_from
from sphkit.kernels import evaluate
from sphkit.simulation import Simulation


def shepard_spread(sim) -> float:
    """Standard deviation of sum_b V_b W_ab (self included) over the periodic unit box."""
    P = sim.particles
    x = P["x"]
    d = x[:, None, :] - x[None, :, :]
    d -= np.round(d)
    w, _ = evaluate(np.linalg.norm(d, axis=2), "cubic_spline", 2, sim.h)
    return float((w * (P["m"] / P["rho"])[None, :]).sum(axis=1).std())


def disordered_box(transport: bool, steps: int = 150, **tv) -> tuple[float, float, Simulation]:
    raw = {"name": "tv_box", "dimension": 2,
           "domain": {"lo": [0, 0], "hi": [1, 1], "periodic": [True, True]},
           "resolution": {"nx": 16, "kernel": "cubic_spline"},
           "phases": {"fluid": {"rho0": 1.0, "sound_speed": 10.0}},
           "bodies": [{"shape": "box", "lo": [0, 0], "hi": [1, 1], "phase": "fluid"}],
           "physics": {"continuity": {"delta": 0.0}, **({"transport_velocity": tv} if transport else {})},
           "time": {"t_end": 1.0, "max_steps": steps}, "output": {"snapshots": 1, "pictures": 0}}
    sim = Simulation(case_from(raw))
    sim.setup()
    rng = np.random.default_rng(7)
    P = sim.particles
    P["x"][:] = (P["x"] + rng.uniform(-0.15, 0.15, P["x"].shape) / 16) % 1.0
    sim.reorder()
    sim.evaluate()
    before = shepard_spread(sim)
    for _ in range(steps):
        sim.advance(1.0)
    return before, shepard_spread(sim), sim


@pytest.mark.parametrize("transport", [True, False])
def test_the_transport_velocity_orders_a_disordered_lattice(transport):
    before, after, sim = disordered_box(transport)
    P = sim.particles
    assert before > 0.01  # the jitter is a real disorder (the lattice's spread is 0 to round-off)
    if transport:
        assert after < 0.1 * before  # measured 0.013 of it after 150 steps
    else:  # nothing moves a fluid at rest at its reference density
        assert after == pytest.approx(before, rel=1e-9)
    assert np.abs(P["u"]).max() == 0.0  # the particles move, the fluid stays at rest
    assert P["m"].sum() == pytest.approx(1.0, rel=1e-12)
