"""The plan: only the physics a scene needs, only their fields, in the explicit stage order."""
import numpy as np
import pytest

from conftest import case_from, still_water
from sphkit.api import STAGES
from sphkit.simulation import Simulation


def test_isothermal_single_phase_allocates_no_heat_species_or_mass_transfer():
    plan = case_from(still_water())
    active = {p.name for p in plan.physics}
    assert active == {"continuity", "momentum", "walls"}
    sim = Simulation(plan)
    arrays = set(sim.particles.arrays) | set(sim.particles.rates)
    # p from continuity; u_bc, V_wall and rho_wall are what the walls present to the fluid,
    # wall_normal, wall_depth, wall_foot, wall_facing and wall_bounded their surface and the bound
    assert arrays == {"x", "u", "m", "rho", "phase", "mobile", "id", "p", "u_bc", "V_wall", "rho_wall",
                      "wall_normal", "wall_depth", "wall_foot", "wall_facing", "wall_bounded"}
    for name in ("T", "Y", "mdot", "m_dot", "Y_s"):
        assert name not in arrays
    # the body's temperature is noted, not allocated
    from sphkit.plan import format_plan
    assert "bodies set 'T' but no active physics uses it" in format_plan(plan)


def test_decisions_say_why():
    plan = case_from(still_water())
    reasons = {d.name: (d.active, d.reason) for d in plan.decisions}
    assert reasons["walls"][0] and "wall particles" in reasons["walls"][1]
    assert not reasons["periodic"][0] and reasons["periodic"][1] == "no periodic axis"
    assert not reasons["shifting"][0]


def test_enabled_flag_overrides_needed():
    plan = case_from(still_water(shifting={"enabled": False}))
    assert "shifting" not in {p.name for p in plan.physics}
    plan = case_from(still_water(shifting={"enabled": True}))
    assert "shifting" in {p.name for p in plan.physics}


def test_a_missing_provider_fails_at_check_naming_it():
    """Wall bodies without the walls physics: the wall terms of continuity and momentum need
    what the walls provide (V_wall, rho_wall, u_bc), and the plan says so."""
    with pytest.raises(ValueError, match=r"physics\.continuity: pair term 'wall_divergence' needs 'V_wall', "
                                         r"which physics walls provides, but it is not active"):
        case_from(still_water(walls={"enabled": False}))


def test_terms_and_hooks_run_in_stage_order():
    """Generated passes hold the terms in stage order; hand-written hooks run in stage order."""
    plan = case_from(still_water(shifting={}))
    for hook in ("prepare", "rates", "after_step"):
        labels = [t for label, terms in plan.passes if label.startswith(hook) for t in terms]
        stages = [plan.physics_named(t.split(".")[0]).stage for t in labels]
        assert stages == sorted(stages, key=STAGES.index)
    assert [label for label, _ in plan.passes] == ["prepare#1", "prepare#2", "rates#1", "after_step#1",
                                                   "after_step#2", "after_step#3"]
    # continuity and momentum, walls included, share one pass over the pairs (with the
    # walls' surface, which the bound reads after the step, before shifting)
    assert set(dict(plan.passes)["rates#1"]) == {
        "continuity.divergence", "continuity.delta_sph", "continuity.wall_divergence",
        "momentum.pressure_viscosity", "momentum.wall", "momentum.gravity", "walls.surface"}
    # the bound writes only velocities, so it shares a pass with the shift, which does not read them
    assert dict(plan.passes)["after_step#1"] == ["walls.bound", "shifting.shift"]
    sim = Simulation(plan)
    for hook in ("sphkit_prepare", "sphkit_rates", "sphkit_after_step", "sphkit_dt_limit"):
        caller = getattr(sim.pm.hook, hook)
        order = [sim.physics[impl.plugin_name].stage for impl in reversed(caller.get_hookimpls())]
        assert order == sorted(order, key=STAGES.index)
    sim.setup()
    sim.evaluate()
    assert np.isfinite(sim.particles.rate("u")).all()
    # water at rest in hydrostatic balance: the pressure gradient carries the weight
    fluid = sim.particles["mobile"] == 1
    assert abs(np.mean(sim.particles.rate("u")[fluid, 1])) < 0.05 * 9.81
