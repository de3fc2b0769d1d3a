"""Contact angle of a 2D sessile drop from its shape.

For a circular cap of height H and base width w on a wall, tan(theta/2) = 2H/w (any theta).
H is the highest drop particle above the wall surface plus dx/2; w is the extent of the drop
particles in the first particle layer above the wall plus dx. Metric: |theta - theta_imposed|
in degrees (theta_imposed from physics.surface_tension.contact_angle unless given).
"""
from __future__ import annotations

import math

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, hookimpl


class ContactAngleConfig(PluginConfig):
    phase: str = F(description="the drop's phase")
    wall_y: float = F(0.0, description="height of the wall surface [m]")
    expected: float | None = F(None, gt=0.0, lt=180.0, description="expected angle [deg]")
    tolerance: float = F(5.0, gt=0.0, description="allowed error [deg]")


class ContactAngleCheck(Physics):
    name = "contact_angle_check"
    stage = "analysis"
    section = "analysis"
    summary = "sessile-drop contact angle from the cap's height and base"
    Config = ContactAngleConfig


    def measure(self, sim) -> tuple[float, float, float]:
        P = sim.particles
        k = sim.phases.names.index(self.config.phase)
        drop = (P["phase"] == k) & (P["mobile"] == 1)
        x = P["x"][drop]
        y = x[:, 1] - self.config.wall_y
        H = float(y.max() + 0.5 * sim.dx)
        base = x[y < sim.dx, 0]
        w = float(np.ptp(base) + sim.dx) if base.size else 0.0
        theta = math.degrees(2.0 * math.atan2(2.0 * H, w)) if w > 0 else 180.0
        return theta, H, w

    def diagnostics(self, sim):
        expected = self.config.expected
        if expected is None:
            st = sim.physics.get("surface_tension")
            expected = getattr(getattr(st, "config", None), "contact_angle", None)
        theta, H, w = self.measure(sim)
        if expected is None:
            return {"contact_angle_deg": {"value": theta, "reference": float("nan"),
                                          "error": float("nan"), "tolerance": self.config.tolerance}}
        return {"contact_angle_deg": {"value": theta, "reference": expected,
                                      "error": abs(theta - expected), "tolerance": self.config.tolerance}}


@hookimpl
def sphkit_physics():
    return [ContactAngleCheck]
