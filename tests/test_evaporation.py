"""Evaporation: the Stefan tube against the seed's flux, mass bookkeeping to round-off, the
latent-heat sink, the boiling point, a fluid with no data file, and scenes that must not pay."""
import numpy as np
import pytest

from conftest import case_from, run_case_file, run_raw
from sphkit.materials import vapour_mass_fraction
from sphkit.simulation import Simulation


def fluid_mass(sim) -> float:
    P = sim.particles
    return float(P["m"][P["mobile"] == 1].sum())


@pytest.fixture(scope="module")
def stefan(tmp_path_factory):
    return run_case_file("stefan.yaml", tmp_path_factory.mktemp("stefan") / "out")


def test_stefan_steady_flux_within_one_percent(stefan):
    """Water into air at 20 C, 40 particles per H: measured 0.81 % (1.99 % at 20, 0.10 % at 80)."""
    m = stefan.metrics
    assert m["stefan_flux"]["error"] < 0.01
    assert m["Y_s"]["value"] == pytest.approx(0.01652, rel=1e-3)  # Clausius-Clapeyron at 293.15 K


def test_stefan_mass_is_bookkept_to_round_off(stefan, case_raw):
    """Liquid + gas + what left through the outlet: the transfer, splits and the outlet create or
    destroy nothing (each checked on its own, and the sum)."""
    sim, m = stefan.sim, stefan.metrics
    raw = case_raw("stefan.yaml")
    start = Simulation(case_from(raw))
    initial = fluid_mass(start)
    final = fluid_mass(sim) + m["outflow_mass"]["value"]
    assert abs(final - initial) / initial < 1e-12
    assert m["mass_conservation"]["error"] < 1e-13      # the transfer term: antisymmetric pairs
    assert m["split_merge_mass_change"]["error"] < 1e-13
    assert m["split_merge_splits"]["value"] >= 1        # the first gas particles did split
    # what the liquid lost is the flux integrated over the approach from the parabolic start:
    # J (t + sum_odd 8 H^2/(n^4 pi^4 D)) = J (t + H^2/(12 D)), per unit area (1D masses are kg/m^2)
    J, H, D = m["stefan_flux"]["reference"], m["tube_height"]["value"], 2.0e-5
    P = start.particles
    liquid0 = float(P["m"][(P["phase"] == 0) & (P["mobile"] == 1)].sum())
    expected = J * (sim.t + H ** 2 / (12 * D)) / liquid0
    assert m["evaporated_fraction"]["value"] == pytest.approx(expected, rel=0.03)


@pytest.mark.slow  # a check of the check (-m slow, for the suite's five minutes)
def test_stefan_probe_tells_the_interface_offset(tmp_path):
    """Liquid particles that hold Y_s on their centres put the interface dx/2 too deep: the probe
    sees it (20 per H: measured 4.9 %, against 1.8 % with the mirrored value)."""
    held = run_case_file("stefan.yaml", tmp_path / "held", "resolution.nx=35",
                         "physics.phase_change.interface_value=held")
    assert held.metrics["stefan_flux"]["error"] > 0.03


def test_stefan_with_coolprop_water(tmp_path):
    """20 per H: measured 1.72 % (0.84 / 0.43 % at 40 / 80: benchmarks/evaporation.py)."""
    res = run_case_file("stefan.yaml", tmp_path / "cp", "resolution.nx=35", "materials.backend=coolprop",
                        "parameters.Y_s0=0.01449")
    assert res.metrics["stefan_flux"]["error"] < 0.025
    assert res.metrics["Y_s"]["value"] == pytest.approx(0.01449, rel=5e-3)


def ethanol_tube(case_raw) -> dict:
    """The Stefan tube with ethanol from CoolProp, 20 per H, to 0.75 H^2/D."""
    raw = case_raw("stefan.yaml")
    raw["materials"] = {"liquid": {"fluid": "ethanol", "backend": "coolprop"},
                        "gas": {"fluid": "air", "backend": "coolprop"}}
    raw["phases"]["gas"]["D_vapour"] = 1.2e-5  # ethanol in air at 20 C (Lugg 1968: 1.19e-5 m^2/s)
    raw["parameters"]["Y_s0"] = 0.0892
    raw["time"]["t_end"] = 0.25                # 0.75 H^2 / D: the transient is below 0.1 %
    raw["resolution"]["nx"] = 35
    raw["output"]["pictures"] = 0
    return raw


def test_ethanol_evaporates_on_coolprop_without_a_data_file(case_raw, tmp_path):
    """Ethanol has no file in materials/: CoolProp gives its properties and saturation curve.
    Its Stefan flow is 6x water's, and the outlet lets it out: the tube's gas stays at rho_0
    (measured 1.0037 rho_0; with the buffer at rho_0 and the volume m/rho_0, the wrong input,
    the buffer pushed back as hard as the tube's excess pressure pushed out and the gas compressed
    by the vapour's whole mass, 1.060 rho_0 at 0.25 s, 1.10 at 0.33 s: docs/evaporation.md)."""
    res = run_raw(ethanol_tube(case_raw), tmp_path / "ethanol")
    mats = res.sim.case.resolved_materials
    p_sat, _ = mats["liquid"].saturation.at(293.15)
    expected = vapour_mass_fraction(p_sat[0], 101325.0, mats["liquid"].properties["M"], mats["gas"].properties["M"])
    assert res.metrics["Y_s"]["value"] == pytest.approx(expected, rel=1e-6)
    assert 0.085 < expected < 0.095             # p_sat(20 C) = 5.8 kPa
    # 20 per H; measured 0.47 % (0.86 / 0.43 % at 40 / 80 per H to 0.33 s; B = 0.093)
    assert res.metrics["stefan_flux"]["error"] < 0.02
    assert abs(res.metrics["gas_density_ratio"]["value"] - 1.0) < 0.015
    assert res.metrics["outflow_particles"]["value"] >= 1
    raw = ethanol_tube(case_raw)
    raw["physics"]["open_boundary"]["outlet_volume"] = "rho0"
    raw["time"]["t_end"] = 0.15                # it compresses steadily: 1.030 by 0.15 s, 1.060 by 0.25 (the free buffer: 1.0007)
    wrong = run_raw(raw, tmp_path / "rho0")
    assert wrong.metrics["gas_density_ratio"]["value"] > 1.015


def evaporating_pair_1d(T: float, latent: bool, n: int = 60) -> dict:
    """Water and air side by side in 1D at temperature T, no conduction, closed by walls."""
    return {
        "name": "evaporating_pair", "dimension": 1,
        "domain": {"lo": [-1.0e-3], "hi": [2.0e-3]},
        "resolution": {"nx": n, "h_over_dx": 1.3, "kernel": "cubic_spline"},
        "materials": {"pair": "water/air"},
        "phases": {"liquid": {"sound_speed": 1.0, "p_background": 1.0},
                   "gas": {"sound_speed": 1.0, "p_background": 1.0}},
        "bodies": [
            {"name": "bottom", "shape": "box", "role": "wall", "lo": [-1.3e-3], "hi": [-1.0e-3]},
            {"name": "top", "shape": "box", "role": "wall", "lo": [2.0e-3], "hi": [2.3e-3]},
            {"name": "water", "shape": "box", "lo": [-1.0e-3], "hi": [0.0], "phase": "liquid", "temperature": T},
            {"name": "air", "shape": "box", "lo": [0.0], "hi": [2.0e-3], "phase": "gas", "temperature": T,
             "fields": {"Y": 0.0}},
        ],
        "physics": {"phase_change": {"latent_heat": latent}, "surface_tension": {"enabled": False},
                    "momentum": {"interface_repulsion": 0.0}},
        "time": {"t_end": 0.02},
        "output": {"snapshots": 1, "pictures": 0},
    }


def test_latent_heat_cools_the_liquid_by_h_v_per_kilogram(tmp_path):
    """With no conduction, the liquid's sensible heat falls by h_v times the mass it lost."""
    res = run_raw(evaporating_pair_1d(330.0, latent=True), tmp_path / "latent")
    sim = res.sim
    P = sim.particles
    liquid = (P["phase"] == sim.phases.names.index("liquid")) & (P["mobile"] == 1)
    cp, h_v = sim.phases["cp"][0], sim.physics["phase_change"].table.at(330.0)[1][0]
    sensible = float(np.sum(P["m"][liquid] * cp * (P["T"][liquid] - 330.0)))
    lost = res.metrics["evaporated_fraction"]["value"] * sim.physics["phase_change"].liquid_mass0
    assert lost > 0 and P["T"][liquid].min() < 330.0 - 1e-3  # it evaporated and cooled
    assert sensible / (-h_v * lost) == pytest.approx(1.0, abs=0.02)


def test_at_the_boiling_point_no_mass_goes_negative(tmp_path):
    """Y_s = 1 at T_B: the transfer is limited by its dt limit, Y stays in [0, 1], m > 0."""
    res = run_raw(evaporating_pair_1d(375.0, latent=False) | {"time": {"t_end": 2e-3}}, tmp_path / "boil")
    P = res.sim.particles
    fluid = P["mobile"] == 1
    assert res.summary["status"] == "completed"
    assert P["m"][fluid].min() > 0.0
    assert P["Y"][fluid].min() >= 0.0 and P["Y"][fluid].max() <= 1.0
    assert res.metrics["mass_conservation"]["error"] < 1e-13


@pytest.mark.parametrize("name", ["taylor_green.yaml", "drop_impact.yaml"])
def test_scenes_without_evaporation_allocate_nothing_for_it(case_raw, name):
    """An isothermal case (single-phase or a drop in air) has no mass rate, vapour or saturation."""
    plan = case_from(case_raw(name))
    fields = {f.name: f for f in plan.fields}
    assert "Y" not in fields and "Y_s" not in fields
    assert not (fields.get("m") and fields["m"].integrated)
    on = {d.name: d for d in plan.decisions}
    assert not on["phase_change"].active and not on["split_merge"].active and not on["species"].active
    if name == "drop_impact.yaml":
        assert "no body sets a temperature" in on["phase_change"].reason


def test_a_temperature_makes_the_drop_evaporate(case_raw):
    """The same drop impact with temperatures: phase change, species and splitting switch on."""
    raw = case_raw("drop_impact.yaml")
    for body in raw["bodies"]:
        if body.get("role") != "wall":
            body["temperature"] = 293.15
    plan = case_from(raw)
    on = {d.name: d.active for d in plan.decisions}
    assert on["phase_change"] and on["species"] and on["split_merge"]
    fields = {f.name: f for f in plan.fields}
    assert fields["m"].integrated and "Y_s" in fields


def test_evaporating_drop_in_hot_gas_runs(tmp_path):
    """Heat, latent heat, surface tension, splitting and the outlet together, 320 steps through
    reorders (a stale region mask once put NaN into the drop's temperature here)."""
    res = run_case_file("evaporating_drop.yaml", tmp_path / "drop", "resolution.nx=24", "time.t_end=1e-5",
                        "output.snapshots=1")
    P, m = res.sim.particles, res.metrics
    assert res.summary["status"] == "completed" and res.summary["steps"] > 250
    assert np.isfinite(P["T"]).all() and np.isfinite(P["u"]).all()
    liquid = (P["phase"] == 0) & (P["mobile"] == 1)
    assert 299.0 < P["T"][liquid].min() and P["T"][liquid].max() < 600.0
    assert m["mass_conservation"]["error"] < 1e-13 and m["evaporated_fraction"]["value"] > 0


@pytest.mark.parametrize("loss", ["volume", "density"])
def test_evaporating_liquid_loses_volume_or_density_as_configured(loss):
    """`phase_change.liquid_loss`: a liquid particle that loses mass keeps its density (volume)
    or its volume m/rho (density: drho/dt = rho (dm/dt)/m, the gas's own rule mirrored). At rest
    and uniform only the transfer moves rho, so the two rates tell the choice apart."""
    raw = evaporating_pair_1d(360.0, latent=False)
    raw["physics"]["phase_change"]["liquid_loss"] = loss
    sim = Simulation(case_from(raw))
    sim.setup()
    sim.evaluate()
    P = sim.particles
    liquid = (P["phase"] == sim.phases.names.index("liquid")) & (P["mobile"] == 1)
    losing = liquid & (P.rate("m") < 0)
    assert losing.sum() >= 2                                        # the interface particles
    rel_m = P.rate("m")[losing] / P["m"][losing]
    rel_rho = P.rate("rho")[losing] / P["rho"][losing]
    if loss == "volume":
        assert np.abs(rel_rho).max() < 1e-12 * np.abs(rel_m).max()
    else:
        np.testing.assert_allclose(rel_rho, rel_m, rtol=1e-12)


@pytest.mark.slow  # the run without the term compiles its own loops (about 40 s): kept out of the five-minute suite
def test_vapour_arrives_with_the_liquid_velocity_and_conserves_momentum():
    """`phase_change.vapour_momentum`: the gas a liquid feeds takes the vapour at the liquid's
    velocity, so the transfer moves momentum with the mass: sum_a (dm_a/dt u_a + m_a du_a/dt) over
    the transfer's own terms is zero to round-off. Without it the gas keeps its velocity as it
    gains mass, and the sum is the momentum of the new vapour at the gas's speed (the check fails)."""
    def evaluated(on: bool):
        raw = evaporating_pair_1d(360.0, latent=False)
        raw["bodies"][3]["velocity"] = [0.2]          # the gas moves, the liquid is at rest
        raw["physics"]["phase_change"]["vapour_momentum"] = on
        sim = Simulation(case_from(raw))
        sim.setup()
        sim.evaluate()
        return sim

    on, off = evaluated(True), evaluated(False)
    P = on.particles
    fluid = P["mobile"] == 1
    du = (P.rate("u") - off.particles.rate("u"))[fluid, 0]       # the term's share of du/dt
    dm, u, m = P.rate("m")[fluid], P["u"][fluid, 0], P["m"][fluid]
    created = np.sum(dm * u)                                       # without the term
    assert abs(created) > 1e-3 * np.sum(np.abs(dm)) * 0.2          # the gas's speed times what it gains
    assert abs(created + np.sum(m * du)) < 1e-12 * abs(created)
