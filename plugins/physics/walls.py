"""Solid walls of fixed dummy particles (Adami, Hu & Adams, JCP 231, 2012).

Before every rate evaluation each wall particle w takes its values from the fluid around it:

    p_w = (sum_f p_f W_wf + g . sum_f rho_f r_wf W_wf) / sum_f W_wf     (not below p_floor)
    u_bc_w = 2 u_w - sum_f u_f W_wf / sum_f W_wf     (no-slip; free-slip: the fluid average)

Walls are not a phase: what a wall particle presents to a fluid particle a depends only on
a's phase k, never on the wall's label. The plugin provides, per wall particle,

    V_wall        its geometric volume dx^d;
    rho_wall[k]   rho_0,k + (p_w - p_r,k)/c_k^2, the density of phase k at the wall's pressure,

so pair terms give the wall the mass rho_0,k V_wall and the volume rho_0,k V_wall/rho_wall[k]
(the Adami density, computed with the fluid's own equation of state). p_floor is the lowest
background pressure of the fluid phases (`clamp_pressure`). The fluid then feels the wall
through the wall terms of continuity and momentum: the wall's pressure stops penetration,
its mirrored velocity enforces no-slip in the viscous term.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field as F

from sphkit.api import Field, PairTerm, Physics, PluginConfig, hookimpl
from sphkit.operators import component, dot_r


class WallsConfig(PluginConfig):
    no_slip: bool = F(True, description="no-slip (true) or free-slip (false) walls")
    clamp_pressure: bool = F(True, description="wall pressure never below the lowest background pressure "
                                                "(keeps fluid from sticking to walls at a free surface)")


@njit(inline="always")
def fluid_average(a, b, w, rx, ry, rz, dim, u, rho, p, g):
    """Shepard sums over the fluid around wall particle a (r = x_w - x_f)."""
    return (w, p[b] * w, rho[b] * dot_r(g, rx, ry, rz, dim) * w,
            component(u, b, 0, dim) * w, component(u, b, 1, dim) * w, component(u, b, 2, dim) * w)


@njit(inline="always")
def wall_values(a, acc, dim, u, p, u_bc, rho_wall, rho0, c, p_r, p_floor, clamp, no_slip):
    sw = acc[0]
    pw = p_floor
    if sw > 0.0:
        pw = (acc[1] + acc[2]) / sw
        if clamp and pw < p_floor:
            pw = p_floor
    p[a] = pw
    for k in range(rho_wall.shape[1]):
        rho_wall[a, k] = rho0[k] + (pw - p_r[k]) / (c[k] * c[k])
    for d in range(dim):
        if sw > 0.0:
            ubar = acc[3 + d] / sw
            u_bc[a, d] = 2.0 * u[a, d] - ubar if no_slip else ubar
        else:
            u_bc[a, d] = u[a, d]


class Walls(Physics):
    name = "walls"
    stage = "boundary"
    axisymmetric = True  # wall bodies reach across the axis (lo r < 0); fixed, not mirrored
    summary = "fixed dummy-particle walls: pressure extrapolation, no-slip by mirrored velocity"
    Config = WallsConfig

    @classmethod
    def needed(cls, scene, config):
        if scene.n_wall:
            return True, f"the scene has {scene.n_wall} wall particles"
        return False, "no wall bodies"

    def fields(self, scene):
        return [Field("u_bc", components="dim", doc="wall velocity presented to the viscous term [m/s]"),
                Field("p", doc="pressure [Pa]"),
                Field("V_wall", doc="volume of a wall particle [m^d] (0 on fluid)"),
                Field("rho_wall", components=len(scene.phases), keep_2d=True,
                      doc="density of each phase at the wall particle's pressure [kg/m^3]")]

    def setup(self, sim):
        P = sim.particles
        wall = P["mobile"] == 0
        P["V_wall"][wall] = P["m"][wall] / sim.phases["rho0"][P["phase"][wall]]
        fluid_phases = [sim.phases.names.index(p) for p in sim.scene.fluid_phases]
        self.p_floor = float(np.min(sim.phases["p_r"][fluid_phases])) if fluid_phases else 0.0
        P["rho_wall"][wall] = sim.phases["rho0"][None, :]

    def pair_terms(self, scene):
        return [PairTerm("extrapolate", "wall-fluid", pair=fluid_average, sums=6, finish=wall_values,
                         writes=("p", "u_bc", "rho_wall"), args=("g", "p_floor", "clamp", "no_slip"),
                         hook="prepare")]

    def pair_args(self, sim):
        return {"g": sim.gravity, "p_floor": self.p_floor, "clamp": self.config.clamp_pressure,
                "no_slip": self.config.no_slip}


@hookimpl
def sphkit_physics():
    return [Walls]
