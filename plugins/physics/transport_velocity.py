"""Transport velocity (Adami, Hu & Adams, JCP 2013): a background pressure that orders the
particles through their advection instead of through the momentum equation.

    du_a   = -(dt p_t / m_a) sum_b (V_a^2 + V_b^2) grad_a W_ab     (over all fluid neighbours)
    dx_a/dt = u_a + du_a
    drho_a/dt += rho_a sum_b V_b (du_a - du_b) . grad_a W_ab       (only with `density: true`)

The momentum does not see du: a fluid at rest stays at rest while its particles order. Without
the density line a particle keeps its density as it moves, as in particle shifting; with it a
jittered lattice at rest does not order (the density changes build a pressure that undoes the
move) and at p_t = rho0 c^2 goes unstable (tests/test_transport_velocity.py).

With the regularising pressure carried here, the momentum's own background pressure
(`phases.<name>.p_background`) can be small: the pressure term's error for disordered particles,
p sum_b (V_a^2 + V_b^2) grad W != 0, grows with the pressure level, and moves the Laplace jump
of a drop at rest (docs/interface.md). dt is the previous step's. The extra stress
div(rho u (x) du) of the full formulation is left out: it is second order in the
deviation for the slow flows this is meant for (drops at rest, the square drop).
Walls count at their geometric volume. No axisymmetric form yet (refused).
"""
from __future__ import annotations

from numba import njit
from pydantic import Field as F

from sphkit.api import Field, PairTerm, Physics, PluginConfig, hookimpl


class TransportVelocityConfig(PluginConfig):
    pressure: float | None = F(None, ge=0.0,
                               description="p_t [Pa]; none: the largest rho0 c^2 of the fluid phases")
    density: bool = F(False, description="the density follows the transport velocity, drho/dt += -rho div du (off: a jittered periodic lattice at rest then does not order, and at p_t = rho0 c^2 goes unstable; tests)")


@njit(inline="always")
def volume_sums(a, b, f, rx, ry, rz, m, rho):
    """(V_a^2 + V_b^2) grad_a W_ab."""
    va = m[a] / rho[a]
    vb = m[b] / rho[b]
    s = (va * va + vb * vb) * f
    return s * rx, s * ry, s * rz


@njit(inline="always")
def volume_sums_walls(a, b, f, rx, ry, rz, m, rho, mobile, V_wall):
    """As volume_sums, a wall particle at its geometric volume (walls hold the particles off)."""
    if mobile[b]:
        return volume_sums(a, b, f, rx, ry, rz, m, rho)
    va = m[a] / rho[a]
    s = (va * va + V_wall[b] * V_wall[b]) * f
    return s * rx, s * ry, s * rz


@njit(inline="always")
def store_du(a, acc, dim, m, tv_du, scale):
    for d in range(dim):
        tv_du[a, d] = -scale * acc[d] / m[a]


@njit(inline="always")
def density_along_du(a, b, f, rx, ry, rz, m, rho, tv_du):
    dot = (tv_du[a, 0] - tv_du[b, 0]) * rx + (tv_du[a, 1] - tv_du[b, 1]) * ry + (tv_du[a, 2] - tv_du[b, 2]) * rz
    return rho[a] * m[b] / rho[b] * dot * f


@njit(inline="always")
def advect_with_du(a, dim, tv_du, rate_x):
    for d in range(dim):
        rate_x[a, d] += tv_du[a, d]


class TransportVelocity(Physics):
    name = "transport_velocity"
    stage = "regularize"
    summary = "transport velocity: particles advected with u + du from a background pressure (Adami et al. 2013)"
    Config = TransportVelocityConfig
    requires = ("c",)

    def fields(self, scene):
        return [Field("tv_du", components=3, doc="transport velocity minus u [m/s]")]

    def pair_terms(self, scene):
        walls = scene.n_wall > 0
        terms = [PairTerm("background", "fluid-any" if walls else "fluid-fluid", hook="prepare",
                          pair=volume_sums_walls if walls else volume_sums, sums=3,
                          finish=store_du, writes=("tv_du",), args=("scale",)),
                 PairTerm("advection", "fluid", finish=advect_with_du, writes=("rate:x",))]
        if self.config.density:
            terms.append(PairTerm("density", "fluid-fluid", pair=density_along_du, into=("rate:rho",)))
        return terms

    def pair_args(self, sim):
        p_t = self.config.pressure
        if p_t is None:
            p_t = float(max(sim.phases["rho0"] * sim.phases["c"] ** 2))
        return {"scale": sim.dt * p_t}


@hookimpl
def sphkit_physics():
    return [TransportVelocity]
