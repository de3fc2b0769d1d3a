"""Contact angle of a 2D sessile drop from its shape.

A circular cap of radius R_c and angle theta has area A = R_c^2 (theta - sin theta cos theta)
and height H = R_c (1 - cos theta), so A / H^2 = (theta - sin theta cos theta)/(1 - cos theta)^2
fixes theta (it falls monotonically from infinity at 0 to pi/4 at pi). A is the drop's volume
sum m/rho, H its highest particle above the wall plus dx/2. Unlike the base width, neither is
thrown off by a few particles creeping along the wall. The base-width estimate
tan(theta/2) = 2H/w is reported too. Metric: |theta - theta_imposed| in degrees
(theta_imposed from physics.surface_tension.contact_angle unless given).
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
    phase_config = ("phase",)
    optional = ("contact_angle_deg",)


    def measure(self, sim) -> tuple[float, float, float]:
        """(theta from area and height, theta from height and base width, H) in degrees, m."""
        P = sim.particles
        k = self.phase_index(sim, self.config.phase)
        drop = (P["phase"] == k) & (P["mobile"] == 1)
        x = P["x"][drop]
        y = x[:, 1] - self.config.wall_y
        H = float(y.max() + 0.5 * sim.dx)
        area = float(np.sum(P["m"][drop] / P["rho"][drop]))
        target = area / H ** 2
        lo, hi = 1e-3, math.pi - 1e-9
        for _ in range(100):  # bisection on the monotonic cap relation
            mid = 0.5 * (lo + hi)
            value = (mid - math.sin(mid) * math.cos(mid)) / (1.0 - math.cos(mid)) ** 2
            lo, hi = (mid, hi) if value > target else (lo, mid)
        base = x[y < sim.dx, 0]
        w = float(np.ptp(base) + sim.dx) if base.size else 0.0
        theta_w = math.degrees(2.0 * math.atan2(2.0 * H, w)) if w > 0 else 180.0
        return math.degrees(0.5 * (lo + hi)), theta_w, H

    def diagnostics(self, sim):
        expected = self.config.expected
        if expected is None:
            expected = sim.shared.get("contact_angle_deg")  # the angle surface tension imposes
        theta, theta_w, _ = self.measure(sim)
        ref = float("nan") if expected is None else expected
        return {"contact_angle_deg": {"value": theta, "reference": ref, "error": abs(theta - ref),
                                      "tolerance": self.config.tolerance},
                "contact_angle_from_base_deg": {"value": theta_w, "reference": ref,
                                                "error": abs(theta_w - ref), "tolerance": self.config.tolerance}}


@hookimpl
def sphkit_physics():
    return [ContactAngleCheck]
