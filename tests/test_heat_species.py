"""Heat conduction and vapour diffusion against erf solutions; conservation; bounds; walls."""
import numpy as np
import pytest

from conftest import case_from, run_raw, still_water
from sphkit.plan import format_plan
from sphkit.simulation import Simulation


def test_heat_conduction_1d_erf(case_raw, tmp_path):
    res = run_raw(case_raw("heat_conduction_1d.yaml", output__pictures=0), tmp_path / "out")
    m = res.metrics
    assert m["T_l2_error"]["error"] < 0.01    # the goal at 100 particles: < 1 % of dT
    assert m["T_max_error"]["error"] < 0.03


def test_species_diffusion_1d_erf_and_bounds(case_raw, tmp_path):
    res = run_raw(case_raw("species_diffusion_1d.yaml", output__pictures=0), tmp_path / "out")
    m = res.metrics
    assert m["Y_l2_error"]["error"] < 0.01
    Y = res.sim.particles["Y"]
    assert Y.min() >= 0.0 and Y.max() <= 0.5 + 1e-12  # bounded by its initial extremes


def test_heated_wall_erfc(case_raw, tmp_path):
    res = run_raw(case_raw("heated_wall_2d.yaml", output__pictures=0), tmp_path / "out")
    m = res.metrics
    assert m["T_l2_error"]["error"] < 0.01        # measured 0.003 (mirrored wall temperature)
    P = res.sim.particles
    hot = (P["mobile"] == 0) & (P["T_wall"] == 500.0)
    assert hot.sum() == 60                        # the wall body is held at T_w
    assert np.linalg.norm(P["u"], axis=1).max() < 1e-3  # the gas stays at rest


def test_wall_heat_flow_books_the_heat_the_fluid_gains_and_matches_the_half_space(case_raw):
    """The heat plugin's wall_heat_flow, summed over the steps, is the thermal energy the gas
    gained (the lid is adiabatic; fluid-fluid conduction sums to zero), and at the end it is
    the half-space's k dT / sqrt(pi alpha t) over the wall's width."""
    import math
    raw = case_raw("heated_wall_2d.yaml", output__pictures=0)
    sim = Simulation(case_from(raw))
    sim.setup()
    heat = sim.physics["heat"]
    e0, booked = heat.thermal_energy(sim), 0.0
    t_end = raw["time"]["t_end"]
    while sim.t < t_end * (1 - 1e-12):
        assert sim.advance(t_end)
        booked += sim.dt * sim.shared["wall_heat_flow"]
    gained = heat.thermal_energy(sim) - e0
    assert abs(gained - booked) / gained < 1e-12  # measured 1e-15
    k, dT, alpha, width = 0.046, 200.0, 0.046 / 1200.0, 1e-3
    exact = k * dT / math.sqrt(math.pi * alpha * sim.t) * width
    assert sim.shared["wall_heat_flow"] == pytest.approx(exact, rel=0.01)  # measured -0.06 %
    q = sim.particles["q_wall"]
    assert q[sim.particles["mobile"] == 0].max() == 0.0 and q.max() > 0.0  # fluid takes it in


def test_held_wall_temperature_is_measurably_worse(case_raw, tmp_path):
    """Holding the wall particles at T_w moves the effective surface dx/2 into the wall."""
    held = run_raw(case_raw("heated_wall_2d.yaml", output__pictures=0,
                            physics__heat__wall_temperature="held"), tmp_path / "held")
    assert held.metrics["T_l2_error"]["error"] > 0.02  # measured 0.036


def adiabatic_box(steps: int) -> dict:
    raw = still_water(n=10)
    raw["bodies"][0]["temperature"] = "300 + 100*x/0.1 + 50*sin(60*y)"
    # a fast-conducting test material (alpha = 0.2 m^2/s) so that heat crosses the box
    raw["phases"]["water"].update({"kappa": 8.36e5, "cp": 4180.0})
    raw["bodies"][1].pop("open_sides")  # closed box, walls without temperature: adiabatic
    raw["bodies"][0]["hi"] = [0.1, 0.1]
    raw["bodies"][0]["pressure"] = "1000*9.81*(0.1 - y)"
    raw["time"] = {"t_end": 1.0, "max_steps": steps, "dt": 2e-5}
    return raw


def test_adiabatic_box_conserves_thermal_energy_over_10000_steps(tmp_path):
    plan = case_from(adiabatic_box(10_000))
    assert "heat" in {p.name for p in plan.physics}
    sim = Simulation(plan)
    sim.setup()
    heat = sim.physics["heat"]
    e0 = heat.thermal_energy(sim)
    T0 = sim.particles["T"][sim.particles["mobile"] == 1].copy()
    while sim.step < 10_000:
        assert sim.advance(1.0)
    e1 = heat.thermal_energy(sim)
    assert abs(e1 - e0) / e0 < 1e-13
    T1 = sim.particles["T"][sim.particles["mobile"] == 1]
    assert T1.std() < 0.5 * T0.std()  # and heat did flow inside the box
    assert sim.particles["T_couples"][sim.particles["mobile"] == 0].max() == 0


def test_heat_and_species_are_off_when_the_scene_does_not_need_them():
    plan = case_from(still_water())
    text = format_plan(plan)
    assert "every body is at 300 K: isothermal" in text
    assert "no vapour and no evaporating liquid" in text


def test_missing_property_names_the_field():
    raw = adiabatic_box(1)
    del raw["phases"]["water"]["kappa"]
    with pytest.raises(ValueError, match="phases.water.kappa is needed by heat"):
        case_from(raw)  # already when the plan is made, so `sphkit check` reports it


def test_harmonic_mean_is_right_at_a_material_interface(case_raw, tmp_path):
    """Water | n-heptane (conductivities 0.6 | 0.12): the two-media erf solution."""
    errors = {}
    for mean in ("harmonic", "arithmetic"):
        raw = case_raw("heat_interface_1d.yaml", output__pictures=0,
                       physics__heat__conductivity_mean=mean)
        errors[mean] = run_raw(raw, tmp_path / mean).metrics["T_l2_error"]["error"]
    assert errors["harmonic"] < 0.002        # measured 0.0006
    assert errors["arithmetic"] > 0.005      # measured 0.008: the seed's sum is wrong here


def test_vapour_from_a_liquid_that_holds_its_mass_fraction(case_raw, tmp_path):
    """The liquid (no D_vapour) keeps Y = 0.3 exactly; the gas follows 0.3 erfc(x/(2 sqrt(D t)))
    with a first-order error (the held values sit half a spacing from the interface): measured
    4.8 / 2.4 % at nx = 50 / 100. A liquid that diffused, or a wrong coupling, would fail the
    first or the convergence check."""
    errors = []
    for n in (50, 100):
        res = run_raw(case_raw("species_liquid_1d.yaml", resolution__nx=n, output__pictures=0),
                      tmp_path / str(n))
        P = res.sim.particles
        liquid = P["phase"] == 1
        assert np.all(P["Y"][liquid] == 0.3)
        errors.append(res.metrics["Y_l2_error"]["error"])
    assert errors[1] < 0.03
    assert errors[0] / errors[1] > 1.7   # first order: 2.0 measured
