"""A drop evaporating in a stagnant gas (the seed's static-drop case), 2D, quasi-steady:

    (r_s/r_0)^2 (2 ln(r_L/r_s) + 1) = (2 ln(r_L/r_0) + 1) - 4 K t / r_0^2,
    K = (rho_g D_v / rho_l) ln((1 - Y_L) / (1 - Y_s))                     (PHYSICS.md §7)

for a cylinder of liquid of radius r_s whose vapour diffuses, with the Stefan flow, to a circle
r_L held at Y_L. The measured (r_s/r_0)^2 is the liquid's volume sum m/rho over its initial
value (no single particle decides it; a drop that merely changes shape keeps it). Y_s is the
liquid's own saturated mass fraction (field Y_s of the phase change), rho_g the gas's mean
density inside r_L, rho_l the liquid's reference density. The error is the largest relative
deviation of (r_s/r_0)^2 from the law while the law is above `until`; `t_until_error` compares
the time at which the drop reaches `until` with the law's. The same error against the law at the
gas's reference density rho_0 (`r2_error_rho0`, with `gas_density_ratio` = mean rho_g/rho_0): the
problem as posed, where a gas that a weakly compressible run leaves thinner than rho_0 counts
against the result (a thinner gas carries less vapour for the same Y profile).

Axisymmetric runs: a sphere, whose quasi-steady evaporation rate with the Stefan flow to the
sphere r_L is 4 pi rho_g D B / (1/r_s - 1/r_L), B = ln((1 - Y_L)/(1 - Y_s)); with
rho_l 4 pi r_s^2 dr_s/dt = -(that) it integrates to

    s - (2/3) (r_0/r_L) s^(3/2) = 1 - (2/3) (r_0/r_L) - 2 K t / r_0^2,   s = (r_s/r_0)^2,

the d^2-law r_s^2 = r_0^2 - 2 K t as r_L -> infinity. s is (V/V_0)^(2/3) of the ring volumes.
"""
from __future__ import annotations

import math

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, SeriesAxes, hookimpl


class StaticDropConfig(PluginConfig):
    liquid: str = F("liquid", description="the evaporating phase")
    gas: str = F("gas", description="the gas around it (has D_vapour)")
    center: list[float] = F(default_factory=lambda: [0.0, 0.0], description="drop centre [m]")
    r_L: float = F(gt=0.0, description="radius of the circle held at Y_L [m]")
    Y_L: float = F(0.0, ge=0.0, lt=1.0, description="vapour mass fraction held at r_L")
    until: float = F(0.5, gt=0.0, lt=1.0, description="compare while the law's (r_s/r_0)^2 is above this")
    tolerance: float = F(0.03, gt=0.0, description="goal for the largest relative error of (r_s/r_0)^2")


def law_lhs(s: np.ndarray, r_L_over_r0: float) -> np.ndarray:
    """s (2 ln(r_L/r_s) + 1) with s = (r_s/r_0)^2."""
    s = np.asarray(s, float)
    return s * (2.0 * np.log(r_L_over_r0) - np.log(s) + 1.0)


def sphere_lhs(s: np.ndarray, r_L_over_r0: float) -> np.ndarray:
    """s - (2/3) (r_0/r_L) s^(3/2): the sphere's law (rises with s while r_s < r_L)."""
    s = np.asarray(s, float)
    return s - 2.0 / (3.0 * r_L_over_r0) * s ** 1.5


def law_s(tau: np.ndarray, r_L_over_r0: float, lhs=law_lhs) -> np.ndarray:
    """(r_s/r_0)^2 where lhs(s) = lhs(1) - tau (tau = 4 K t / r_0^2 for the cylinder's law,
    2 K t / r_0^2 for the sphere's), by bisection (the left side rises with s on (0, 1])."""
    tau = np.atleast_1d(np.asarray(tau, float))
    target = lhs(1.0, r_L_over_r0) - tau
    lo, hi = np.full_like(tau, 1e-12), np.ones_like(tau)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        low = lhs(mid, r_L_over_r0) < target
        lo, hi = np.where(low, mid, lo), np.where(low, hi, mid)
    return np.where(target > 0, 0.5 * (lo + hi), 0.0)


class StaticDrop(Physics):
    name = "static_drop"
    stage = "analysis"
    section = "analysis"
    summary = ("evaporating drop in stagnant gas: (r_s/r_0)^2 against the quasi-steady law (2D: a "
               "cylinder; axisymmetric: a sphere)")
    axisymmetric = True
    Config = StaticDropConfig
    phase_config = ("liquid", "gas")
    reads = ("Y_s",)

    def setup(self, sim):
        if sim.dim != 2:
            raise ValueError("analysis.static_drop: the reference laws are the cylinder's (dimension: 2) "
                             "and the sphere's (dimension: axisymmetric)")
        self.sphere = sim.scene.axisymmetric
        c = self.config
        self.kl = self.phase_index(sim, c.liquid, "liquid")
        self.kg = self.phase_index(sim, c.gas, "gas")
        self.D = sim.scene.phases[c.gas].get("D_vapour") or 0.0
        if self.D <= 0:
            raise ValueError(f"analysis.static_drop.gas: phase {c.gas!r} has no D_vapour")
        if "Y_s" not in sim.particles:
            raise ValueError("analysis.static_drop: needs the phase change's Y_s (physics.phase_change)")
        self.V0 = self._volume(sim)
        self.r0 = (3.0 * self.V0 / (4.0 * math.pi)) ** (1.0 / 3.0) if self.sphere else math.sqrt(self.V0 / math.pi)
        self.samples: list[tuple[float, float, float, float]] = []
        self._sample(sim)

    def _volume(self, sim) -> float:
        P = sim.particles
        liq = (P["phase"] == self.kl) & (P["mobile"] == 1)
        return float(np.sum(P["m"][liq] / P["rho"][liq]))

    def _sample(self, sim) -> None:
        P = sim.particles
        liq = (P["phase"] == self.kl) & (P["mobile"] == 1)
        r = np.linalg.norm(P["x"] - np.asarray(self.config.center), axis=1)
        gas = (P["phase"] == self.kg) & (P["mobile"] == 1) & (r < self.config.r_L)
        rho_g = float(np.mean(P["rho"][gas])) if gas.any() else float("nan")
        v = self._volume(sim) / self.V0
        s = v ** (2.0 / 3.0) if self.sphere else v  # (r_s/r_0)^2
        self.samples.append((sim.t, s, float(np.mean(P["Y_s"][liq])), rho_g))

    def after_step(self, sim):
        self._sample(sim)

    def _reference(self, sim, rho_g: float | None = None):
        """(t, s, the law's s, K) with K from rho_g (default: the simulated mean gas density)."""
        t, s, Y_s, rho_sim = np.array(self.samples).T
        rho_l = sim.scene.phases[self.config.liquid]["rho0"]
        rho_g = float(np.nanmean(rho_sim)) if rho_g is None else rho_g
        K = rho_g * self.D / rho_l * math.log((1.0 - self.config.Y_L) / (1.0 - Y_s.mean()))
        if self.sphere:
            ref = law_s(2.0 * K * t / self.r0 ** 2, self.config.r_L / self.r0, sphere_lhs)
        else:
            ref = law_s(4.0 * K * t / self.r0 ** 2, self.config.r_L / self.r0)
        return t, s, ref, K

    def _comparison(self, s: np.ndarray, ref: np.ndarray) -> dict:
        """s against the law ref while the law is above `until`: the last compared pair and the
        largest relative error."""
        sel = (ref >= self.config.until) & np.isfinite(s)
        if not sel.any():
            raise ValueError("analysis.static_drop: no sample while the law is above `until` (run longer?)")
        return {"value": float(s[sel][-1]), "reference": float(ref[sel][-1]),
                "error": float(np.max(np.abs(s[sel] - ref[sel]) / ref[sel])), "tolerance": self.config.tolerance}

    def series_axes(self, sim):
        return SeriesAxes(units={"r2_sim": "-", "r2_law": "-"},
                          labels={"r2_sim": "(r_s/r_0)² simulated", "r2_law": "(r_s/r_0)² law"})

    def series(self):
        if not hasattr(self, "_sim"):
            t, s = np.array(self.samples).T[:2]
            return {"t": t, "r2_sim": s}
        t, s, ref, _ = self._reference(self._sim)
        return {"t": t, "r2_sim": s, "r2_law": ref}

    def diagnostics(self, sim):
        self._sim = sim
        t, s, ref, K = self._reference(sim)
        rho0 = sim.scene.phases[self.config.gas]["rho0"]
        _, _, ref0, K0 = self._reference(sim, rho0)
        rho_ratio = K / K0  # K is proportional to rho_g
        out = {
            "r2_error": self._comparison(s, ref),
            "r2_error_rho0": self._comparison(s, ref0),
            "gas_density_ratio": {"value": rho_ratio, "reference": 1.0, "error": abs(rho_ratio - 1.0),
                                  "tolerance": None},
            "evaporation_constant_K": {"value": K, "reference": None, "error": None, "tolerance": None},
            "Y_s": {"value": float(np.mean(np.array(self.samples).T[2])), "reference": None, "error": None,
                    "tolerance": None},
        }
        reached = np.nonzero(s <= self.config.until)[0]
        t_law = float(np.interp(self.config.until, ref[::-1], t[::-1])) if ref[-1] <= self.config.until else None
        if reached.size and t_law:
            t_sim = float(t[reached[0]])
            out["t_until_error"] = {"value": t_sim, "reference": t_law, "error": abs(t_sim - t_law) / t_law,
                                    "tolerance": self.config.tolerance}
        return out


@hookimpl
def sphkit_physics():
    return [StaticDrop]
