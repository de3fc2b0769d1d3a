"""The static-drop probe on synthetic histories that follow a known law: it must read the law it
was given as exact, and a drop that follows the law of a thinner gas as wrong against rho_0."""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from sphkit_plugins.probes.static_drop import StaticDrop, StaticDropConfig, law_s

R0, R_L, D, RHO_L, RHO_G0, Y_S = 5.0e-5, 1.25e-4, 1.0e-5, 684.0, 1.25, 0.893


def probe_with_history(rho_followed: float, rho_simulated: float) -> tuple[StaticDrop, SimpleNamespace]:
    """A probe whose samples follow the 2D law with K from rho_followed, the gas reading
    rho_simulated throughout."""
    probe = StaticDrop(StaticDropConfig(liquid="liquid", gas="gas", r_L=R_L))
    probe.sphere, probe.r0, probe.D = False, R0, D
    K = rho_followed * D / RHO_L * math.log(1.0 / (1.0 - Y_S))
    t = np.linspace(0.0, 0.02, 401)
    s = law_s(4.0 * K * t / R0 ** 2, R_L / R0)
    probe.samples = [(ti, si, Y_S, rho_simulated) for ti, si in zip(t, s)]
    sim = SimpleNamespace(scene=SimpleNamespace(phases={"liquid": {"rho0": RHO_L}, "gas": {"rho0": RHO_G0}}))
    return probe, sim


def test_a_drop_on_its_law_reads_exact_against_both_references():
    probe, sim = probe_with_history(RHO_G0, RHO_G0)
    m = probe.diagnostics(sim)
    assert m["r2_error"]["error"] < 1e-6
    assert m["r2_error_rho0"]["error"] < 1e-6
    assert m["gas_density_ratio"]["value"] == pytest.approx(1.0)


def test_a_thinner_gas_is_exact_against_its_own_density_and_wrong_against_rho0():
    """The law at 0.9 rho_0 is the answer for a gas the run left 10 % thin; against the posed
    problem (rho_0) that drop evaporates too slowly, by more than the 3 % tolerance."""
    probe, sim = probe_with_history(0.9 * RHO_G0, 0.9 * RHO_G0)
    m = probe.diagnostics(sim)
    assert m["r2_error"]["error"] < 1e-6
    assert m["r2_error_rho0"]["error"] > 0.03
    assert m["r2_error_rho0"]["value"] > m["r2_error_rho0"]["reference"]  # too slow: more liquid left
    assert m["gas_density_ratio"]["value"] == pytest.approx(0.9)
