"""Particle shifting: keeps the particle distribution regular (Lind et al. 2012; Sun et al. 2017).

After each step a fluid particle moves by

    dr_a = -A h^2 Ma sum_b V_b (1 + R (W_ab / W(dx))^n) grad_a W_ab ,  Ma = |u|_max / c,

capped at `max_shift` dx, and its velocity is corrected to the new position to first order,
u_a += (dr_a . grad) u_a. The R-term (R = 0.2, n = 4) is the anti-clumping correction of Lind
et al. Particles whose kernel is truncated (a free surface: sum V_b W_ab < `surface_threshold`)
are not shifted, so a free surface does not diffuse. It uses the pair list of the last
evaluation (half a step old), which is accurate to O(dt) in the correction only.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, hookimpl, w_and_f, w_self


class ShiftingConfig(PluginConfig):
    coefficient: float = F(2.0, gt=0.0, le=20.0, description="A in dr = -A h^2 Ma grad C")
    anti_clump: float = F(0.2, ge=0.0, le=1.0, description="R of the anti-clumping term")
    max_shift: float = F(0.05, gt=0.0, le=0.5, description="largest shift per step [dx]")
    surface_threshold: float = F(0.9, ge=0.0, le=1.0,
                                 description="no shift where sum V_b W_ab (with self) is below this")
    correct_velocity: bool = F(True, description="Taylor-correct u to the shifted position")


@njit(parallel=True, cache=True)
def compute_shift(offsets, idx, rij, w, f, m, rho, phase, mobile, u, scale, R, w_dx, w0,
                  max_shift, threshold, correct, dr, du):
    n, dim = u.shape
    for a in prange(n):
        for d in range(dim):
            dr[a, d] = 0.0
            du[a, d] = 0.0
        if not mobile[a]:
            continue
        conc = w0 * m[a] / rho[a]
        gx = 0.0
        gy = 0.0
        gz = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            if f[k] == 0.0:
                continue
            b = idx[k]
            vb = m[b] / rho[b]
            conc += vb * w[k]
            if mobile[b] and phase[b] != phase[a]:
                continue
            q = w[k] / w_dx
            fac = vb * (1.0 + R * q * q * q * q) * f[k]
            gx += fac * rij[k, 0]
            if dim > 1:
                gy += fac * rij[k, 1]
            if dim > 2:
                gz += fac * rij[k, 2]
        if conc < threshold:
            continue
        s = 0.0
        for d in range(dim):
            dr[a, d] = -scale * (gx if d == 0 else (gy if d == 1 else gz))
            s += dr[a, d] * dr[a, d]
        s = np.sqrt(s)
        if s > max_shift:
            for d in range(dim):
                dr[a, d] *= max_shift / s
        if correct:
            for k in range(offsets[a], offsets[a + 1]):
                b = idx[k]
                if not mobile[b]:
                    continue
                vb = m[b] / rho[b]
                proj = 0.0
                for d in range(dim):
                    proj += dr[a, d] * rij[k, d]
                proj *= vb * f[k]  # (dr . grad_a W_ab) V_b
                for d in range(dim):
                    du[a, d] += (u[b, d] - u[a, d]) * proj


@njit(parallel=True, cache=True)
def apply_shift(x, u, dr, du):
    n, dim = x.shape
    for a in prange(n):
        for d in range(dim):
            x[a, d] += dr[a, d]
            u[a, d] += du[a, d]


class Shifting(Physics):
    name = "shifting"
    stage = "regularize"
    summary = "particle shifting with velocity correction (numerical regularisation)"
    Config = ShiftingConfig


    def setup(self, sim):
        n, dim = sim.particles["x"].shape
        self.dr = np.zeros((n, dim))
        self.du = np.zeros((n, dim))
        self.w_dx = w_and_f(sim.dx, sim.kernel, sim.dim, sim.h)[0]
        self.w0 = w_self(sim.kernel, sim.dim, sim.h)

    def after_step(self, sim):
        P, nb, cfg = sim.particles, sim.nbrs, self.config
        if self.dr.shape != P["x"].shape:
            self.dr = np.zeros_like(P["x"])
            self.du = np.zeros_like(P["x"])
        mach = sim.max_speed / float(np.max(sim.phases["c"]))
        scale = cfg.coefficient * sim.h ** 2 * mach
        compute_shift(nb.offsets, nb.idx, nb.rij, nb.w, nb.f, P["m"], P["rho"], P["phase"],
                      P["mobile"], P["u"], scale, cfg.anti_clump, self.w_dx, self.w0,
                      cfg.max_shift * sim.dx, cfg.surface_threshold, cfg.correct_velocity,
                      self.dr, self.du)
        apply_shift(P["x"], P["u"], self.dr, self.du)


@hookimpl
def sphkit_physics():
    return [Shifting]
