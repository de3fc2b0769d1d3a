"""1D diffusion checks against the error-function solutions (heat or vapour species).

kind "interface": two half-spaces meet at x0 at t = 0 with values value_below / value_above.
With one material, phi = mean + (Delta/2) erf((x - x0)/(2 sqrt(D t))). With two materials
(heat: phase_below != phase_above) the contact value is T_c = (e_1 T_1 + e_2 T_2)/(e_1 + e_2),
e = sqrt(kappa rho C_p), and each side is T_c + (T_i - T_c) erf(|x - x0|/(2 sqrt(alpha_i t))).
kind "wall": a wall at x0 held at value_below from t = 0, the medium above initially at
value_above: phi = phi_w + (phi_0 - phi_w) erf((x - x0)/(2 sqrt(D t))) (the erfc solution).
Metrics: L2 and max error of the fluid particles in `window`, in units of |value_above - value_below|.
"""
from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, hookimpl

_erf = np.vectorize(math.erf, otypes=[float])


class DiffusionProfileConfig(PluginConfig):
    field: Literal["T", "Y"] = F("T", description="the diffused field")
    kind: Literal["interface", "wall"] = "interface"
    axis: int = F(0, ge=0, le=2, description="axis across the interface or wall")
    x0: float = F(0.0, description="interface or wall-surface position [m]")
    value_below: float = F(description="initial value below x0 (kind interface) or the wall value")
    value_above: float = F(description="initial value above x0")
    phase_below: str | None = F(None, description="material below x0 (default: the fluid phase)")
    phase_above: str | None = F(None, description="material above x0 (default: the fluid phase)")
    diffusivity: float | None = F(None, gt=0.0, description="override D or alpha [m^2/s]")
    window: list[float] | None = F(None, min_length=2, max_length=2,
                                   description="compare only particles with window[0] <= x <= window[1]")
    tolerance: float = F(0.01, gt=0.0, description="goal for the L2 error / |Delta|")


class DiffusionProfile(Physics):
    name = "diffusion_profile"
    stage = "analysis"
    section = "analysis"
    summary = "error against the 1D erf / erfc diffusion solutions"
    Config = DiffusionProfileConfig
    phase_config = ("phase_below", "phase_above")


    def _props(self, phases: dict, name: str) -> tuple[float, float]:
        """(diffusivity, effusivity) of a phase for the configured field."""
        p = phases[name]
        if self.config.diffusivity is not None:
            return self.config.diffusivity, 1.0
        if self.config.field == "T":
            alpha = p["kappa"] / (p["rho0"] * p["cp"])
            return alpha, math.sqrt(p["kappa"] * p["rho0"] * p["cp"])
        return p["D_vapour"], 1.0

    def exact(self, x: np.ndarray, t: float, phases: dict, fluid_phase: str) -> np.ndarray:
        c = self.config
        below = self._props(phases, c.phase_below or fluid_phase)
        above = self._props(phases, c.phase_above or fluid_phase)
        s = x - c.x0
        if c.kind == "wall":
            return c.value_below + (c.value_above - c.value_below) * _erf(s / (2 * math.sqrt(above[0] * t)))
        e1, e2 = below[1], above[1]
        tc = (e1 * c.value_below + e2 * c.value_above) / (e1 + e2)
        lo = tc + (c.value_below - tc) * _erf(np.abs(s) / (2 * math.sqrt(below[0] * t)))
        hi = tc + (c.value_above - tc) * _erf(np.abs(s) / (2 * math.sqrt(above[0] * t)))
        return np.where(s < 0, lo, hi)

    def diagnostics(self, sim):
        c = self.config
        P = sim.particles
        x = P["x"][:, c.axis]
        sel = P["mobile"] == 1
        if c.window:
            sel &= (x >= c.window[0]) & (x <= c.window[1])
        exact = self.exact(x[sel], sim.t, sim.scene.phases, sim.scene.fluid_phases[0])
        diff = P[c.field][sel] - exact
        scale = abs(c.value_above - c.value_below)
        l2 = float(np.sqrt(np.mean(diff ** 2)) / scale)
        mx = float(np.abs(diff).max() / scale)
        f = c.field
        return {f"{f}_l2_error": {"value": l2, "reference": 0.0, "error": l2, "tolerance": c.tolerance},
                f"{f}_max_error": {"value": mx, "reference": 0.0, "error": mx, "tolerance": 5 * c.tolerance}}


@hookimpl
def sphkit_physics():
    return [DiffusionProfile]
