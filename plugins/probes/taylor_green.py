"""Taylor-Green vortex check against the analytic decay (2D, periodic unit cell).

    u = -U e^{bt} cos(2 pi x/L) sin(2 pi y/L),  v = U e^{bt} sin(2 pi x/L) cos(2 pi y/L),
    b = -8 pi^2 nu / L^2.

Metrics, defined as PySPH's example defines them:
  l1_speed       mean|‖u‖ - ‖u_exact‖| / mean ‖u_exact‖ over all particles at the final time
  max_speed_decay |max‖u‖ - U e^{bt}| / (U e^{bt}) at the final time
  ke_decay_rate  relative error of the fitted decay rate of the kinetic energy (exact: 2b)
"""
from __future__ import annotations

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, hookimpl
from sphkit.operators import kinetic_energy_and_max_speed


class TaylorGreenConfig(PluginConfig):
    U: float = F(1.0, gt=0.0, description="velocity amplitude [m/s]")
    L: float = F(1.0, gt=0.0, description="period of the vortex array [m]")
    nu: float | None = F(None, gt=0.0, description="kinematic viscosity; default mu/rho0 of the fluid")
    l1_tolerance: float = F(0.02, gt=0.0, description="goal for l1_speed")
    decay_tolerance: float = F(0.05, gt=0.0, description="goal for ke_decay_rate and max_speed_decay")


class TaylorGreen(Physics):
    name = "taylor_green"
    stage = "analysis"
    section = "analysis"
    summary = "error against the analytic Taylor-Green decay"
    Config = TaylorGreenConfig


    def setup(self, sim):
        cfg = self.config
        if sim.dim != 2:
            raise ValueError("analysis.taylor_green needs a 2D case")
        phase = sim.scene.phases[sim.scene.fluid_phases[0]]
        self.nu = cfg.nu if cfg.nu is not None else (phase.get("mu") or 0.0) / phase["rho0"]
        self.b = -8.0 * np.pi ** 2 * self.nu / cfg.L ** 2
        self.capacity = 1024
        self.times = np.zeros(self.capacity)
        self.energy = np.zeros(self.capacity)
        self.count = 0
        self._record(sim)

    def _record(self, sim):
        if self.count == self.capacity:
            self.capacity *= 2
            self.times = np.resize(self.times, self.capacity)
            self.energy = np.resize(self.energy, self.capacity)
        P = sim.particles
        self.times[self.count] = sim.t
        self.energy[self.count] = kinetic_energy_and_max_speed(P["m"], P["u"], P["mobile"])[0]
        self.count += 1

    def after_step(self, sim):
        self._record(sim)

    def exact_velocity(self, x: np.ndarray, t: float) -> np.ndarray:
        k = 2.0 * np.pi / self.config.L
        amp = self.config.U * np.exp(self.b * t)
        return np.stack([-amp * np.cos(k * x[:, 0]) * np.sin(k * x[:, 1]),
                         amp * np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])], axis=1)

    def diagnostics(self, sim):
        cfg = self.config
        P = sim.particles
        fluid = P["mobile"] == 1
        x, u = P["x"][fluid], P["u"][fluid]
        ue = self.exact_velocity(x, sim.t)
        speed = np.linalg.norm(u, axis=1)
        speed_e = np.linalg.norm(ue, axis=1)
        l1 = float(np.mean(np.abs(speed - speed_e)) / np.mean(speed_e))
        amp = cfg.U * np.exp(self.b * sim.t)
        decay = float(abs(speed.max() - amp) / amp)
        t, e = self.times[: self.count], self.energy[: self.count]
        rate = float(np.polyfit(t, np.log(e), 1)[0]) if self.count > 2 else float("nan")
        rate_err = float(abs(rate - 2 * self.b) / abs(2 * self.b)) if self.b else float("nan")
        return {
            "l1_speed": {"value": l1, "reference": 0.0, "error": l1, "tolerance": cfg.l1_tolerance},
            "max_speed_decay": {"value": float(speed.max()), "reference": float(amp),
                                "error": decay, "tolerance": cfg.decay_tolerance},
            "ke_decay_rate": {"value": rate, "reference": float(2 * self.b), "error": rate_err,
                              "tolerance": cfg.decay_tolerance},
        }

    def series(self):
        """Time series for plots: t and kinetic energy, with the exact decay."""
        t = self.times[: self.count]
        e = self.energy[: self.count]
        return {"t": t, "kinetic_energy": e, "kinetic_energy_exact": e[0] * np.exp(2 * self.b * t)}


@hookimpl
def sphkit_physics():
    return [TaylorGreen]
