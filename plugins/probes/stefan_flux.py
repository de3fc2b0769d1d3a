"""The Stefan problem (the seed's evaporation check): a liquid at the bottom of a tube of
height H evaporates into a gas whose top is held at Y = Y_H. Steady evaporation flux [seed]:

    mdot'' = (rho_g D_v / H) ln((1 - Y_H) / (1 - Y_s))

The measured flux is the liquid's mass loss per unit cross-section, -dM_l/dt, from the
liquid mass sampled every step (a linear fit over `window` of the run's end, so no single
particle or step decides it). H runs from the liquid surface (midway between the last liquid
and the first gas particle, measured) to the tube's mouth `mouth`, where the gas is held at
Y_H (physics.open_boundary). Y_s and Y_H are the mean Y of the liquid's particles and of the
gas particles above the mouth. The reference takes rho_g as the tube's mean gas density;
`gas_density_ratio` (that over rho_0) says how far the run's gas is from the posed problem's
(an outlet that does not let the Stefan flow out compresses it: 10 % in the ethanol tube before
the buffer's first layer took the free gas's density, docs/evaporation.md).
The approach to steady state is compared with the diffusion transient (no Stefan flow) of the
tube's start: from Y = Y_s (1 - x/H)^2 (`initial: parabolic`, the case's: saturated at the
interface, so the flux starts finite at twice its steady value),
mdot''(t) = mdot''_ss [1 + sum_{n odd} 8/(n pi)^2 exp(-n^2 pi^2 D t / H^2)]; from Y = Y_H
(`uniform`), mdot''_ss [1 + 2 sum_n exp(-n^2 pi^2 D t / H^2)] (infinite at t = 0).
"""
from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, SeriesAxes, hookimpl


class StefanFluxConfig(PluginConfig):
    liquid: str = F("liquid", description="the evaporating phase (bottom of the tube)")
    gas: str = F("gas", description="the gas in the tube (has D_vapour)")
    mouth: float = F(description="position of the tube's open end along the axis, above which Y = Y_H is held [m]")
    axis: int = F(0, ge=0, le=2, description="the tube's axis")
    initial: Literal["parabolic", "uniform"] = F("parabolic", description="the gas's start (for the transient "
                                                  "curve): Y_s (1 - x/H)^2 or Y_H")
    window: float = F(0.1, gt=0.0, le=0.5, description="fraction of the run at its end over which the flux is averaged")
    tolerance: float = F(0.02, gt=0.0, description="goal for the relative flux error")


def transient_factor(t: np.ndarray, D: float, H: float, initial: str, terms: int = 200) -> np.ndarray:
    """The diffusion flux of the tube over its steady value, from the start `initial`."""
    n = np.arange(1, terms + 1)[:, None]
    t = np.maximum(np.asarray(t, float), 1e-300)
    decay = np.exp(-(n * np.pi) ** 2 * D * t[None, :] / H ** 2)
    if initial == "uniform":
        return 1.0 + 2.0 * decay.sum(axis=0)
    odd = (n % 2 == 1)
    return 1.0 + (odd * 8.0 / (n * np.pi) ** 2 * decay).sum(axis=0)


class StefanFlux(Physics):
    name = "stefan_flux"
    stage = "analysis"
    section = "analysis"
    summary = "Stefan-tube evaporation flux against the seed's steady formula"
    Config = StefanFluxConfig
    phase_config = ("liquid", "gas")
    reads = ("Y", "Y_s")

    def setup(self, sim):
        c = self.config
        self.k = {n: self.phase_index(sim, getattr(c, n), n) for n in ("liquid", "gas")}
        props = sim.scene.phases
        self.D = props[c.gas].get("D_vapour") or 0.0
        if self.D <= 0:
            raise ValueError(f"analysis.stefan_flux.gas: phase {c.gas!r} has no D_vapour")
        lo = np.array(sim.case.domain.lo, float)
        hi = np.array(sim.case.domain.hi, float)
        self.area = float(np.prod(np.delete(hi - lo, c.axis))) if sim.dim > 1 else 1.0
        self.samples: list[tuple[float, float, float, float]] = []
        self._ref = float('nan')
        self._sample(sim)

    def _planes(self, sim) -> tuple[float, float]:
        P = sim.particles
        x = P["x"][:, self.config.axis]
        ph = np.where(P["mobile"] == 1, P["phase"], -1)
        liq, gas = (x[ph == self.k[n]] for n in ("liquid", "gas"))
        return 0.5 * (liq.max() + gas.min()), self.config.mouth

    def _sample(self, sim) -> None:
        P = sim.particles
        M = float(P["m"][(P["phase"] == self.k["liquid"]) & (P["mobile"] == 1)].sum())
        bottom, top = self._planes(sim)
        self.samples.append((sim.t, M, bottom, top))

    def after_step(self, sim):
        self._sample(sim)

    def _mean(self, sim, key: str, field: str) -> float:
        P = sim.particles
        sel = (P["phase"] == self.k["gas" if key == "held" else key]) & (P["mobile"] == 1)
        if key == "held":
            sel &= P["x"][:, self.config.axis] > self.config.mouth
        return float(np.mean(P[field][sel]))

    def tube_gas_density(self, sim) -> float:
        """The mean density of the gas in the tube (below the mouth)."""
        P = sim.particles
        tube = (P["phase"] == self.k["gas"]) & (P["mobile"] == 1) & (P["x"][:, self.config.axis] < self.config.mouth)
        return float(np.mean(P["rho"][tube]))

    def reference(self, sim, H: float) -> float:
        rho_g = self.tube_gas_density(sim)  # it rises in a closed tube
        Y_s, Y_H = self._mean(sim, "liquid", "Y_s"), self._mean(sim, "held", "Y")
        return rho_g * self.D / H * np.log((1.0 - Y_H) / (1.0 - Y_s))

    def series_axes(self, sim):
        unit = "kg/m²/s"
        return SeriesAxes(units={"flux": unit, "steady_flux": unit, "diffusion_transient": unit},
                          labels={"flux": "vapour flux out of the tube", "steady_flux": "steady (seed's formula)",
                                  "diffusion_transient": "diffusion transient"})

    def series(self):
        t, M, bottom, top = np.array(self.samples).T
        flux = -np.gradient(M, t) / self.area if t.size > 2 else np.zeros_like(t)
        return {"t": t, "flux": flux, "steady_flux": np.full_like(t, self._ref),
                "diffusion_transient": self._ref * transient_factor(t, self.D, float(np.mean(top - bottom)),
                                                                     self.config.initial)}

    def diagnostics(self, sim):
        t, M, bottom, top = np.array(self.samples).T
        start = t[-1] * (1.0 - self.config.window)
        sel = t >= start
        slope = np.polyfit(t[sel], M[sel], 1)[0]
        flux = -slope / self.area
        H = float(np.mean(top[sel] - bottom[sel]))
        self._ref = ref = float(self.reference(sim, H))
        err = abs(flux - ref) / ref
        ratio = self.tube_gas_density(sim) / float(sim.phases["rho0"][self.k["gas"]])
        return {
            "stefan_flux": {"value": flux, "reference": ref, "error": err, "tolerance": self.config.tolerance},
            "tube_height": {"value": H, "reference": float(top[0] - bottom[0]),
                            "error": abs(H - (top[0] - bottom[0])) / (top[0] - bottom[0]), "tolerance": None},
            "Y_s": {"value": self._mean(sim, "liquid", "Y_s"), "reference": None, "error": None, "tolerance": None},
            "gas_density_ratio": {"value": ratio, "reference": 1.0, "error": abs(ratio - 1.0), "tolerance": None},
        }


@hookimpl
def sphkit_physics():
    return [StefanFlux]
