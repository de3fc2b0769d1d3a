"""Mode-2 oscillation of a drop in a gas against the inviscid linear theory.

The deformation is the mass-weighted second-moment anisotropy of the drop about its centre,

    e(t) = (<dx^2> - <dy^2>) / (<dx^2> + <dy^2>),

a sum over every drop particle (no single particle decides it). Its zero crossings give the
period; the peaks of |e| give the damping rate. `start_energy_ratio` is the drop's kinetic
energy where e first crosses zero after its first peak (the shape is round again: the energy
is all kinetic) over its kinetic energy at the start: 1 less the viscous loss if the start
adds nothing (a drop cut from a lattice with a uniform pressure releases surface energy: 2.0
measured with the cubic spline at 10 per D, docs/interface.md). `turning_energy_ratio`: the
kinetic energy at the turning points (peaks of |e|) over that at the crossings, 0 for a clean
mode (the period and decay can look right in a drop that is mostly noise). (Escaped particles: analysis.drop_check.) Reference (R from the drop's own area or
volume, sum m/rho):

    2D (a cylinder):   omega^2 = n (n^2 - 1) sigma / ((rho_l + rho_g) R^3)
    3D (Lamb 1932):    omega^2 = n (n-1)(n+1)(n+2) sigma / (((n+1) rho_l + n rho_g) R^3)
                       (also in axisymmetric runs, a sphere; e from ring masses, <dx^2> = <r^2>/2)

with n = 2. The viscous decay rate is reported against the liquid-only irrotational estimate
gamma = 2 n (n-1) nu_l / R^2 (2D) or (n-1)(2n+1) nu_l / R^2 (3D, Lamb), for orientation:
the gas and the boundary layer at the interface add to it.
"""
from __future__ import annotations

import math

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, SeriesAxes, hookimpl
from sphkit_plugins.probes.drop_check import volume_radius


class DropOscillationConfig(PluginConfig):
    phase: str = F(description="the drop's phase")
    gas: str | None = F(None, description="the surrounding phase (default: the other fluid phase)")
    period_tolerance: float = F(0.03, gt=0.0, description="goal for the period's relative error")


def anisotropy(x: np.ndarray, m: np.ndarray) -> float:
    """(<dx^2> - <dy^2>) / (<dx^2> + <dy^2>) about the mass centre."""
    xc = np.average(x, axis=0, weights=m)
    d = x - xc
    sx = float(np.average(d[:, 0] ** 2, weights=m))
    sy = float(np.average(d[:, 1] ** 2, weights=m))
    return (sx - sy) / (sx + sy)


def anisotropy_axisymmetric(x: np.ndarray, m: np.ndarray) -> float:
    """The same for ring particles (r, z) with ring masses m: <dx^2> = <r^2>/2 about the axis
    and <dz^2> about the mass centre z_c, so a sphere reads 0 and an oblate drop > 0."""
    zc = float(np.average(x[:, 1], weights=m))
    sx = 0.5 * float(np.average(x[:, 0] ** 2, weights=m))
    sz = float(np.average((x[:, 1] - zc) ** 2, weights=m))
    return (sx - sz) / (sx + sz)


def period_from_crossings(t: np.ndarray, e: np.ndarray) -> tuple[float, int]:
    """Mean period from the interpolated zero crossings of e (two per period); nan if < 3."""
    s = np.sign(e)
    idx = np.nonzero(s[:-1] * s[1:] < 0)[0]
    if len(idx) < 3:
        return float("nan"), len(idx)
    tc = t[idx] - e[idx] * (t[idx + 1] - t[idx]) / (e[idx + 1] - e[idx])
    return float(2.0 * (tc[-1] - tc[0]) / (len(tc) - 1)), len(tc)


def start_energy_ratio(t: np.ndarray, e: np.ndarray, ke: np.ndarray) -> float:
    """ke where e first changes sign after its first peak (|e| above half its largest value),
    interpolated, over ke[0]; nan if e never gets there or ke[0] is 0."""
    if ke.size < 3 or not ke[0] > 0.0:
        return float("nan")
    big = np.nonzero(np.abs(e) > 0.5 * np.max(np.abs(e)))[0]
    if big.size == 0:
        return float("nan")
    s = np.sign(e[big[0]:])
    cut = np.nonzero(s[:-1] * s[1:] < 0)[0]
    if cut.size == 0:
        return float("nan")
    i = big[0] + cut[0]
    w = e[i] / (e[i] - e[i + 1])
    return float(((1.0 - w) * ke[i] + w * ke[i + 1]) / ke[0])


def turning_energy_ratio(e: np.ndarray, ke: np.ndarray) -> float:
    """Mean kinetic energy at the peaks of |e| (the turning points: a clean mode-2 oscillation holds
    its energy as surface energy there) over the mean at the zero crossings of e (all kinetic),
    after the first crossing; 0 for a clean oscillation, toward 1 when the drop's kinetic energy is
    mostly motion that is not the mode (noise, other modes). nan with fewer than 3 crossings."""
    s = np.sign(e)
    cuts = np.nonzero(s[:-1] * s[1:] < 0)[0]
    if len(cuts) < 3:
        return float("nan")
    at_peaks = [ke[i0 + int(np.argmax(np.abs(e[i0:i1 + 1])))] for i0, i1 in zip(cuts[:-1], cuts[1:])]
    w = e[cuts] / (e[cuts] - e[cuts + 1])
    at_crossings = (1.0 - w) * ke[cuts] + w * ke[cuts + 1]
    mean_crossing = float(np.mean(at_crossings))
    return float(np.mean(at_peaks)) / mean_crossing if mean_crossing > 0.0 else float("nan")


def decay_rate(t: np.ndarray, e: np.ndarray) -> float:
    """Fitted exponential rate of the peaks of |e| between zero crossings; nan if < 2 peaks."""
    s = np.sign(e)
    cuts = np.nonzero(s[:-1] * s[1:] < 0)[0]
    if len(cuts) < 3:
        return float("nan")
    peaks_t, peaks_e = [], []
    for i0, i1 in zip(cuts[:-1], cuts[1:]):
        j = i0 + int(np.argmax(np.abs(e[i0:i1 + 1])))
        peaks_t.append(t[j])
        peaks_e.append(abs(e[j]))
    if len(peaks_e) < 2:
        return float("nan")
    return float(-np.polyfit(peaks_t, np.log(peaks_e), 1)[0])


class DropOscillation(Physics):
    name = "drop_oscillation"
    stage = "analysis"
    section = "analysis"
    summary = "mode-2 drop oscillation: period and damping against linear theory"
    Config = DropOscillationConfig
    phase_config = ("phase",)
    axisymmetric = True

    def setup(self, sim):
        self.k = self.phase_index(sim, self.config.phase)
        self.axi = bool(getattr(getattr(sim, "scene", None), "axisymmetric", False))
        self.t: list[float] = []
        self.e: list[float] = []
        self.ke: list[float] = []
        self.after_step(sim)

    def _drop(self, sim):
        P = sim.particles
        return (P["phase"] == self.k) & (P["mobile"] == 1)

    def after_step(self, sim):
        P = sim.particles
        sel = self._drop(sim)
        self.t.append(sim.t)
        shape = anisotropy_axisymmetric if self.axi else anisotropy
        self.e.append(shape(P["x"][sel], P["m"][sel]))
        self.ke.append(0.5 * float(np.sum(P["m"][sel] * np.sum(P["u"][sel] ** 2, axis=1))))

    def reference(self, sim) -> tuple[float, float, float]:
        """(R from the drop's own volume, omega, gamma) of the theory above."""
        P = sim.particles
        sel = self._drop(sim)
        dim = 3 if self.axi else sim.dim  # an axisymmetric drop is a sphere (ring volumes m/rho)
        R = volume_radius(P["m"][sel] / P["rho"][sel], dim)
        liquid = sim.scene.phases[self.config.phase]
        gas_name = self.config.gas or next(p for p in sim.scene.fluid_phases if p != self.config.phase)
        rho_l, rho_g = liquid["rho0"], sim.scene.phases[gas_name]["rho0"]
        sigma, nu = liquid.get("sigma") or 0.0, (liquid.get("mu") or 0.0) / rho_l
        n = 2
        if dim == 2:
            omega2 = n * (n * n - 1) * sigma / ((rho_l + rho_g) * R ** 3)
            gamma = 2.0 * n * (n - 1) * nu / R ** 2
        else:
            omega2 = n * (n - 1) * (n + 1) * (n + 2) * sigma / (((n + 1) * rho_l + n * rho_g) * R ** 3)
            gamma = (n - 1) * (2 * n + 1) * nu / R ** 2
        return R, math.sqrt(omega2), gamma

    def diagnostics(self, sim):
        cfg = self.config
        t, e = np.array(self.t), np.array(self.e)
        R, omega, gamma = self.reference(sim)
        period_ref = 2.0 * math.pi / omega
        period, crossings = period_from_crossings(t, e)
        rate = decay_rate(t, e)
        ratio = start_energy_ratio(t, e, np.array(self.ke))
        turning = turning_energy_ratio(e, np.array(self.ke))
        return {
            "period": {"value": period, "reference": period_ref,
                       "error": abs(period - period_ref) / period_ref, "tolerance": cfg.period_tolerance},
            "damping_rate": {"value": rate, "reference": gamma,
                             "error": abs(rate - gamma) / gamma if gamma > 0 else float("nan"),
                             "tolerance": float("nan")},
            "start_energy_ratio": {"value": ratio, "reference": 1.0, "error": abs(ratio - 1.0),
                                   "tolerance": float("nan")},
            "turning_energy_ratio": {"value": turning, "reference": 0.0, "error": turning,
                                     "tolerance": float("nan")},
            "zero_crossings": {"value": crossings, "reference": float("nan"), "error": float("nan"),
                               "tolerance": float("nan")},
        }

    def series_axes(self, sim):
        per = "" if self.axi or sim.dim == 3 else "/m"
        return SeriesAxes(units={"anisotropy": "-", "drop_kinetic_energy": f"J{per}"},
                          labels={"anisotropy": "deformation e", "drop_kinetic_energy": "the drop's kinetic energy"})

    def series(self):
        return {"t": np.array(self.t), "anisotropy": np.array(self.e), "drop_kinetic_energy": np.array(self.ke)}


@hookimpl
def sphkit_physics():
    return [DropOscillation]
