"""Splitting and merging: conservation, placement, the noise they leave, when the plugin is on."""
import h5py
import numpy as np
import pytest

from conftest import case_from, run_raw
from sphkit.case import CaseError
from sphkit.plan import format_plan
from sphkit.simulation import Simulation

RHO0, C, CP = 1000.0, 10.0, 4180.0


def box(n: int = 16, p_frac: float = 0.0, heat: bool = False, **split_merge) -> dict:
    """A periodic 2D unit box of one liquid; p_frac: background pressure / (rho0 c^2);
    heat: a temperature gradient and a shear flow (T, cp in the run)."""
    phase = {"rho0": RHO0, "sound_speed": C, "p_background": p_frac * RHO0 * C ** 2}
    body = {"shape": "box", "lo": [0, 0], "hi": [1, 1], "phase": "liquid"}
    if heat:
        phase.update(kappa=0.6, cp=CP)
        body.update(temperature="300 + 10*x", velocity=["sin(2*pi*y)", "0.5*cos(2*pi*x)"])
    return {"name": "split_merge_box", "dimension": 2,
            "domain": {"lo": [0, 0], "hi": [1, 1], "periodic": [True, True]},
            "resolution": {"nx": n, "kernel": "cubic_spline"},
            "phases": {"liquid": phase}, "bodies": [body],
            "physics": {"split_merge": split_merge},
            "time": {"t_end": 1.0}, "output": {"snapshots": 1, "pictures": 0}}


def simulation(raw: dict) -> Simulation:
    sim = Simulation(case_from(raw))
    sim.setup()
    return sim


def totals(P) -> tuple[float, np.ndarray, float]:
    """Mass, momentum, energy sum m (cp T + u^2/2)."""
    m, u = P["m"], P["u"]
    return m.sum(), (m[:, None] * u).sum(axis=0), float(np.sum(m * (CP * P["T"] + 0.5 * (u * u).sum(axis=1))))


def min_distance(x: np.ndarray, length: float = 1.0) -> float:
    """Smallest pair distance by minimum image (periodic unit box)."""
    d = x[:, None, :] - x[None, :, :]
    d -= length * np.round(d / length)
    r = np.sqrt((d * d).sum(axis=2))
    np.fill_diagonal(r, np.inf)
    return float(r.min())


def test_split_and_merge_conserve_mass_momentum_energy():
    """Nonuniform u and T; every 37th particle at 2.0 m_r (splits), every 41st at 0.3 m_r
    (merges; none within 2h of another light one, so each merges with a normal neighbour), rho
    kept (the volume m/rho follows the mass). One pass of the plugin conserves mass, momentum
    and sum m (cp T + u^2/2) to round-off (the merge KE goes to heat), changes the count by
    splits - merges and leaves every m/m_r in [gamma_min, gamma_max]."""
    sim = simulation(box(heat=True))
    P = sim.particles
    rng = np.random.default_rng(7)
    P["u"][:] += rng.normal(0.0, 0.2, P["u"].shape)
    P["T"][:] += rng.normal(0.0, 5.0, P.n)
    m_r = RHO0 * sim.dx ** 2
    heavy = np.arange(0, P.n, 37)
    light = np.setdiff1d(np.arange(5, P.n, 41), heavy)
    P["m"][heavy] = 2.0 * m_r
    P["m"][light] = 0.3 * m_r
    m0, p0, e0 = totals(P)
    n0 = P.n
    sm = sim.physics["split_merge"]
    sm.after_step(sim)
    P = sim.particles
    m1, p1, e1 = totals(P)
    assert (sm.splits, sm.merges) == (heavy.size, light.size)
    assert P.n == n0 + heavy.size - light.size
    assert abs(m1 - m0) / m0 < 1e-12
    assert np.linalg.norm(p1 - p0) / np.sum(P["m"] * np.linalg.norm(P["u"], axis=1)) < 1e-12
    assert abs(e1 - e0) / e0 < 1e-12
    g = P["m"] / m_r
    assert g.min() >= sm.config.gamma_min and g.max() <= sm.config.gamma_max
    assert np.unique(P["id"]).size == P.n  # the daughters got fresh ids
    # a merge that kept the heavier velocity would lose momentum: the check above can fail
    assert sm.worst["mass"] < 1e-12 and sm.worst["momentum"] < 1e-12 and sm.worst["energy"] < 1e-12


def test_merge_kinetic_energy_goes_to_heat():
    """Two light particles with opposite velocities: the merged one is at rest and warmer by
    dKE / (m cp)."""
    sim = simulation(box(n=12, heat=True))
    P = sim.particles
    m_r = RHO0 * sim.dx ** 2
    P["u"][:] = 0.0
    P["T"][:] = 300.0
    a, b = 0, 1  # neighbours along x on the lattice
    P["m"][[a, b]] = 0.3 * m_r
    P["u"][a, 0], P["u"][b, 0] = 2.0, -2.0
    sim.physics["split_merge"].after_step(sim)
    P = sim.particles
    dke = 0.5 * (0.3 * m_r) ** 2 / (0.6 * m_r) * 16.0
    merged = np.flatnonzero(np.isclose(P["m"], 0.6 * m_r))
    assert merged.size == 1
    assert np.allclose(P["u"][merged], 0.0, atol=1e-14)
    assert P["T"][merged[0]] == pytest.approx(300.0 + dke / (0.6 * m_r * CP), rel=1e-12)


def test_daughters_do_not_overlap():
    """A 4 x 4 block of adjacent particles at 1.6 m_r splits at once: the closest two fluid
    particles are measured 0.59 dx apart with the default 8 directions (0.37 dx with one
    hashed direction, 0.43 dx with separation 0.4, 0.025 dx with daughters almost on top of
    each other, separation 0.01); asserted > 0.45 dx."""
    sim = simulation(box(n=16))
    P = sim.particles
    x = P["x"]
    block = np.flatnonzero((np.abs(x[:, 0] - 0.5) < 0.13) & (np.abs(x[:, 1] - 0.5) < 0.13))
    assert block.size == 16
    P["m"][block] = 1.6 * RHO0 * sim.dx ** 2
    sim.physics["split_merge"].after_step(sim)
    assert sim.particles.n == 16 * 16 + 16
    assert min_distance(sim.particles["x"]) > 0.45 * sim.dx


def test_split_directions_are_reproducible():
    """The same state split twice gives the same positions (a hash of id and step)."""
    out = []
    for _ in range(2):
        sim = simulation(box(n=12))
        sim.particles["m"][::7] = 1.6 * RHO0 * sim.dx ** 2
        sim.physics["split_merge"].after_step(sim)
        out.append(sim.particles["x"].copy())
    assert np.array_equal(out[0], out[1])


def noise(factor: float, spread: float = 0.0, steps: int = 100, p_frac: float = 0.03,
          **split_merge) -> tuple[float, float]:
    """A periodic liquid box at rest (16 x 16, c = 10 m/s, background pressure p_r = p_frac
    rho0 c^2, the level of the drop cases: 3 rho U^2 with c = 10 U) is a uniform equilibrium
    (max |u| stays 1e-14 c). Between two steps every particle is set to m/m_r = factor (+-
    spread, random: an irregular merge pairing) with rho = rho0 and the plugin runs once: all
    of them split (factor > gamma_max) or merge (< gamma_min). Returns max |u| / (p_r /
    (rho0 c)) and max |p - p_r| / p_r over the next `steps` steps."""
    sim = simulation(box(n=16, p_frac=p_frac, **split_merge))
    sim.advance(1.0)
    P = sim.particles
    rng = np.random.default_rng(3)
    P["m"][:] = (factor + spread * rng.uniform(-1.0, 1.0, P.n)) * RHO0 * sim.dx ** 2
    sim.physics["split_merge"].after_step(sim)
    p_r = p_frac * RHO0 * C ** 2
    u_max = dp_max = 0.0
    for _ in range(steps):
        sim.advance(1.0)
        P = sim.particles
        u_max = max(u_max, float(np.abs(P["u"]).max()))
        dp_max = max(dp_max, float(np.abs(P["p"] - p_r).max()))
    return u_max / (p_r / (RHO0 * C)), dp_max / p_r


def test_noise_after_splits_at_rest():
    """Every particle splits (2.0 m_r). Measured over the next 100 steps (0.16 s, 26 h/c):
    max |u| = 0.37 p_r/(rho0 c), max |p - p_r| = 0.18 p_r (at 1.55, 1.85, 2.05 m_r with
    gamma_max 1.5, 1.8, 2.0: 0.33/0.09, 0.35/0.12, 0.30/0.12: independent of gamma_max);
    asserted at 2x. Daughters that land next to neighbours fail it: one hashed direction
    (directions=1) gives 0.80 / 0.53, separation 0.4 gives 0.88 / 0.59. Daughters on top of
    each other (separation 0.01) leave less noise (0.12 / 0.009) but clump: the overlap test
    catches that. With p_r = 0 a split at rest leaves none (u = 0, p = 0 stay exact)."""
    u, p = noise(factor=2.0)
    assert u < 0.75 and p < 0.35


def test_noise_after_merges_at_rest():
    """Every particle merges (0.25-0.35 m_r, random: an irregular pairing; with equal masses
    the lattice pairs regularly and no noise appears). Measured over the next 100 steps: max |u|
    = 1.25 p_r/(rho0 c), max |p - p_r| = 1.14 p_r -- a merge leaves a hole: 3-6x the noise of
    a split (gamma_min 0.3: 1.19 / 1.11, 0.5: 1.38 / 1.21); asserted at 2x."""
    u, p = noise(factor=0.3, spread=0.05)
    assert u < 2.5 and p < 2.3


def test_isothermal_single_phase_does_not_split_or_merge(case_raw):
    for name in ("taylor_green.yaml", "dam_break.yaml"):
        plan = case_from(case_raw(name))
        assert "split_merge" not in {p.name for p in plan.physics}
        reason = next(d.reason for d in plan.decisions if d.name == "split_merge")
        assert reason.startswith("particle masses do not change")


def test_evaporating_pair_turns_it_on(case_raw):
    """iso-octane (h_v from the material) in air (D_vapour): off while no body has a temperature
    (nothing evaporates), on with one, and `sphkit check` says why."""
    raw = case_raw("drop_in_gas_rest.yaml")
    assert "split_merge" not in {p.name for p in case_from(raw).physics}
    for body in raw["bodies"]:
        body["temperature"] = 293.15
    plan = case_from(raw)
    assert "split_merge" in {p.name for p in plan.physics}
    assert "phase change moves mass (liquid evaporates into gas)" in format_plan(plan)
    raw.setdefault("physics", {})["phase_change"] = {"enabled": False}   # nothing moves mass then
    plan = case_from(raw)
    assert "split_merge" not in {p.name for p in plan.physics}
    assert "physics.phase_change.enabled: false" in format_plan(plan)


def test_gamma_min_must_be_below_half_gamma_max():
    with pytest.raises(CaseError, match=r"gamma_max / 2"):
        case_from(box(gamma_max=1.5, gamma_min=0.8))


def test_hdf5_run_with_changing_particle_count(tmp_path):
    """A block at 1.6 m_r splits at the first step: snapshots hold 144 then 153 particles,
    each listed in the XDMF sidecar with its own count."""
    raw = box(n=12)
    raw["bodies"].append({"shape": "box", "lo": [0.3, 0.3], "hi": [0.55, 0.55], "phase": "liquid",
                          "fields": {"m": f"1.6*{RHO0}*(1/12)**2"}})
    raw["time"]["t_end"] = 0.01
    raw["output"]["snapshots"] = 2
    res = run_raw(raw, tmp_path / "out")
    with h5py.File(tmp_path / "out" / "result.h5") as f:
        counts = [int(g.attrs["n"]) for g in f["snapshots"].values()]
        assert [f["snapshots"][k]["x"].shape[0] for k in f["snapshots"]] == counts
    splits = int(res.metrics["split_merge_splits"]["value"])
    assert splits > 0 and counts == [144, 144 + splits, 144 + splits]
    xdmf = (tmp_path / "out" / "result.xdmf").read_text()
    assert f'NumberOfElements="{144 + splits}"' in xdmf and 'NumberOfElements="144"' in xdmf
    assert res.metrics["split_merge_mass_change"]["value"] < 1e-12
    assert res.metrics["mass_ratio_max_liquid"]["value"] <= 1.5
