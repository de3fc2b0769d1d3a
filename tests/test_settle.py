"""The settled start (`time.settle_steps`, sphkit.settle): particles relaxed at rest before t = 0."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import CASES, case_from, run_raw
from sphkit.case import load_raw
from sphkit.settle import settled_plan


def oscillating_drop(nx: int, t_end: float, settle: int = 0) -> dict:
    """The water drop of cases/drop_oscillation.yaml (Wendland C2, the kernel that does not pair)."""
    return load_raw(CASES / "drop_oscillation.yaml",
                    [f"resolution.nx={nx}", "resolution.kernel=wendland_c2", f"time.t_end={t_end}",
                     f"time.settle_steps={settle}", "output.pictures=0", "output.snapshots=1"])


def test_settling_moves_the_particles_and_evaluates_the_bodies_there():
    """After settling the drop's particles have moved off the lattice, the imposed potential flow
    u = U0 (x, -y) / R is the body's expression at the settled positions (not the lattice ones),
    the particle count is the same and the liquid holds the pressure it found (above the gas's)."""
    plan = case_from(oscillating_drop(16, 1e-4))
    settled = settled_plan(plan, 300, 0.02)
    x0, x1 = plan.layout.x, settled.layout.x
    assert x1.shape == x0.shape
    moved = np.linalg.norm(x1 - x0, axis=1) / plan.case.dx
    assert moved.max() > 0.02                                   # the surface moved
    drop = settled.layout.body == 1
    U0, R = plan.case.parameters["U0"], plan.case.parameters["R"]
    u = settled.layout.initial["u"][drop]
    assert np.allclose(u[:, 0], U0 * x1[drop, 0] / R, rtol=0, atol=1e-15)
    assert np.allclose(u[:, 1], -U0 * x1[drop, 1] / R, rtol=0, atol=1e-15)
    assert not np.allclose(u[:, 0], U0 * x0[drop, 0] / R, rtol=0, atol=1e-9)
    p = settled.layout.initial["p"]
    inner = drop & (np.linalg.norm(x1, axis=1) < 0.5 * R)
    assert p[inner].mean() > p[~drop].mean()                    # a jump found while settling


def test_a_settled_start_does_not_release_the_lattice_cut_energy(tmp_path):
    """The drop cut from a lattice at a uniform pressure releases energy in its first steps: its
    kinetic energy over the first 290 steps (8 per D, Wendland C2) peaks at 2.07x the imposed one;
    settled for 2000 steps, at 1.00x (it never exceeds its start; 1.11x at 15 per D over 500 steps).
    The probes start at t = 0: they do not see the settling steps."""
    def peak_ratio(settle: int) -> float:
        res = run_raw(oscillating_drop(16, 1.5e-4, settle), tmp_path / f"s{settle}")
        import h5py
        with h5py.File(res.out_dir / "result.h5", "r") as f:
            t = f["series/drop_oscillation/t"][:]
            ke = f["series/drop_oscillation/drop_kinetic_energy"][:]
        assert t[0] == 0.0
        return float(ke.max() / ke[0])

    lattice, settled = peak_ratio(0), peak_ratio(2000)
    assert lattice > 1.8
    assert settled < 1.1


def test_settling_steps_are_validated():
    with pytest.raises(Exception, match="settle_steps"):
        case_from(load_raw(CASES / "drop_oscillation.yaml", ["time.settle_steps=-1"]))
