"""Axisymmetric runs (dimension: axisymmetric): schema, ring masses, mirror particles, the hoop
terms, and the drop at rest against the Laplace jump 2 sigma / R (docs/axisymmetric.md)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import case_from, run_case_file, run_raw
from sphkit.axisymmetric import GHOST
from sphkit.case import CaseError
from sphkit.simulation import Simulation


def axi_box(**over) -> dict:
    """A single-phase liquid in r in [0, 5e-5], z periodic, a wall at r = 5e-5."""
    raw = {
        "name": "axi_box", "dimension": "axisymmetric",
        "parameters": {"G": 100.0},
        "domain": {"lo": [0.0, -5e-5], "hi": [5e-5, 5e-5], "periodic": [False, True]},
        "resolution": {"nx": 20, "kernel": "cubic_spline"},
        "phases": {"liquid": {"rho0": 700.0, "mu": 5e-4, "sound_speed": 10.0, "p_background": 1000.0}},
        "bodies": [{"shape": "box", "lo": [0.0, -5e-5], "hi": [5e-5, 5e-5], "phase": "liquid"},
                   {"shape": "box", "role": "wall", "lo": [5e-5, -5e-5], "hi": [6.5e-5, 5e-5]}],
        "physics": {"continuity": {"delta": 0.0}},
        "time": {"t_end": 1e-6},
        "output": {"snapshots": 1, "pictures": 0},
    }
    raw.update(over)
    return raw


def started(raw: dict) -> Simulation:
    sim = Simulation(case_from(raw))
    sim.setup()
    sim.reorder()
    sim.evaluate()
    return sim


@pytest.mark.parametrize("change, field", [
    ({"domain": {"lo": [1e-6, -5e-5], "hi": [5e-5, 5e-5]}}, "domain.lo.0"),
    ({"domain": {"lo": [0.0, -5e-5], "hi": [5e-5, 5e-5], "periodic": [True, False]}}, "domain.periodic.0"),
])
def test_the_axis_is_the_domains_lower_r_bound(change, field):
    with pytest.raises(CaseError, match=field):
        case_from(axi_box(**change))


def test_a_sphere_sits_on_the_axis_and_planar_only_physics_is_refused():
    raw = axi_box()
    raw["bodies"].append({"shape": "sphere", "center": [1e-5, 0.0], "radius": 1e-5, "phase": "liquid"})
    with pytest.raises(CaseError, match="bodies.2.center"):
        case_from(raw)
    raw = axi_box(physics={"shifting": {}})  # no axisymmetric form yet
    with pytest.raises(ValueError, match="physics.shifting has no axisymmetric form"):
        case_from(raw)


def test_conduction_has_the_cylindrical_laplacian():
    """T = T0 + A r^2: the cylindrical Laplacian is 4 A, the planar sums alone give 2 A (so
    without the hoop term this test reads 50 % low)."""
    raw = axi_box()
    raw["phases"]["liquid"].update(kappa=0.6, cp=4000.0)
    raw["bodies"][0]["temperature"] = "300 + 1e10*x*x"
    sim = started(raw)
    P = sim.particles
    x = P["x"]
    inner = (P["mobile"] == 1) & (x[:, 0] < 3e-5) & (np.abs(x[:, 1]) < 4e-5)
    alpha = 0.6 / (P["rho"][inner] * 4000.0)
    rel = P.rate("T")[inner] / (4 * 1e10 * alpha)
    assert np.max(np.abs(rel - 1.0)) < 0.03


def test_vapour_diffusion_has_the_cylindrical_laplacian():
    """Y = 0.01 + A r^2 in a gas that carries vapour: dY/dt = 4 D A (the planar sums alone give
    2 D A, so without the hoop term this test reads 50 % low)."""
    raw = axi_box()
    raw["phases"] = {"gas": {"rho0": 1.2, "mu": 1.8e-5, "sound_speed": 10.0, "p_background": 100.0,
                             "D_vapour": 2e-5}}
    raw["bodies"][0].update(phase="gas", fields={"Y": "0.01 + 1e8*x*x"})
    sim = started(raw)
    assert "species" in {p.name for p in sim.plan.physics}
    P = sim.particles
    x = P["x"]
    inner = (P["mobile"] == 1) & (x[:, 0] < 3e-5) & (np.abs(x[:, 1]) < 4e-5)
    rel = P.rate("Y")[inner] / (4 * 1e8 * 2e-5)
    assert np.max(np.abs(rel - 1.0)) < 0.03


def test_a_vapour_cloud_spreads_as_a_sphere_not_a_cylinder(tmp_path):
    """A Gaussian vapour cloud on the axis, Y = exp(-(r^2 + z^2)/s0^2), in gas at rest, to
    4 D t = s0^2: the 3D solution (s0^2/(s0^2 + 4 D t))^(3/2) exp(-rho^2/(s0^2 + 4 D t)); a
    cylinder's (exponent 1, what the planar sums alone model) is the plausible wrong answer.
    rms over the cloud (rho^2 < 4 (s0^2 + 4 D t)), measured: 1.2e-2 / 2.7e-3 / 4.6e-4 at 10 / 20 /
    40 particles across r in [0, 5 s0] (the cylinder's law 4.4e-2 / 5.0e-2 / 5.2e-2 away); the test
    runs 20."""
    D, s0 = 2e-5, 1e-5
    t = s0 * s0 / (4 * D)
    raw = axi_box(time={"t_end": t})
    raw["phases"] = {"gas": {"rho0": 1.2, "mu": 1.8e-5, "sound_speed": 10.0, "p_background": 100.0,
                             "D_vapour": D}}
    raw["bodies"][0].update(phase="gas", fields={"Y": f"exp(-(x*x + y*y)/{s0 * s0!r})"})
    sim = run_raw(raw, tmp_path / "out").sim
    P = sim.particles
    fluid = P["mobile"] == 1
    x, Y = P["x"][fluid], P["Y"][fluid]
    assert sim.t == pytest.approx(t, rel=1e-9)
    s2 = s0 * s0 + 4 * D * t
    rho2 = x[:, 0] ** 2 + x[:, 1] ** 2
    cloud = rho2 < 4 * s2  # the cloud, not the far field where every law reads 0
    def law(exponent):
        return (s0 * s0 / s2) ** exponent * np.exp(-rho2[cloud] / s2)
    sphere = np.sqrt(np.mean((Y[cloud] - law(1.5)) ** 2))
    cylinder = np.sqrt(np.mean((Y[cloud] - law(1.0)) ** 2))
    print(f"rms error against the sphere's law {sphere:.2e}, the cylinder's {cylinder:.2e}")
    assert sphere < 0.01 and cylinder > 4 * sphere


def test_ring_masses_planar_masses_and_mirror_particles():
    sim = started(axi_box(bodies=[{"shape": "box", "lo": [0.0, -5e-5], "hi": [5e-5, 5e-5], "phase": "liquid",
                                   "velocity": ["G*x", "-2*G*y"]},
                                  axi_box()["bodies"][1]]))
    P, dx = sim.particles, sim.dx
    real = P["mobile"] == 1
    r = P["x"][real, 0]
    assert np.allclose(P["m"][real], 2 * math.pi * r * 700.0 * dx * dx, rtol=1e-12)
    assert np.allclose(P["m_planar"][real], 700.0 * dx * dx, rtol=1e-12)
    ghost = P["mobile"] == GHOST
    assert ghost.sum() == np.sum(real & (P["x"][:, 0] < sim.axis.select))
    orig = sim.axis.orig
    assert np.array_equal(P["x"][ghost, 0], -P["x"][orig, 0])
    assert np.array_equal(P["x"][ghost, 1], P["x"][orig, 1])
    assert np.array_equal(P["u"][ghost, 0], -P["u"][orig, 0])      # u_r -> -u_r
    assert np.array_equal(P["u"][ghost, 1], P["u"][orig, 1])
    # every pass that reads m gets the planar masses
    texts = [p.source_text for ps in sim.loops.passes.values() for p in ps]
    assert any("F_m_planar" in t for t in texts) and not any("F_m," in t or "F_m)" in t for t in texts)


def test_divergence_free_flow_keeps_its_density():
    """u = (G r, -2 G z) is divergence-free in 3D only with the hoop term u_r / r: its planar
    divergence is -G, so without the hoop term the rate reads rho G (rel = 1, 50 x the
    tolerance)."""
    sim = started(axi_box(bodies=[{"shape": "box", "lo": [0.0, -5e-5], "hi": [5e-5, 5e-5], "phase": "liquid",
                                   "velocity": ["G*x", "-2*G*y"]},
                                  axi_box()["bodies"][1]]))
    P = sim.particles
    x = P["x"]
    inner = (P["mobile"] == 1) & (x[:, 0] < 3e-5) & (np.abs(x[:, 1]) < 2e-5)  # away from wall and wrap
    rel = P.rate("rho")[inner] / (P["rho"][inner] * 100.0)
    assert np.max(np.abs(rel)) < 0.02


def test_pictures_are_mirrored_about_the_axis(tmp_path):
    from sphkit.output.pictures import _Mirrored, snapshot
    sim = started(axi_box())
    P = sim.particles
    view = _Mirrored(P)
    real = P["mobile"] != GHOST
    assert view["x"].shape[0] == 2 * real.sum()                  # each particle once per side
    assert np.array_equal(np.sort(view["x"][:, 0]), np.sort(np.concatenate([P["x"][real, 0], -P["x"][real, 0]])))
    snapshot(tmp_path / "p.png", P, ["liquid"], 0.0, "speed", sim.dx, axisymmetric=True)
    assert (tmp_path / "p.png").stat().st_size > 1000


def test_uniform_liquid_stays_at_rest_and_no_particle_crosses_the_axis(tmp_path):
    res = run_raw(axi_box(time={"t_end": 5e-6}), tmp_path / "rest")
    P = res.sim.particles
    real = P["mobile"] == 1
    assert res.summary["status"] == "completed" and res.summary["axis_reflections"] == 0
    assert np.max(np.abs(P["u"][real])) < 1e-10
    assert np.min(P["x"][real, 0]) > 0


def _rest(tmp_path, name, *sets):
    return run_case_file("drop_at_rest_axisymmetric.yaml", tmp_path / name, "resolution.nx=10",
                         "time.t_end=7.2e-5", "output.snapshots=1", *sets)


def test_drop_at_rest_finds_the_laplace_jump_of_a_sphere(tmp_path):
    """The coarse resolution (10 per D, 3 capillary times, from a uniform pressure): the jump
    (mean over the second half) against 2 sigma / R within 5 % (measured 1.5 %; at 10 t_c it
    reads 6.6 %, docs/axisymmetric.md), no particle across the axis or out of the drop, the
    spurious speed in the drop (its largest, averaged over the second half) below 1e-2 sigma/mu
    (measured 5.8e-3; the 1e-3 goal is not met here).
    Without the azimuthal curvature the same tolerance fails (the slow test below)."""
    res = _rest(tmp_path, "hoop")
    m, s = res.metrics, res.summary
    assert s["status"] == "completed"
    assert s["axis_reflections"] == 0 and m["escaped_particles"]["value"] == 0
    assert np.min(res.sim.particles["x"][res.sim.particles["mobile"] == 1, 0]) > 0
    assert m["pressure_jump"]["error"] < 0.05
    assert m["spurious_speed_drop"]["value"] < 1e-2


@pytest.mark.slow
def test_the_jump_check_fails_without_the_azimuthal_curvature(tmp_path):
    """The check of the check above (-m slow, for the suite's five minutes): without -n_r/r the
    drop settles near sigma / R and the 5 % tolerance fails (measured 52 % low)."""
    off = _rest(tmp_path, "no_hoop", "physics.surface_tension.hoop_curvature=false").metrics
    assert off["pressure_jump"]["error"] > 0.40


def jittered(raw: dict, amplitude: float, seed: int) -> Simulation:
    """A set-up simulation whose real particles are moved by up to amplitude dx (kept at r > 0);
    the caller reorders it (which selects the mirror particles again)."""
    sim = Simulation(case_from(raw))
    sim.setup()
    P = sim.particles
    real = P["mobile"] == 1
    rng = np.random.default_rng(seed)
    P["x"][real] += amplitude * sim.dx * rng.uniform(-1, 1, (int(real.sum()), 2))
    P["x"][real, 0] = np.abs(P["x"][real, 0])
    return sim


@pytest.mark.parametrize("form, conserved", [("ring", True), ("planar", False)])
def test_the_ring_pressure_force_conserves_axial_momentum(form, conserved):
    """The ring form's pair forces 2 pi r_a m_a a_a are antisymmetric per pair, so sum m u_z
    (ring masses) is conserved to round-off on any arrangement of particles away from the axis
    (pairs with mirror particles are not: their weight r_a + r_b takes the mirror's r < 0, see
    docs/axisymmetric.md); the planar gradient on ring particles is not (the failing case)."""
    raw = axi_box(physics={"continuity": {"delta": 0.0},
                           "momentum": {"pressure_form": "volume_product", "axisymmetric_pressure": form}})
    raw["phases"]["liquid"]["mu"] = 0.0
    # a hollow cylinder, r from 1.5e-5 (beyond the mirror particles' reach), no wall: fluid pairs only
    raw["bodies"] = [{"shape": "box", "lo": [1.5e-5, -5e-5], "hi": [5e-5, 5e-5], "phase": "liquid"}]
    sim = jittered(raw, 0.2, seed=3)
    P = sim.particles
    real = P["mobile"] == 1
    P["rho"][real] *= 1.0 + 0.01 * np.random.default_rng(4).uniform(-1, 1, int(real.sum()))
    sim.reorder()
    sim.evaluate()
    real = P["mobile"] == 1
    force_z = P["m"][real] * P.rate("u")[real, 1]
    imbalance = abs(force_z.sum()) / np.abs(force_z).sum()
    assert not np.any(P["mobile"] == GHOST)
    assert (imbalance < 1e-12) if conserved else (imbalance > 1e-5), imbalance  # measured 3e-17 / 1.1e-4


def test_a_checkpoint_brings_back_which_particle_each_mirror_copies(tmp_path):
    """After a reorder the mirror rows copy other rows than at setup; a restored run must
    refresh them from the same originals (without the axis state in the checkpoint a fresh
    simulation keeps its setup's indices and its reflection count 0)."""
    from sphkit import checkpoint
    raw = axi_box()
    sim = jittered(raw, 0.3, seed=5)
    P = sim.particles
    sim.reorder()
    sim.axis.reflections = 3
    checkpoint.save(tmp_path / "c.pkl", sim, "case", {})
    fresh = Simulation(case_from(raw))
    fresh.setup()
    assert not np.array_equal(fresh.axis.orig, sim.axis.orig)  # what the checkpoint must carry
    checkpoint.restore(fresh, checkpoint.load(tmp_path / "c.pkl", "case"))
    assert np.array_equal(fresh.axis.orig, sim.axis.orig) and fresh.axis.first == sim.axis.first
    assert fresh.axis.reflections == 3
    fresh.axis.refresh(fresh.particles)
    assert np.array_equal(fresh.particles["x"], P["x"])


def test_an_evaporating_sphere_conserves_its_ring_masses(tmp_path):
    """cases/static_drop_axisymmetric.yaml (n-heptane sphere in nitrogen, vaporization, split and
    merge, the outlet) at 4 particles per r_0 for 0.1 ms: the transfer moves ring mass from liquid
    to gas to round-off (a mirror particle's mass refreshed with the planar masses it gives: with
    the mirrors' mass one step behind, 7e-5 of the transfer was unbalanced); splits and merges
    conserve mass and momentum; no particle crosses the axis; m/m_r is read with the planar mass
    (a ring mass grows with r, and read alone it would split every ring far from the axis)."""
    res = run_case_file("static_drop_axisymmetric.yaml", tmp_path, "resolution.nx=12",
                        "time.t_end=1.0e-4", "output.snapshots=1")
    assert res.summary["status"] == "completed"
    m = res.metrics
    assert m["mass_conservation"]["value"] < 1e-12
    assert m["split_merge_mass_change"]["value"] < 1e-12
    assert m["split_merge_momentum_change"]["value"] < 1e-12
    assert res.summary["axis_reflections"] == 0
    assert 0.0 < m["evaporated_fraction"]["value"] < 0.05
    assert m["mass_ratio_max_liquid"]["value"] < 1.5 and m["mass_ratio_min_liquid"]["value"] > 0.4


def test_the_sphere_law_tends_to_the_d2_law_and_has_the_finite_domain_rate():
    """The probe's sphere law: r_s^2 = r_0^2 - 2 K t as r_L -> infinity, and at r_L = 2.5 r_0 the
    rate d s/d(2Kt/r_0^2) = -1/(1 - (r_0/r_L) s^(1/2)) at s = 1 (finite differences)."""
    from sphkit_plugins.probes.static_drop import law_s, sphere_lhs

    assert law_s(np.array([0.3]), 1e9, sphere_lhs)[0] == pytest.approx(0.7, abs=1e-8)
    eps = 1e-6
    slope = (law_s(np.array([eps]), 2.5, sphere_lhs)[0] - 1.0) / eps
    assert slope == pytest.approx(-1.0 / (1.0 - 1.0 / 2.5), rel=1e-4)


def test_the_axisymmetric_impact_spreads_as_clanets_drop(tmp_path):
    """The main job's impact as a sphere (cases/drop_impact_axisymmetric.yaml) at 8 per D to
    1.2 D/U: it completes with the drop in one piece and nothing in the floor, and its beta_max
    is within 10 % of Clanet's 0.9 We^(1/4) = 1.48 (measured 1.465 at 0.85 D/U; 1.354 / 1.357 at
    16 / 24 per D, and 1.266 / 1.237 in two more realisations at 24 per D, one pulled up the axis:
    docs/axisymmetric.md; this is a check that the scene runs and spreads, not a convergence). The wrong input: the default pressure form (the planar gradient
    with the blended hoop divergence) goes unstable at this scene's background pressure (at
    6 us, gas on the axis above the drop)."""
    res = run_case_file("drop_impact_axisymmetric.yaml", tmp_path / "ring", "resolution.dx=6.25e-6",
                        "time.t_end=3.0e-5", "output.snapshots=1")
    m, P = res.metrics, res.sim.particles
    assert res.summary["status"] == "completed"
    assert m["beta_max_clanet"]["error"] < 0.10
    assert m["detached_particles_max"]["value"] <= 2
    assert np.min(P["x"][P["mobile"] == 1, 1]) > 0.0
    planar = run_case_file("drop_impact_axisymmetric.yaml", tmp_path / "planar", "resolution.dx=6.25e-6",
                           "time.t_end=3.0e-5", "output.snapshots=1",
                           "physics.momentum.axisymmetric_pressure=planar", "physics.continuity.axis_blend=2")
    assert planar.summary["status"] == "unstable"
