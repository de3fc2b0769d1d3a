"""Particle shifting: keeps the particle distribution regular (Lind et al. 2012; Sun et al. 2017).

After each step a fluid particle moves by

    dr_a = -A h^2 Ma sum_b V_b (1 + R (W_ab / W(dx))^n) grad_a W_ab ,  Ma = |u|_max / c,

capped at `max_shift` dx, and its velocity is corrected to the new position to first order,
u_a += (dr_a . grad) u_a. The R-term (R = 0.2, n = 4) is the anti-clumping correction of Lind
et al. Particles whose kernel is truncated (a free surface: sum V_b W_ab < `surface_threshold`)
are not shifted, so a free surface does not diffuse. It runs after each step on the pair list
updated to the end-of-step positions (until June 2026 it used the geometry of the step's
midpoint evaluation).
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field as F

from sphkit.api import Field, PairTerm, Physics, PluginConfig, hookimpl, w_and_f, w_self
from sphkit.operators import component


class ShiftingConfig(PluginConfig):
    coefficient: float = F(2.0, gt=0.0, le=20.0, description="A in dr = -A h^2 Ma grad C")
    anti_clump: float = F(0.2, ge=0.0, le=1.0, description="R of the anti-clumping term")
    max_shift: float = F(0.05, gt=0.0, le=0.5, description="largest shift per step [dx]")
    surface_threshold: float = F(0.9, ge=0.0, le=1.0,
                                 description="no shift where sum V_b W_ab (with self) is below this")
    correct_velocity: bool = F(True, description="Taylor-correct u to the shifted position")


@njit(inline="always")
def _shift_sums(vb, w, f, rx, ry, rz, R, w_dx, gradient):
    q = w / w_dx
    fac = vb * (1.0 + R * q * q * q * q) * f if gradient else 0.0
    return vb * w, fac * rx, fac * ry, fac * rz


@njit(inline="always")
def concentration(a, b, w, f, rx, ry, rz, m, rho, phase, R, w_dx):
    """Kernel sum and the anti-clumping gradient over fluid of a's phase."""
    return _shift_sums(m[b] / rho[b], w, f, rx, ry, rz, R, w_dx, phase[b] == phase[a])


@njit(inline="always")
def concentration_walls(a, b, w, f, rx, ry, rz, m, rho, phase, mobile, rho0, V_wall, rho_wall,
                        R, w_dx):
    """As concentration, with walls counted at the volume they present to a."""
    if mobile[b]:
        return _shift_sums(m[b] / rho[b], w, f, rx, ry, rz, R, w_dx, phase[b] == phase[a])
    ka = phase[a]
    return _shift_sums(rho0[ka] * V_wall[b] / rho_wall[b, ka], w, f, rx, ry, rz, R, w_dx, True)


@njit(inline="always")
def shift_vector(a, acc, dim, m, rho, shift_dr, shift_du, scale, w0, max_shift, threshold):
    """dr = -scale grad C, capped; none where the kernel is truncated (a free surface)."""
    for d in range(dim):
        shift_dr[a, d] = 0.0
        shift_du[a, d] = 0.0
    if w0 * m[a] / rho[a] + acc[0] < threshold:
        return
    s = 0.0
    for d in range(dim):
        shift_dr[a, d] = -scale * acc[1 + d]
        s += shift_dr[a, d] * shift_dr[a, d]
    s = np.sqrt(s)
    if s > max_shift:
        for d in range(dim):
            shift_dr[a, d] *= max_shift / s


@njit(inline="always")
def velocity_gradient_along_shift(a, b, f, rx, ry, rz, dim, m, rho, u, shift_dr):
    """(dr_a . grad) u_a, the first-order velocity correction to the shifted position."""
    proj = shift_dr[a, 0] * rx
    if dim > 1:
        proj += shift_dr[a, 1] * ry
    if dim > 2:
        proj += shift_dr[a, 2] * rz
    proj *= m[b] / rho[b] * f
    return ((u[b, 0] - u[a, 0]) * proj, (component(u, b, 1, dim) - component(u, a, 1, dim)) * proj,
            (component(u, b, 2, dim) - component(u, a, 2, dim)) * proj)


@njit(inline="always")
def store_correction(a, acc, dim, shift_du):
    for d in range(dim):
        shift_du[a, d] = acc[d]


@njit(inline="always")
def apply_shift(a, dim, x, u, shift_dr, shift_du):
    for d in range(dim):
        x[a, d] += shift_dr[a, d]
        u[a, d] += shift_du[a, d]


class Shifting(Physics):
    name = "shifting"
    stage = "regularize"
    summary = "particle shifting with velocity correction (numerical regularisation)"
    Config = ShiftingConfig
    requires = ("c",)

    def fields(self, scene):
        return [Field("shift_dr", components="dim", doc="shift of the last step [m]"),
                Field("shift_du", components="dim", doc="velocity correction of the last step [m/s]")]

    def setup(self, sim):
        self.w_dx = w_and_f(sim.dx, sim.kernel, sim.dim, sim.h)[0]
        self.w0 = w_self(sim.kernel, sim.dim, sim.h)

    def pair_terms(self, scene):
        walls = scene.n_wall > 0
        cfg = self.config
        terms = [PairTerm("shift", "fluid-any" if walls else "fluid-fluid", hook="after_step",
                          pair=concentration_walls if walls else concentration, sums=4,
                          finish=shift_vector, writes=("shift_dr", "shift_du"),
                          args=("R", "w_dx", "scale", "w0", "max_shift", "threshold"))]
        if cfg.correct_velocity:
            terms.append(PairTerm("velocity_correction", "fluid-fluid", hook="after_step",
                                  pair=velocity_gradient_along_shift, sums=3, finish=store_correction,
                                  writes=("shift_du",)))
        terms.append(PairTerm("apply", "fluid", hook="after_step", finish=apply_shift,
                              writes=("x", "u")))
        return terms

    def pair_args(self, sim):
        cfg = self.config
        mach = sim.max_speed / float(np.max(sim.phases["c"]))
        return {"R": cfg.anti_clump, "w_dx": self.w_dx, "scale": cfg.coefficient * sim.h ** 2 * mach,
                "w0": self.w0, "max_shift": cfg.max_shift * sim.dx, "threshold": cfg.surface_threshold}


@hookimpl
def sphkit_physics():
    return [Shifting]
