"""Taylor-Green vortex: the error against the analytic decay, its convergence, conservation."""
import numpy as np
import pytest

from conftest import run_case_file, run_raw


def tg(case_raw, nx, t_end, **extra):
    return case_raw("taylor_green.yaml", resolution__nx=nx, time__t_end=t_end,
                    output__pictures=0, output__snapshots=1, **extra)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    return {nx: run_case_file("taylor_green.yaml", tmp_path_factory.mktemp(f"tg{nx}"),
                              f"resolution.nx={nx}", "time.t_end=0.3", "output.snapshots=1")
            for nx in (16, 32)}


def test_error_against_analytic_decay(runs):
    m = runs[32].metrics
    assert m["l1_speed"]["error"] < 0.02          # measured 0.006 (PySPH EDAC: 0.02-0.06)
    assert m["max_speed_decay"]["error"] < 0.02
    assert m["ke_decay_rate"]["error"] < 0.05
    assert m["ke_decay_rate"]["reference"] == pytest.approx(-16 * np.pi ** 2 * 0.01)


def test_error_falls_with_resolution(runs):
    assert runs[32].metrics["l1_speed"]["error"] < runs[16].metrics["l1_speed"]["error"]


def test_momentum_is_conserved_without_shifting(case_raw, tmp_path):
    raw = tg(case_raw, 16, 0.05, physics__shifting__enabled=False)
    res = run_raw(raw, tmp_path / "out")
    P = res.sim.particles
    total = (P["m"][:, None] * P["u"]).sum(axis=0)
    scale = (P["m"] * np.linalg.norm(P["u"], axis=1)).sum()
    assert np.abs(total).max() < 1e-12 * scale
    assert P["m"].sum() == pytest.approx(1.0, rel=1e-12)
