"""The plan: only the physics a scene needs, only their fields, in the explicit stage order."""
import numpy as np

from conftest import case_from, still_water
from sphkit.api import STAGES
from sphkit.simulation import Simulation


def test_isothermal_single_phase_allocates_no_heat_species_or_mass_transfer():
    plan = case_from(still_water())
    active = {p.name for p in plan.physics}
    assert active == {"continuity", "momentum", "walls"}
    sim = Simulation(plan)
    arrays = set(sim.particles.arrays) | set(sim.particles.rates)
    assert arrays == {"x", "u", "m", "rho", "phase", "mobile", "id", "p", "u_bc"}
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
    plan = case_from(still_water(walls={"enabled": False}))
    assert "walls" not in {p.name for p in plan.physics}


def test_hooks_run_in_stage_order():
    plan = case_from(still_water(shifting={}))
    sim = Simulation(plan)
    for hook in ("sphkit_prepare", "sphkit_rates", "sphkit_after_step"):
        caller = getattr(sim.pm.hook, hook)
        order = []
        for impl in reversed(caller.get_hookimpls()):  # pluggy's call order
            order.append(sim.physics[impl.plugin_name].stage)
        assert order == sorted(order, key=STAGES.index)
    calls = []
    for phys in sim.physics.values():  # record the order in which the rates really run
        original = phys.rates if hasattr(phys, "rates") else None
        if original is None:
            continue

        def spy(s, _o=original, _n=phys.name):
            calls.append(_n)
            return _o(s)
        phys.rates = spy
    sim2 = Simulation(plan)
    sim2.setup()
    sim2.evaluate()
    assert calls == ["continuity", "momentum"]
    assert np.isfinite(sim2.particles.rate("u")).all()
