"""Checks of a drop in a gas: shape, Laplace pressure jump, spurious currents, stability.

Metrics at the end (R: the radius of a circle/sphere of the drop's own volume sum m/rho, unless
the case gives `radius`; sigma and mu of the drop's phase):
  radius_error       radius from the second moment of the drop, sqrt(2 <|x - x_c|^2>) in 2D
                     (sqrt(5/3 <..>) in 3D), against R (an unrelaxed square reads 2.3 % high)
  shape_deviation    std of the outermost particles' distances from x_c, over R (a square: 0.1)
  pressure_jump      mean p inside |x - x_c| < R/2 minus mean p of the gas beyond R + 3h,
                     against sigma/R (2D) or 2 sigma/R (3D and axisymmetric), averaged over the second half of
                     the run (sampled every `jump_every` steps): started from a uniform pressure,
                     a low-viscosity drop breathes slowly and the value at one instant swings
                     by +-15 % (water drop at rest, 20 per diameter); `pressure_jump_end` is
                     the value at the end
  spurious_speed     the largest |u| of the fluid, in units of sigma/mu (reference 0), sampled with
                     the jump and averaged over the run's second half: at one instant it is one
                     particle's speed, and two runs with the same settings read 0.0058 and
                     0.024 (square drop, 20 per D, 30 ms; docs/interface.md)
  spurious_speed_drop  the same of max |u - u_drop| over the drop's own particles, in the drop's
                     frame (the gas's speeds excluded)
  spurious_speed_drop_rms  the same of the rms of |u - u_drop| over the drop's particles
  spurious_speed_end   max |u| of the fluid at the end (one instant)
  drop_speed         |u_drop|, the drop's centre-of-mass speed, in units of sigma/mu (reference 0:
                     a drop at rest that moves as a whole shows a momentum error, not a current)
  escaped_particles  drop particles farther than R + 3 dx from x_c (reference 0)
  centroid_drift     |x_c(t_end) - x_c(0)| / R
Axisymmetric runs: m is the ring mass, so m/rho is the ring volume; the centre is (0, z_c),
averages are ring-mass weighted, and the sphere's formulas apply.
Series: kinetic energy and the largest speed against time.
"""
from __future__ import annotations

import math

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, SeriesAxes, hookimpl
from sphkit.operators import kinetic_energy_and_max_speed


class DropCheckConfig(PluginConfig):
    phase: str = F(description="the drop's phase")
    radius: float | None = F(None, gt=0.0, description="expected radius R [m]; none: from the drop's own "
                                                       "volume sum m/rho at the end")
    radius_tolerance: float = F(0.02, gt=0.0)
    pressure_tolerance: float = F(0.05, gt=0.0)
    spurious_tolerance: float = F(1e-3, gt=0.0, description="goal for max |u| mu / sigma")
    jump_every: int = F(20, ge=1, description="sample the Laplace jump every this many steps")


def volume_radius(volumes: np.ndarray, dim: int) -> float:
    """Radius of the circle (2D) or sphere (3D) of the given total volume."""
    v = float(np.sum(volumes))
    return math.sqrt(v / math.pi) if dim == 2 else (3.0 * v / (4.0 * math.pi)) ** (1.0 / 3.0)


def centre(x: np.ndarray, m: np.ndarray, axisymmetric: bool = False) -> np.ndarray:
    """Mass centre; in an axisymmetric run (r, z) it lies on the axis, (0, z_c) (ring masses)."""
    xc = np.average(x, axis=0, weights=m)
    if axisymmetric:
        xc[0] = 0.0
    return xc


def shape_metrics(x: np.ndarray, m: np.ndarray, volumes: np.ndarray, dim: int, dx: float,
                  axisymmetric: bool = False) -> tuple[float, float, float]:
    """(R from the volume, radius from the second moment, std of the outer particles' distances / R).
    Axisymmetric: volumes are ring volumes, the moment a ring-mass average, the sphere's formulas."""
    xc = centre(x, m, axisymmetric)
    d = np.linalg.norm(x - xc, axis=1)
    if axisymmetric:
        dim = 3
    R = volume_radius(volumes, dim)
    moment = float(np.average(d ** 2, weights=m)) if axisymmetric else float(np.mean(d ** 2))
    radius = math.sqrt(2.0 * moment) if dim == 2 else math.sqrt(5.0 / 3.0 * moment)
    outer = d > radius - 1.5 * dx
    return R, radius, float(np.std(d[outer]) / R) if outer.any() else float("nan")


class DropCheck(Physics):
    name = "drop_check"
    stage = "analysis"
    section = "analysis"
    summary = "drop shape, Laplace pressure, spurious currents and stability"
    Config = DropCheckConfig
    phase_config = ("phase",)
    axisymmetric = True  # ring volumes m/rho, the sphere's radius and jump 2 sigma / R

    def setup(self, sim):
        self.axi = bool(getattr(getattr(sim, "scene", None), "axisymmetric", False))
        self.dim3 = 3 if self.axi else sim.dim  # the dimension of the drop's geometry
        self.k = self.phase_index(sim, self.config.phase)
        self.x0 = self._centroid(sim)
        self.t, self.e, self.v = [], [], []
        self.jumps: list[tuple[float, float]] = []
        self.speeds: list[tuple[float, float, float, float]] = []  # t, max fluid, max and rms drop frame
        self.steps = 0
        self.after_step(sim)

    def _drop(self, sim):
        P = sim.particles
        return (P["phase"] == self.k) & (P["mobile"] == 1)

    def _centroid(self, sim):
        sel = self._drop(sim)
        P = sim.particles
        return centre(P["x"][sel], P["m"][sel], self.axi)

    def after_step(self, sim):
        P = sim.particles
        e, v = kinetic_energy_and_max_speed(P["m"], P["u"], P["mobile"])
        self.t.append(sim.t)
        self.e.append(e)
        self.v.append(v)
        if self.steps % self.config.jump_every == 0:
            self.jumps.append((sim.t, self._jump(sim)[0]))
            self.speeds.append((sim.t, v, *self._drop_frame_speeds(sim)))
        self.steps += 1

    def _drop_velocity(self, P, drop) -> np.ndarray:
        """The drop's mass-weighted velocity (axisymmetric: its axial part only, a ring's u_r is no
        translation)."""
        m = P["m"][drop]
        u_drop = (m[:, None] * P["u"][drop]).sum(axis=0) / m.sum()
        if self.axi:
            u_drop[0] = 0.0
        return u_drop

    def _drop_frame_speeds(self, sim) -> tuple[float, float]:
        """(max, rms) of |u - u_drop| over the drop's particles."""
        P = sim.particles
        drop = self._drop(sim)
        if not drop.any():
            return float("nan"), float("nan")
        rel = np.linalg.norm(P["u"][drop] - self._drop_velocity(P, drop), axis=1)
        return float(rel.max()), float(np.sqrt(np.mean(rel ** 2)))

    def _jump(self, sim, R: float | None = None) -> tuple[float, float]:
        """(mean p inside R/2 minus mean p of the gas beyond R + 3h, the reference jump)."""
        P = sim.particles
        drop = self._drop(sim)
        if R is None:
            R = self.config.radius or volume_radius(P["m"][drop] / P["rho"][drop], self.dim3)
        d = np.linalg.norm(P["x"] - self._centroid(sim), axis=1)
        inside = drop & (d < 0.5 * R)
        gas = (P["mobile"] == 1) & (P["phase"] != self.k) & (d > R + 3 * sim.h)
        jump = float(P["p"][inside].mean() - P["p"][gas].mean()) if inside.any() and gas.any() else float("nan")
        sigma = sim.scene.phases[self.config.phase].get("sigma") or 0.0
        return jump, (sigma / R if self.dim3 == 2 else 2 * sigma / R)

    def diagnostics(self, sim):
        c = self.config
        P = sim.particles
        props = sim.scene.phases[c.phase]
        sigma, mu = props.get("sigma") or 0.0, props.get("mu") or 0.0
        drop = self._drop(sim)
        xc = self._centroid(sim)
        d = np.linalg.norm(P["x"] - xc, axis=1)
        R_vol, radius, shape = shape_metrics(P["x"][drop], P["m"][drop], P["m"][drop] / P["rho"][drop],
                                             sim.dim, sim.dx, self.axi)
        R = c.radius if c.radius is not None else R_vol
        shape *= R_vol / R
        jump_end, jump_ref = self._jump(sim, R)
        tj, pj = np.array(self.jumps + [(sim.t, jump_end)]).T
        jump = float(np.nanmean(pj[tj >= 0.5 * sim.t]))
        speed_end = float(np.linalg.norm(P["u"][P["mobile"] == 1], axis=1).max())  # not mirror particles
        ts, *samples = np.array(self.speeds + [(sim.t, speed_end, *self._drop_frame_speeds(sim))]).T
        second = ts >= 0.5 * sim.t
        speed, speed_drop, rms_drop = (float(np.nanmean(v[second])) for v in samples)
        u_drop = self._drop_velocity(P, drop)
        scale = mu / sigma if sigma > 0 and mu > 0 else float("nan")
        drop_speed = float(np.linalg.norm(u_drop)) * scale
        escaped = int(np.sum(drop & (d > R + 3 * sim.dx)))
        drift = float(np.linalg.norm(xc - self.x0) / R)
        out = {
            "radius_error": {"value": radius, "reference": R, "error": abs(radius - R) / R,
                             "tolerance": c.radius_tolerance},
            "shape_deviation": {"value": shape, "reference": 0.0, "error": shape, "tolerance": c.radius_tolerance},
            **{name: {"value": v * scale, "reference": 0.0, "error": v * scale, "tolerance": c.spurious_tolerance}
               for name, v in (("spurious_speed", speed), ("spurious_speed_drop", speed_drop),
                               ("spurious_speed_drop_rms", rms_drop), ("spurious_speed_end", speed_end))},
            "drop_speed": {"value": drop_speed, "reference": 0.0, "error": drop_speed,
                           "tolerance": c.spurious_tolerance},
            "escaped_particles": {"value": escaped, "reference": 0, "error": escaped, "tolerance": 0},
            "centroid_drift": {"value": drift, "reference": 0.0, "error": drift, "tolerance": 0.02},
            "max_kinetic_energy": {"value": float(np.max(self.e)), "reference": float(self.e[0]),
                                   "error": float(np.max(self.e[len(self.e) // 2:])),
                                   "tolerance": float("nan")},
        }
        if sigma > 0:
            out["pressure_jump"] = {"value": jump, "reference": jump_ref,
                                    "error": abs(jump - jump_ref) / jump_ref, "tolerance": c.pressure_tolerance}
            out["pressure_jump_end"] = {"value": jump_end, "reference": jump_ref,
                                        "error": abs(jump_end - jump_ref) / jump_ref, "tolerance": float("nan")}
        return out

    def series_axes(self, sim):
        per = "/m" if sim.dim == 2 and not sim.scene.axisymmetric else ""
        return SeriesAxes(units={"kinetic_energy": f"J{per}", "max_speed": "m/s", "pressure_jump": "Pa"},
                          labels={"kinetic_energy": "kinetic energy", "max_speed": "largest speed",
                                  "pressure_jump": "pressure jump"})

    def series(self):
        return {"t": np.array(self.t), "kinetic_energy": np.array(self.e), "max_speed": np.array(self.v),
                "jump_t": np.array([t for t, _ in self.jumps]), "pressure_jump": np.array([j for _, j in self.jumps])}


@hookimpl
def sphkit_physics():
    return [DropCheck]
