"""Solid walls of fixed dummy particles (Adami, Hu & Adams, JCP 231, 2012).

Before every rate evaluation each wall particle w takes its values from the fluid around it:

    p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf) / sum_f W_wf
    rho_w = rho_0 + (p_w - p_r)/c^2
    u_bc_w = 2 u_w - sum_f u_f W_wf / sum_f W_wf     (no-slip; free-slip: the fluid average)

The fluid then feels the wall through the ordinary continuity and momentum terms: the wall's
pressure stops penetration, its mirrored velocity enforces no-slip in the viscous term.
"""
from __future__ import annotations

from numba import njit, prange
from pydantic import Field as F

from sphkit.api import Field, Physics, PluginConfig, hookimpl


class WallsConfig(PluginConfig):
    no_slip: bool = F(True, description="no-slip (true) or free-slip (false) walls")
    clamp_pressure: bool = F(True, description="wall pressure never below the background pressure "
                                                "(keeps fluid from sticking to walls at a free surface)")


@njit(parallel=True, cache=True)
def extrapolate_to_walls(offsets, idx, rij, w, u, rho, p, phase, mobile, rho0, c, p_r, g,
                         no_slip, clamp, u_bc):
    n, dim = u.shape
    for a in prange(n):
        if mobile[a]:
            for d in range(dim):
                u_bc[a, d] = u[a, d]
            continue
        sw = 0.0
        sp = 0.0
        sgr = 0.0
        sux = 0.0
        suy = 0.0
        suz = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = idx[k]
            wk = w[k]
            if not mobile[b] or wk == 0.0:
                continue
            sw += wk
            sp += p[b] * wk
            gr = 0.0
            for d in range(dim):
                gr += g[d] * rij[k, d]
            sux += u[b, 0] * wk
            if dim > 1:
                suy += u[b, 1] * wk
            if dim > 2:
                suz += u[b, 2] * wk
            sgr += rho[b] * gr * wk
        ka = phase[a]
        if sw > 0.0:
            pw = (sp + sgr) / sw
            if clamp and pw < p_r[ka]:
                pw = p_r[ka]
            p[a] = pw
            rho[a] = rho0[ka] + (pw - p_r[ka]) / (c[ka] * c[ka])
            for d in range(dim):
                ubar = (sux if d == 0 else (suy if d == 1 else suz)) / sw
                u_bc[a, d] = 2.0 * u[a, d] - ubar if no_slip else ubar
        else:
            p[a] = p_r[ka]
            rho[a] = rho0[ka]
            for d in range(dim):
                u_bc[a, d] = u[a, d]


class Walls(Physics):
    name = "walls"
    stage = "boundary"
    summary = "fixed dummy-particle walls: pressure extrapolation, no-slip by mirrored velocity"
    Config = WallsConfig

    @classmethod
    def needed(cls, scene, config):
        if scene.n_wall:
            return True, f"the scene has {scene.n_wall} wall particles"
        return False, "no wall bodies"

    def fields(self, scene):
        return [Field("u_bc", components="dim", doc="velocity presented to the viscous term [m/s]"),
                Field("p", doc="pressure [Pa]")]

    def prepare(self, sim):
        P, nb = sim.particles, sim.nbrs
        extrapolate_to_walls(nb.offsets, nb.idx, nb.rij, nb.w, P["u"], P["rho"], P["p"],
                             P["phase"], P["mobile"], sim.phases["rho0"], sim.phases["c"],
                             sim.phases["p_r"], sim.gravity, self.config.no_slip,
                             self.config.clamp_pressure, P["u_bc"])


@hookimpl
def sphkit_physics():
    return [Walls]
