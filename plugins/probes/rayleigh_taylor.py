"""Single-mode Rayleigh-Taylor instability: bubble and spike positions against He et al.

He, Chen & Zhang (JCP 152, 1999): a heavy fluid (3x) above a light one in a box W x 4W,
periodic in x, no-slip top and bottom, interface y = 2W + 0.1 W cos(2 pi x / W), Re =
sqrt(W g) W / nu = 256, time in sqrt(W / g). Their bubble (light fluid rising, at x = 0) and
spike (heavy fluid falling, at x = W/2) positions, y / 4W, as digitised in the Lethe
repository (examples/multiphysics/rayleigh-taylor-instability/ref_He_et_al_data.txt).

Each position is the height of the light fluid's column about x = 0 (bubble) or x = W/2
(spike): the light particles' volume weighted by the hat max(0, 1 - |x - x0| / 2dx), over 2dx
(the integral of the hat), plus the floor; the hat makes it independent of where x0 falls
between particle columns. It is a sum over tens of particles, so no single particle decides it;
it is the interface height while the column is simply connected (before the spike rolls up).

Metrics: mean |y_sim - y_ref| / W over the reference points up to the end, for each.
"""
from __future__ import annotations

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, hookimpl

#: He et al. (1999): (t sqrt(g/W), y_bubble / 4W, y_spike / 4W), digitised (see above).
HE_1999 = np.array([
    (0.00632, 0.522415, 0.473485), (0.17989, 0.5250275, 0.473485), (0.3067, 0.526895, 0.47159),
    (0.49351, 0.5321625, 0.464015), (0.7204, 0.5408625, 0.4583325), (0.93385, 0.548955, 0.445075),
    (1.10063, 0.5544325, 0.4375), (1.20906, 0.5587125, 0.429685), (1.39406, 0.56755, 0.4147725),
    (1.64745, 0.5805975, 0.39394), (1.97415, 0.5978925, 0.3636375), (2.06412, 0.6022725, 0.35512),
    (2.3675, 0.6160075, 0.3257575), (2.6586, 0.6287875, 0.2962875), (3.0209, 0.6449675, 0.2651525),
    (3.2464, 0.6553025, 0.2455425), (3.48763, 0.6666025, 0.223485), (3.69394, 0.6761375, 0.2035675),
    (3.89431, 0.6848875, 0.1837125), (4.12765, 0.69532, 0.160985), (4.44097, 0.7101975, 0.1287875),
    (4.67426, 0.7210375, 0.1022725), (4.98978, 0.7348475, 0.06394)])


class RayleighTaylorConfig(PluginConfig):
    light: str = F(description="the light (lower) phase")
    width: float = F(gt=0.0, description="W, the period of the perturbation [m]")
    floor: float = F(0.0, description="y of the bottom wall [m]")
    tolerance: float = F(0.02, gt=0.0, description="goal for the mean |y - y_ref| / W")


class RayleighTaylor(Physics):
    name = "rayleigh_taylor"
    stage = "analysis"
    section = "analysis"
    summary = "Rayleigh-Taylor bubble and spike positions against He et al. (1999)"
    Config = RayleighTaylorConfig
    phase_config = ("light",)

    def setup(self, sim):
        self.k = self.phase_index(sim, self.config.light)
        self.g = float(np.linalg.norm(sim.gravity))
        self.samples: list[tuple[float, float, float]] = []
        self.after_step(sim)

    def column_height(self, sim, x0: float) -> float:
        """Floor + hat-weighted volume of light fluid about x0 (periodic in W) / 2 dx."""
        P = sim.particles
        W = self.config.width
        L = 2.0 * sim.dx
        dxp = (P["x"][:, 0] - x0 + 0.5 * W) % W - 0.5 * W
        hat = np.maximum(0.0, 1.0 - np.abs(dxp) / L)
        sel = (hat > 0) & (P["phase"] == self.k) & (P["mobile"] == 1)
        volume = float(np.sum(hat[sel] * P["m"][sel] / P["rho"][sel]))
        return self.config.floor + volume / L

    def after_step(self, sim):
        W = self.config.width
        t_star = sim.t * np.sqrt(self.g / W)
        self.samples.append((t_star, self.column_height(sim, 0.0), self.column_height(sim, 0.5 * W)))

    def diagnostics(self, sim):
        W = self.config.width
        t, yb, ys = np.array(self.samples).T
        ref = HE_1999[HE_1999[:, 0] <= t[-1]]
        if len(ref) < 2:
            return {}
        H = 4.0 * W
        out = {}
        for name, y, col in (("bubble", yb, 1), ("spike", ys, 2)):
            err = np.abs(np.interp(ref[:, 0], t, y) - (self.config.floor + ref[:, col] * H)) / W
            out[f"{name}_error"] = {"value": float(err.mean()), "reference": 0.0, "error": float(err.mean()),
                                    "tolerance": self.config.tolerance}
        out["spike_final"] = {"value": float(ys[-1]), "reference": float(self.config.floor + np.interp(
            t[-1], HE_1999[:, 0], HE_1999[:, 2]) * H), "error": float("nan"), "tolerance": float("nan")}
        return out

    def series(self):
        t, yb, ys = np.array(self.samples).T
        return {"t_star": t, "y_bubble": yb, "y_spike": ys,
                "reference_t_star": HE_1999[:, 0], "reference_y_spike": self.config.floor + HE_1999[:, 2] * 4 * self.config.width}


@hookimpl
def sphkit_physics():
    return [RayleighTaylor]
