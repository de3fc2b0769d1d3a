"""Dam-break surge front against Koshizuka & Oka (1996).

The front Z is the largest distance of a fluid particle from the left wall plus dx/2 (the
particle's own extent), recorded every step as Z/a against T = t sqrt(2 g / a); the error at
each measured point with T <= T_max is |Z_sim - Z_exp| / Z_exp.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, hookimpl

#: Koshizuka & Oka (1996) as collected in PHYSICS.md section 7: (T, Z/a).
KOSHIZUKA_OKA = np.array([
    (0.0, 1.000), (0.381, 1.111), (0.769, 1.252), (1.153, 1.505), (1.537, 1.892),
    (1.935, 2.241), (2.323, 2.615), (2.719, 3.003), (3.096, 3.624)])


class DamBreakConfig(PluginConfig):
    column_width: float = F(gt=0.0, description="initial column width a [m]")
    left_wall: float = F(0.0, description="x of the wall the column leans on [m]")
    t_max: float = F(3.0, gt=0.0, description="compare up to this T = t sqrt(2g/a)")
    tolerance: float = F(0.10, gt=0.0, description="goal for the mean relative error")
    phase: str | None = F(None, description="the column's phase (needed with air in the tank); none: all fluid")


@njit(cache=True)
def front(x, mobile, phase, k):
    """Largest x of the fluid of phase k (k < 0: any fluid)."""
    z = -1e300
    for i in range(x.shape[0]):
        if mobile[i] and (k < 0 or phase[i] == k) and x[i, 0] > z:
            z = x[i, 0]
    return z


class DamBreakFront(Physics):
    name = "dam_break_front"
    stage = "analysis"
    section = "analysis"
    summary = "surge-front position against Koshizuka & Oka (1996)"
    Config = DamBreakConfig
    phase_config = ("phase",)


    def setup(self, sim):
        self.g = float(np.linalg.norm(sim.gravity))
        self.k = self.phase_index(sim, self.config.phase) if self.config.phase else -1
        self.samples: list[tuple[float, float]] = []
        self._record(sim)

    def _record(self, sim):
        a = self.config.column_width
        P = sim.particles
        z = front(P["x"], P["mobile"], P["phase"], self.k) + 0.5 * sim.dx
        self.samples.append((sim.t * np.sqrt(2 * self.g / a), (z - self.config.left_wall) / a))

    def after_step(self, sim):
        self._record(sim)

    def diagnostics(self, sim):
        T, Z = np.array(self.samples).T
        ref = KOSHIZUKA_OKA[(KOSHIZUKA_OKA[:, 0] > 0) & (KOSHIZUKA_OKA[:, 0] <= min(self.config.t_max, T[-1]))]
        if ref.size == 0:
            return {}
        z_sim = np.interp(ref[:, 0], T, Z)
        err = np.abs(z_sim - ref[:, 1]) / ref[:, 1]
        tol = self.config.tolerance
        return {
            "front_mean_error": {"value": float(err.mean()), "reference": 0.0,
                                 "error": float(err.mean()), "tolerance": tol},
            "front_max_error": {"value": float(err.max()), "reference": 0.0,
                                "error": float(err.max()), "tolerance": 2 * tol},
        }

    def series(self):
        T, Z = np.array(self.samples).T
        return {"T": T, "Z_over_a": Z, "reference_T": KOSHIZUKA_OKA[:, 0],
                "reference_Z_over_a": KOSHIZUKA_OKA[:, 1]}


@hookimpl
def sphkit_physics():
    return [DamBreakFront]
