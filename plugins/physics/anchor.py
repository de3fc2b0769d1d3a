"""Anchor: hold a phase's centre of mass at rest, as the fibre of a suspended drop does.

The static drop's reference (the quasi-steady law, PHYSICS.md section 7) is a drop at the
centre of its held circle. Nothing in the scene keeps it there: without surface tension or
viscous coupling across the evaporating interface a small push off the centre grows (measured:
the drop's velocity doubling every 2 ms, 30-80 um off the centre by 17.5 ms, toward the held
circle where it then evaporates faster: docs/evaporation_static_drop.md, section 7). After each
step the anchor removes the phase's mass-weighted mean velocity from its particles: an external
force on the drop as a whole (its shape, its internal flow and everything else untouched), so
the phase's momentum is zero and its centre of mass stays where it started (within 0.1 um at
every snapshot of the static drop; uneven evaporation could still move it, without velocity). What the anchor had
to resist is reported: `anchor_acceleration_max`, the largest removed mean velocity over the
step, and `anchor_impulse`, the momentum removed over the run (per unit length in 2D).
Axisymmetric runs: only the axial component is removed (a ring's radial mean velocity is its
expansion, not a motion of the drop).
"""
from __future__ import annotations

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, hookimpl


class AnchorConfig(PluginConfig):
    phase: str = F(description="the phase whose centre of mass is held at rest (a suspended drop's liquid)")


class Anchor(Physics):
    name = "anchor"
    stage = "topology"
    summary = "holds a phase's centre of mass at rest (a suspended drop)"
    Config = AnchorConfig
    phase_config = ("phase",)
    axisymmetric = True

    def setup(self, sim):
        self.k = self.phase_index(sim, self.config.phase)
        self.acceleration_max = 0.0
        self.impulse = np.zeros(sim.dim)

    def after_step(self, sim):
        P = sim.particles
        sel = (P["phase"] == self.k) & (P["mobile"] == 1)
        m = P["m"][sel]
        if not m.size:
            return
        mean = (m[:, None] * P["u"][sel]).sum(axis=0) / m.sum()
        if sim.scene.axisymmetric:
            mean[0] = 0.0
        P["u"][sel] -= mean
        self.impulse += m.sum() * mean
        if sim.dt > 0.0:
            self.acceleration_max = max(self.acceleration_max, float(np.linalg.norm(mean)) / sim.dt)

    def diagnostics(self, sim):
        nan = float("nan")
        return {"anchor_acceleration_max": {"value": self.acceleration_max, "reference": nan, "error": nan,
                                            "tolerance": nan},
                "anchor_impulse": {"value": float(np.linalg.norm(self.impulse)), "reference": nan, "error": nan,
                                   "tolerance": nan}}


@hookimpl
def sphkit_physics():
    return [Anchor]
