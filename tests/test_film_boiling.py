"""The sub-grid vapour film: its pressure and vapour against the lubrication formulas, its mass
balance, and when a scene turns it on."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from conftest import case_from, pair_list, run_raw
from sphkit.case import load_raw
from sphkit_plugins.physics.film_boiling import carried_particles, film_forces, release_vapour

CASES = Path(__file__).resolve().parents[1] / "cases" / "drop_impact"
DX = 2.0e-6
K_V, MU_V, RHO_V, H_V, T_B, T_W = 0.03, 1.0e-5, 3.0, 3.1e5, 372.0, 523.0


def row(x0: float, count: int, delta: float) -> np.ndarray:
    """`count` particles side by side, their film `delta` thick (centres at dx/2 + delta)."""
    return np.column_stack([x0 + DX * np.arange(count), np.full(count, 0.5 * DX + delta)])


def test_film_pressure_is_the_squeeze_film_parabola_of_each_footprint():
    delta = 0.3 * DX
    # two footprints (9 and 5 particles) 6 dx apart, and one particle well above the film
    x = np.vstack([row(0.0, 9, delta), row(14 * DX, 5, delta), [[3 * DX, 5 * DX]]])
    phase = np.zeros(len(x), np.int64)
    mobile = np.ones(len(x), np.int64)
    idx = carried_particles(x, phase, mobile, 0, 0.0, DX)
    assert sorted(idx) == list(range(14))  # the particle 5 dx up is not carried
    m = np.full(len(x), 700.0 * DX * DX)
    dudt, mdot = np.zeros_like(x), np.zeros(len(x))
    collapsed, thinnest, stiff = film_forces(idx, x, m, T_W, T_B, H_V, K_V, MU_V, RHO_V, 0.0, DX, 0.02,
                                             dudt, mdot)
    assert collapsed == 0 and thinnest == pytest.approx(delta) and stiff > 0
    flux = K_V * (T_W - T_B) / (H_V * delta)
    for members in (np.arange(9), np.arange(9, 14)):
        xs = x[members, 0]
        xc, L = 0.5 * (xs.min() + xs.max()), 0.5 * (np.ptp(xs) + DX)
        p = 6 * MU_V * flux * (L ** 2 - (xs - xc) ** 2) / (RHO_V * delta ** 3)
        np.testing.assert_allclose(dudt[members, 1] * m[members], p * DX, rtol=1e-12)
    np.testing.assert_allclose(mdot[:14], flux * DX, rtol=1e-12)
    # the wider footprint carries more per particle at its centre (p ~ L^2)
    assert dudt[4, 1] > 2 * dudt[11, 1]


def test_a_collapsed_film_is_counted_and_its_pressure_held():
    x = row(0.0, 5, 0.0)  # sitting on the wall: no film
    idx = carried_particles(x, np.zeros(5, np.int64), np.ones(5, np.int64), 0, 0.0, DX)
    dudt, mdot = np.zeros_like(x), np.zeros(5)
    collapsed, thinnest, _ = film_forces(idx, x, np.ones(5), T_W, T_B, H_V, K_V, MU_V, RHO_V, 0.0, DX,
                                         0.02, dudt, mdot)
    assert collapsed == 5 and thinnest == pytest.approx(0.02 * DX)
    assert np.all(np.isfinite(dudt))


def test_the_film_vapour_goes_to_the_gas_neighbours_and_no_mass_is_lost():
    rng = np.random.default_rng(3)
    n = 40
    phase = np.where(np.arange(n) < 10, 0, 1)  # 10 liquid, 30 gas
    offsets = np.arange(0, 6 * n + 1, 6)
    nb = rng.integers(0, n, size=6 * n)
    w = rng.random(6 * n)
    m = rng.random(n) + 0.5
    rho, Y = np.full(n, 1.2), rng.random(n) * 0.5
    mdot = np.where(phase == 0, 1e-3, 0.0)
    dm, drho, dY = np.zeros(n), np.zeros(n), np.zeros(n)
    release_vapour(np.arange(10), mdot, offsets, nb, w, phase, np.array([False, True]), m, rho, Y, dm, drho, dY)
    assert abs(dm.sum()) < 1e-17
    assert np.all(dm[:10] <= 0) and dm[10:].sum() > 0
    gas = phase == 1
    np.testing.assert_allclose(drho[gas], rho[gas] * dm[gas] / m[gas])
    np.testing.assert_allclose(dY[gas], (1 - Y[gas]) * dm[gas] / m[gas])


@pytest.mark.parametrize("name, active", [("hot_5ms.yaml", True), ("cold_5ms.yaml", False)])
def test_the_film_is_on_only_above_the_leidenfrost_temperature(name, active):
    """The same film section on the 250 C wall (above T_L = 200 C) and the 50 C wall."""
    raw = load_raw(CASES / name)
    raw["physics"]["film_boiling"] = {"T_leidenfrost": 473.15}
    on = {d.name: d for d in case_from(raw, CASES).decisions}
    assert on["film_boiling"].active is active
    if not active:
        assert "Leidenfrost" in on["film_boiling"].reason and "323.15" in on["film_boiling"].reason


def contact_run(tmp_path, film: bool):
    """The 5 m/s impact on the 250 C wall at 8 per D, to 0.8 D/U (touchdown at 0.14 D/U)."""
    raw = load_raw(CASES / "hot_5ms.yaml", ["resolution.dx=6.25e-6", "time.t_end=8.0e-6", "output.pictures=0",
                                            "output.snapshots=1", "analysis.impact_outcome.every=5"])
    if not film:
        del raw["physics"]["film_boiling"]
    return run_raw(raw, tmp_path / ("film" if film else "bare"), CASES)


@pytest.mark.slow  # two impacts at 8 per D: about 60 s of CPU with their compilation
def test_the_film_keeps_the_drop_off_the_hot_wall_and_without_it_the_drop_touches(tmp_path):
    with_film, bare = contact_run(tmp_path, True), contact_run(tmp_path, False)
    for res in (with_film, bare):
        assert res.summary["status"] == "completed"
        assert res.metrics["mass_conservation"]["error"] < 1e-13
    m, b = with_film.metrics, bare.metrics
    assert m["film_carried_max"]["value"] >= 5  # the drop's underside rode on the film
    assert m["outcome_family"]["value"] == "film" and m["outcome_contact_max"]["value"] < 3
    assert m["outcome_gap_min"]["value"] > 0.1  # its lowest particles stayed above the wall's dx/2
    assert b["outcome_family"]["value"] == "contact" and b["outcome_contact_max"]["value"] >= 5
    # the wall heat flow series: the film insulates (measured 324 W/m at the end, wetted 787 W/m)
    film_h = with_film.sim.physics["impact_outcome"].history
    bare_h = bare.sim.physics["impact_outcome"].history
    assert all(np.isfinite(s.wall_heat) and s.wall_heat >= 0.0 for s in film_h[1:] + bare_h[1:])
    assert bare_h[-1].wall_heat > 1.5 * film_h[-1].wall_heat
    thin = np.array([s.film_thinnest for s in film_h])
    assert np.nanmin(thin) >= 0.02 - 1e-12 and np.isfinite(thin).sum() > len(thin) // 2  # delta_min
    assert all(np.isnan(s.film_thinnest) for s in bare_h)


def test_summation_density_next_to_a_wall_counts_the_walls_volume():
    """Gas at rest on a wall with the summation density: the first layers keep rho_0 (within
    1 %); without the walls' share of the kernel they read 24 % low (measured)."""
    from sphkit.simulation import Simulation

    raw = load_raw(Path(__file__).resolve().parents[1] / "cases" / "heated_wall_2d.yaml",
                   ["physics.continuity.summation=[air]"])
    sim = Simulation(case_from(raw))
    sim.setup()
    sim.evaluate()
    P = sim.particles
    near = (P["mobile"] == 1) & (P["x"][:, 1] < 1.0 * sim.dx)
    rho0 = sim.phases["rho0"][0]
    assert near.sum() > 10
    assert np.max(np.abs(P["rho"][near] / rho0 - 1.0)) < 0.01


def void_scene(gap: float):
    """A liquid block (8 rows x 24 columns) `gap` dx above its lattice place on a 4-layer wall, at
    a uniform pressure: (x, m, rho, p, phase, mobile, V_wall, rho_wall, offsets, idx, rij, f, a_of, h)."""
    from sphkit.kernels import CUBIC_SPLINE, w_and_f
    cols = DX * np.arange(24)
    liquid = np.array([[c, (0.5 + gap + i) * DX] for i in range(8) for c in cols])
    wall = np.array([[c, -(0.5 + j) * DX] for j in range(4) for c in cols])
    x = np.vstack([liquid, wall])
    n, nl = len(x), len(liquid)
    mobile = np.r_[np.ones(nl, np.int64), np.zeros(n - nl, np.int64)]
    phase = np.zeros(n, np.int64)
    rho = np.full(n, 690.0)
    m = np.where(mobile == 1, 690.0 * DX * DX, 0.0)
    p = np.full(n, 1.5e4)
    V_wall = np.where(mobile == 0, DX * DX, 0.0)
    rho_wall = np.full((n, 1), 690.0)
    h = 1.3 * DX
    offsets, idx, r = pair_list(x, 2.0 * h)
    a_of = np.repeat(np.arange(n), np.diff(offsets))
    rij = x[a_of] - x[idx]
    f = np.array([w_and_f(rr, CUBIC_SPLINE, 2, h)[1] for rr in r])
    return x, m, rho, p, phase, mobile, V_wall, rho_wall, offsets, idx, rij, f, a_of, h


def momentum_pressure_force(x, m, rho, p, phase, mobile, V_wall, rho_wall, idx, rij, r, f, a_of):
    """Vertical pressure acceleration of each particle from the momentum plugin's own Hu & Adams
    pair functions (fluid-fluid and fluid-wall, no viscosity, no gravity)."""
    from sphkit_plugins.physics.momentum import hu_adams, hu_adams_wall
    n = len(x)
    u = np.zeros((n, 2))
    zero, g = np.zeros(1), np.zeros(2)
    out = np.zeros(n)
    for k, (a, b) in enumerate(zip(a_of, idx)):
        if not mobile[a]:
            continue
        args = (a, b, r[k], f[k], rij[k, 0], rij[k, 1], 0.0, 2, 1.3 * DX, u)
        if mobile[b]:
            acc = hu_adams(*args, m, rho, p, phase, zero, np.ones(1), np.zeros(1, np.int64), 0.0, 0.0, 0.0, False)
        else:
            acc = hu_adams_wall(*args, u, m, rho, p, phase, zero, np.ones(1), np.full(1, 690.0), g,
                                V_wall, rho_wall, 0.0, 0.0, True)
        out[a] += acc[1]
    return out


def test_the_void_under_a_carried_liquid_does_not_pull_it_to_the_wall():
    """The Hu & Adams force of a uniform pressure pulls a liquid block 0.3 dx above its lattice
    place down into the gap (the space a vapour film would fill); the film's void support cancels
    that pull on every particle it acts on, and a block at its lattice place gets (almost) none."""
    from sphkit_plugins.physics.film_boiling import support_void
    totals = {}
    for gap in (0.3, 0.0):
        x, m, rho, p, phase, mobile, V_wall, rho_wall, offsets, idx, rij, f, a_of, h = void_scene(gap)
        r = np.linalg.norm(rij, axis=1)
        pull = momentum_pressure_force(x, m, rho, p, phase, mobile, V_wall, rho_wall, idx, rij, r, f, a_of)
        dudt = np.zeros_like(x)
        reach = 2.0 * h - 0.5 * DX
        totals[gap] = support_void(x, m, rho, p, phase, mobile, 0, np.full(1, 690.0), V_wall, rho_wall,
                                   offsets, idx, rij, f, 0.0, reach, dudt)
        inner = (mobile == 1) & (x[:, 0] > 4 * DX) & (x[:, 0] < 19 * DX)  # away from the block's sides
        bottom = inner & (x[:, 1] < (1.0 + gap) * DX)
        if gap > 0.0:
            assert np.all(pull[bottom] < 0.0)  # the bottom row is pulled toward the wall
            acted = inner & (dudt[:, 1] > 0.0)
            assert bottom[acted].any() and not np.any(dudt[inner & (x[:, 1] >= reach), 1])
            np.testing.assert_allclose(pull[acted] + dudt[acted, 1], 0.0, atol=1e-9 * np.abs(pull[bottom]).max())
    # at its lattice place the block's kernel is full: the support is a few per cent of the gap's
    assert abs(totals[0.0]) < 0.05 * totals[0.3]


def test_the_void_support_leaves_a_particle_in_tension_alone_under_tension_control():
    """With the momentum plugin's tension control (`tension: tic`) a particle below zero pressure
    feels no uniform-pressure force, so there is no pull into the void to cancel: the support
    adds nothing to it. Without the control it cancels the (then outward) push as before."""
    from sphkit_plugins.physics.film_boiling import support_void
    x, m, rho, p, phase, mobile, V_wall, rho_wall, offsets, idx, rij, f, a_of, h = void_scene(0.3)
    p = np.full_like(p, -1.0e4)
    reach = 2.0 * h - 0.5 * DX
    added = {}
    for control in (False, True):
        dudt = np.zeros_like(x)
        support_void(x, m, rho, p, phase, mobile, 0, np.full(1, 690.0), V_wall, rho_wall,
                     offsets, idx, rij, f, 0.0, reach, dudt, control)
        added[control] = np.abs(dudt[:, 1]).max()
    assert added[False] > 0.0 and added[True] == 0.0
