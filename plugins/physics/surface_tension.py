"""Surface tension by the continuum surface force (Brackbill et al. 1992; Morris 2000), weighted
toward the heavy phase, with a static contact angle at walls.

Colour c = 1 in the phase that has a surface tension `sigma` (the liquid), 0 elsewhere.

    n_a      = sum_b V_b (c_b - c_a) grad_a W_ab                       (interface normal, into the liquid)
    kappa_a  = -div(n^)_a over the particles with |n| > threshold / h, by a first-order
               corrected divergence (exact for linear fields in the thin interface band)
    a_a     += sigma kappa_a g_a / rho_a,  g_a = sum_b V_b (2 rho_a/(rho_a + rho_b)) (c_b - c_a) grad_a W_ab

The weight 2 rho_a/(rho_a + rho_b) puts the force on the liquid side of the interface (at a
density ratio 1000 the gas particles would otherwise take accelerations 1000 times larger).
Wetting: next to a wall the unit normal is replaced by n^ = t_w sin(theta) - n_w cos(theta)
(n_w the wall normal into the fluid, t_w the tangent toward the liquid), which makes the
curvature drive the contact line to the angle theta (measured inside the liquid).
dt limit 0.25 sqrt(rho_mean h^3 / (2 pi sigma)) (Brackbill et al. 1992).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from pydantic import Field as F

from sphkit.api import PhaseProperty, Physics, PluginConfig, hookimpl


class SurfaceTensionConfig(PluginConfig):
    contact_angle: float | None = F(None, gt=0.0, lt=180.0,
                                    description="static contact angle at walls [deg], inside the liquid; none: no wetting model")
    normal_threshold: float = F(0.2, gt=0.0, le=1.0,
                                description="|n| h above which a particle is on the interface")
    weighting: str = F("heavy", pattern="^(heavy|symmetric)$",
                       description="heavy: the force acts on the liquid side; symmetric: plain CSF")


@njit(parallel=True, cache=True)
def interface_normals(offsets, idx, rij, f, m, rho, colour, phase, mobile, heavy, thr,
                      cos_t, sin_t, wetting, nrm, unit, valid, grad_w, wall):
    n = m.shape[0]
    dim = nrm.shape[1]
    for a in prange(n):
        valid[a] = 0
        for d in range(dim):
            nrm[a, d] = 0.0
            unit[a, d] = 0.0
            grad_w[a, d] = 0.0
        if not mobile[a]:
            continue
        ca = colour[phase[a]]
        for d in range(dim):
            wall[a, d] = 0.0
        has_wall = False
        for k in range(offsets[a], offsets[a + 1]):
            fk = f[k]
            if fk == 0.0:
                continue
            b = idx[k]
            vb = m[b] / rho[b]
            if not mobile[b]:
                has_wall = True
                for d in range(dim):
                    wall[a, d] += vb * fk * rij[k, d]  # points toward the wall
                continue
            dc = colour[phase[b]] - ca
            if dc == 0.0:
                continue
            wgt = 2.0 * rho[a] / (rho[a] + rho[b]) if heavy else 1.0
            for d in range(dim):
                nrm[a, d] += vb * dc * fk * rij[k, d]
                grad_w[a, d] += wgt * vb * dc * fk * rij[k, d]
        s = 0.0
        for d in range(dim):
            s += nrm[a, d] * nrm[a, d]
        s = math.sqrt(s)
        if s <= thr:
            continue
        valid[a] = 1
        for d in range(dim):
            unit[a, d] = nrm[a, d] / s
        if wetting and has_wall:
            sw = 0.0
            for d in range(dim):
                sw += wall[a, d] * wall[a, d]
            if sw > 0.0:
                sw = math.sqrt(sw)
                dot = 0.0
                for d in range(dim):
                    wall[a, d] = -wall[a, d] / sw  # wall normal into the fluid
                    dot += unit[a, d] * wall[a, d]
                st = 0.0
                for d in range(dim):
                    t = unit[a, d] - dot * wall[a, d]  # tangent toward the liquid
                    st += t * t
                if st > 1e-24:
                    st = math.sqrt(st)
                    for d in range(dim):
                        unit[a, d] = (unit[a, d] - dot * wall[a, d]) / st * sin_t - wall[a, d] * cos_t


@njit(parallel=True, cache=True)
def curvature_force(offsets, idx, rij, r, f, m, rho, mobile, valid, unit, grad_w, sigma,
                    dim, kappa, du, g_all, m_all, inv_all):
    """kappa = -div(n^) by a first-order-corrected divergence over the interface particles:
    div = trace(G M^-1), G = sum V_b (n^_b - n^_a) (x) grad W, M = sum V_b (x_b - x_a) (x) grad W.
    It is exact for a linear field whatever the neighbourhood, which matters here: the
    interface particles form a thin band, where the plain or scalar-normalised divergence
    overestimates the curvature (measured by up to 40 %)."""
    n = m.shape[0]
    for a in prange(n):
        kappa[a] = 0.0
        if not (mobile[a] and valid[a]):
            continue
        g = g_all[a]  # per-particle scratch: no allocation inside the loop
        mm = m_all[a]
        g[:, :] = 0.0
        mm[:, :] = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            fk = f[k]
            if fk == 0.0:
                continue
            b = idx[k]
            if not (mobile[b] and valid[b]):
                continue
            vb = m[b] / rho[b] * fk
            for i in range(dim):
                for j in range(dim):
                    g[i, j] += vb * (unit[b, i] - unit[a, i]) * rij[k, j]
                    mm[i, j] -= vb * rij[k, i] * rij[k, j]
        div = 0.0  # assigned before the branches: numba's parfor needs it so
        det = 0.0
        if dim == 1:
            det = mm[0, 0]
            if det == 0.0:
                continue
            div = g[0, 0] / det
        elif dim == 2:
            det = mm[0, 0] * mm[1, 1] - mm[0, 1] * mm[1, 0]
            if abs(det) < 1e-12 * (mm[0, 0] * mm[1, 1] + 1e-300):
                continue
            i00, i01, i10, i11 = mm[1, 1] / det, -mm[0, 1] / det, -mm[1, 0] / det, mm[0, 0] / det
            div = g[0, 0] * i00 + g[0, 1] * i10 + g[1, 0] * i01 + g[1, 1] * i11
        else:
            c00 = mm[1, 1] * mm[2, 2] - mm[1, 2] * mm[2, 1]
            c01 = mm[1, 2] * mm[2, 0] - mm[1, 0] * mm[2, 2]
            c02 = mm[1, 0] * mm[2, 1] - mm[1, 1] * mm[2, 0]
            det = mm[0, 0] * c00 + mm[0, 1] * c01 + mm[0, 2] * c02
            if abs(det) < 1e-300:
                continue
            inv = inv_all[a]
            inv[0, 0] = c00 / det
            inv[1, 0] = c01 / det
            inv[2, 0] = c02 / det
            inv[0, 1] = (mm[0, 2] * mm[2, 1] - mm[0, 1] * mm[2, 2]) / det
            inv[1, 1] = (mm[0, 0] * mm[2, 2] - mm[0, 2] * mm[2, 0]) / det
            inv[2, 1] = (mm[0, 1] * mm[2, 0] - mm[0, 0] * mm[2, 1]) / det
            inv[0, 2] = (mm[0, 1] * mm[1, 2] - mm[0, 2] * mm[1, 1]) / det
            inv[1, 2] = (mm[0, 2] * mm[1, 0] - mm[0, 0] * mm[1, 2]) / det
            inv[2, 2] = (mm[0, 0] * mm[1, 1] - mm[0, 1] * mm[1, 0]) / det
            div = 0.0
            for i in range(3):
                for kk in range(3):
                    div += g[i, kk] * inv[kk, i]
        kap = -div
        kappa[a] = kap
        for d in range(dim):
            du[a, d] += sigma * kap * grad_w[a, d] / rho[a]


class SurfaceTension(Physics):
    name = "surface_tension"
    stage = "interface"
    summary = "CSF surface tension weighted toward the heavy phase; static contact angle at walls"
    Config = SurfaceTensionConfig
    phase_properties = {"sigma": PhaseProperty(None, "surface tension against the other phase [N/m]", ge=0.0)}

    @classmethod
    def needed(cls, scene, config):
        with_sigma = [p for p in scene.fluid_phases if (scene.phases[p].get("sigma") or 0) > 0]
        if len(scene.fluid_phases) > 1 and with_sigma:
            return True, f"two fluid phases and sigma of {with_sigma[0]}"
        if with_sigma:
            return False, "a phase has sigma but the scene has one fluid phase (no interface)"
        return False, "no phase has a surface tension"

    def _sigma(self, phases) -> tuple[float, np.ndarray]:
        names = list(phases)
        sig = np.array([phases[p].get("sigma") or 0.0 for p in names])
        return float(sig.max()), (sig > 0).astype(np.float64)

    def dt_estimate(self, scene):
        sigma, _ = self._sigma(scene.phases)
        rho = np.mean([scene.phases[p]["rho0"] for p in scene.fluid_phases])
        return 0.25 * math.sqrt(rho * scene.h ** 3 / (2 * math.pi * sigma))

    def setup(self, sim):
        self.sigma, self.colour = self._sigma(sim.scene.phases)
        self.dt = self.dt_estimate(sim.scene)
        theta = math.radians(self.config.contact_angle or 90.0)
        self.cos_t, self.sin_t = math.cos(theta), math.sin(theta)
        self._alloc(sim.particles.n, sim.dim)

    def _alloc(self, n, dim):
        self.nrm = np.zeros((n, dim))
        self.unit = np.zeros((n, dim))
        self.grad_w = np.zeros((n, dim))
        self.valid = np.zeros(n, dtype=np.int8)
        self.kappa = np.zeros(n)
        self.wall = np.zeros((n, dim))
        self.g_all = np.zeros((n, 3, 3))
        self.m_all = np.zeros((n, 3, 3))
        self.inv_all = np.zeros((n, 3, 3))

    def rates(self, sim):
        P, nb = sim.particles, sim.nbrs
        if self.kappa.size != P.n:
            self._alloc(P.n, sim.dim)
        interface_normals(nb.offsets, nb.idx, nb.rij, nb.f, P["m"], P["rho"], self.colour,
                          P["phase"], P["mobile"], self.config.weighting == "heavy",
                          self.config.normal_threshold / sim.h, self.cos_t, self.sin_t,
                          self.config.contact_angle is not None, self.nrm, self.unit,
                          self.valid, self.grad_w, self.wall)
        curvature_force(nb.offsets, nb.idx, nb.rij, nb.r, nb.f, P["m"], P["rho"], P["mobile"],
                        self.valid, self.unit, self.grad_w, self.sigma, sim.dim, self.kappa,
                        P.rate("u"), self.g_all, self.m_all, self.inv_all)

    def dt_limit(self, sim):
        return self.dt


@hookimpl
def sphkit_physics():
    return [SurfaceTension]
