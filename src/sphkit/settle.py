"""A settled start: the case's particles relaxed at rest before t = 0 (`time.settle_steps`).

A drop cut from a lattice is not in equilibrium: its jagged surface holds surface energy that
the first steps release as kinetic energy (an oscillating water drop at 15 per D: the drop's
kinetic energy goes from the imposed 1.9e-6 to 4.9e-6 J/m within 0.2 ms; docs/interface.md),
as large as the motion the case sets up. Settling runs the case's physics without its probes
for a number of steps with every mobile velocity damped after each step (u *= 1 - damping), so the
particles move toward their equilibrium and the pressure finds its own field (starting at rest: the bodies' velocities are not applied while
settling); then the run starts from there: the settled positions and
pressure, the bodies' other values (velocity, temperature, ...) evaluated at the settled
positions, t = 0. Not for a case whose check is that equilibrium itself (the drop at rest:
settling would start it at its answer).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .plan import Plan
from .scene import moved_layout
from .simulation import Simulation


class SettleError(RuntimeError):
    """Settling could not finish; the message says why and what to change."""


def settled_plan(plan: Plan, steps: int, damping: float) -> Plan:
    """The plan with its layout moved to the positions (and pressures) that `steps` damped steps reach,
    each step's velocities multiplied by 1 - damping."""
    physics = [p for p in plan.physics if p.cls.section != "analysis"]
    sim = Simulation(replace(plan, physics=physics))
    sim.setup()
    n = plan.n_particles
    sim.particles["u"][sim.particles["mobile"] == 1] = 0.0  # at rest: the bodies' velocities come after
    for k in range(steps):
        if not sim.advance(np.inf):
            raise SettleError(f"time.settle_steps: the state became non-finite at settling step {k + 1}; "
                              "settle fewer steps or check the case without settling")
        P = sim.particles
        P["u"][P["mobile"] == 1] *= 1.0 - damping
    with sim.real_particles() as P:
        if P.n != n or P["id"].max() >= n:
            raise SettleError("time.settle_steps: particles were split or merged while settling; settle with "
                              "a case whose particle count stays fixed (or settle fewer steps)")
        order = np.argsort(P["id"])
        x = P["x"][order].copy()
        p = P["p"][order].copy() if "p" in P else np.full(n, np.nan)
    layout = moved_layout(plan.case, plan.layout, x, p)
    return replace(plan, layout=layout, scene=replace(plan.scene, initial=layout.initial))
