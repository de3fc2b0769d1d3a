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

The wall's surface. At setup each wall particle gets its outward normal n_w (the normalised
gradient of the walls' own kernel sum, pointing away from the wall's mass: into the fluid on the
faces the fluid sees) and its depth d_w below the surface along n_w (half a spacing beyond the
outermost wall particle straight above it). A fluid particle a in front of wall particles w
((x_a - x_w).n_w > 0) is at the distance s_a = <(x_a - x_w).n_w - d_w> from the surface (a
soft minimum over the faces, see surface_distance: exact on a flat lattice wall). The rate
evaluation stores, with the other wall terms, the point of the surface below each fluid
particle and its normal; after every step a fluid particle nearer than `bound` dx to that plane
and moving toward it loses that velocity component (an inelastic contact, u.n = 0 as at the
wall; the wall takes the momentum), so it can come nearer only by what one step's acceleration
carries it. The plane is the one of the step's last evaluation: a particle moves a small
fraction of dx in one step.
Why: the pressure terms give no barrier that grows as a particle nears the wall: with
a's own pressure on the wall side the push is p_a whatever the distance, and a lone particle of
a thin film sees wall and gas volumes alike, so its density does not rise either (the cold
2 m/s impact without the bound: the one-particle edge of the spreading film sank into the floor,
10-16 liquid particles per run at 16 per D; docs/impact.md, 'The wall bound'). The quarter
spacing is SPHinXsys's (its distance-from-wall correction), which also moves the particle back;
this bound does not (see bound_to_surface).
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field as F

from sphkit.api import Field, PairTerm, Physics, PluginConfig, hookimpl
from sphkit.kernels import SUPPORT_RADIUS, w_and_f
from sphkit.operators import component, dot_r

#: |sum_w' V grad W| h below which a wall particle has no surface normal (the middle of a wall
#: with an odd number of layers reads 0). On a lattice wall at h = 1.2-2 dx the first layer
#: reads 0.56-0.68 and the second 0.017-0.25 (cubic spline and Wendland C2), pointing the same way
NORMAL_MIN = 0.01
#: sharpness of the soft minimum over the wall faces near a fluid particle, per dx
SOFT_MIN_PER_DX = 20.0


class WallsConfig(PluginConfig):
    no_slip: bool = F(True, description="no-slip (true) or free-slip (false) walls")
    clamp_pressure: bool = F(True, description="wall pressure never below the lowest background pressure "
                                                "(keeps fluid from sticking to walls at a free surface)")
    bound: float | None = F(0.25, ge=0.0, le=0.5,
                            description="distance from a wall's surface [dx] within which a fluid particle loses its "
                                        "velocity toward the wall after each step (null: off; the first fluid "
                                        "layer sits at 0.5)")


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


@njit(inline="always")
def surface_distance(a, b, w, rx, ry, rz, dim, wall_normal, wall_depth, sharpness):
    """Sums of the distance of a from the surface s = (x_a - x_w).n_w - d_w and of n_w over the
    wall particles a is in front of (only those: the far faces of a thick wall point the other
    way), weighted by W exp(-sharpness s): a soft minimum, so that in a corner the nearest face
    decides (a face one dx farther weighs e^-20 as much); on one flat face every s is the same
    and the mean is exact."""
    s = dot_r(wall_normal[b], rx, ry, rz, dim)
    if s <= 0.0 or wall_depth[b] <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    s -= wall_depth[b]
    q = w * np.exp(-sharpness * s)
    return (q, q * s, q * wall_normal[b, 0], q * component(wall_normal, b, 1, dim),
            q * component(wall_normal, b, 2, dim))


@njit(inline="always")
def store_surface(a, acc, dim, x, wall_foot, wall_facing):
    """The nearest surface as a point on it (the foot x_a - s n) and its unit normal; a
    normal of 0 where no wall particle faces a."""
    nn = 0.0
    for d in range(dim):
        nn += acc[2 + d] * acc[2 + d]
    if acc[0] <= 0.0 or nn <= 0.0:
        for d in range(dim):
            wall_facing[a, d] = 0.0
        return
    nn = np.sqrt(nn)
    s = acc[1] / acc[0]
    for d in range(dim):
        wall_facing[a, d] = acc[2 + d] / nn
        wall_foot[a, d] = x[a, d] - s * wall_facing[a, d]


@njit(inline="always")
def bound_to_surface(a, dim, x, u, wall_foot, wall_facing, wall_bounded, d_min):
    """After the step: a particle nearer than d_min to its surface loses its velocity toward
    the wall (walls do not move along their normal). Its position is left alone: moved back, a
    particle held against the wall keeps the density continuity gave it for each approach and
    ratchets it up (a gas particle trapped under the cold 2 m/s drop: +9 % in 2 us, then a
    blow-up; docs/impact.md)."""
    wall_bounded[a] = 0.0
    s = 0.0
    un = 0.0
    nn = 0.0
    for d in range(dim):
        s += (x[a, d] - wall_foot[a, d]) * wall_facing[a, d]
        un += u[a, d] * wall_facing[a, d]
        nn += wall_facing[a, d] * wall_facing[a, d]
    if nn == 0.0 or s >= d_min or un >= 0.0:
        return
    for d in range(dim):
        u[a, d] -= un * wall_facing[a, d]
    wall_bounded[a] = 1.0


@njit(cache=True)
def _kernel_f(r: np.ndarray, kind: int, dim: int, h: float) -> np.ndarray:
    """F = W'(r)/r for every distance in r (r > 0)."""
    out = np.empty(r.size)
    for k in range(r.size):
        out[k] = w_and_f(r[k], kind, dim, h)[1]
    return out


def surface_geometry(xw: np.ndarray, dx: float, h: float, kernel: int, lo: np.ndarray, hi: np.ndarray,
                     periodic: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Outward unit normal and depth below the surface of each wall particle (at positions xw).

    n_w: -sum_w' grad W(x_w - x_w') normalised (away from the walls' mass), none (0) where
    |sum V grad W| h < NORMAL_MIN; d_w: the largest (x_w' - x_w).n_w over the wall particles w'
    within half a spacing of the line through w along n_w, plus dx/2 (0 where there is no normal)."""
    from scipy.spatial import cKDTree

    n, dim = xw.shape
    shifts = [np.zeros(dim)]
    for axis in range(dim):
        if periodic[axis]:
            step = np.zeros(dim)
            step[axis] = hi[axis] - lo[axis]
            shifts = [s + k * step for s in shifts for k in (-1.0, 0.0, 1.0)]
    images = np.concatenate([xw + s for s in shifts])
    owner = np.tile(np.arange(n), len(shifts))
    near = cKDTree(images).sparse_distance_matrix(cKDTree(xw), SUPPORT_RADIUS * h, output_type="coo_matrix")
    j, i = near.row, near.col  # image j is a neighbour of wall particle i
    keep = owner[j] != i
    i, j = i[keep], j[keep]
    r_vec = xw[i] - images[j]
    r = np.linalg.norm(r_vec, axis=1)
    f = _kernel_f(r, kernel, dim, h)
    grad = np.zeros((n, dim))
    np.add.at(grad, i, -f[:, None] * r_vec)  # -sum grad_i W: away from the neighbours
    mag = np.linalg.norm(grad, axis=1)
    has = mag * dx ** dim * h >= NORMAL_MIN
    normal = np.zeros((n, dim))
    normal[has] = grad[has] / mag[has, None]
    along = -np.einsum("kd,kd->k", r_vec, normal[i])  # (x_w' - x_w).n_w
    lateral = np.linalg.norm(-r_vec - along[:, None] * normal[i], axis=1)
    top = np.zeros(n)  # w itself is the outermost where no neighbour lies above it
    sel = lateral < 0.5 * dx
    np.maximum.at(top, i[sel], along[sel])
    depth = np.where(has, top + 0.5 * dx, 0.0)
    return normal, depth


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

    def plan_notes(self, scene):
        if self.config.bound is None:
            return ["bound: off (fluid particles may come as near the wall as the pressure terms let them)"]
        return [f"bound: within {self.config.bound:g} dx of a wall's surface a fluid particle loses its velocity toward "
                "the wall after each step (the pressure terms have no barrier that grows near a wall: the edge of a "
                "spreading film sank into the floor; docs/impact.md, 'The wall bound'); the count is walls_bounded"]

    def fields(self, scene):
        bound = [Field("wall_normal", components="dim", doc="outward unit normal of a wall particle's surface (0 on fluid)"),
                 Field("wall_depth", doc="depth of a wall particle below its surface [m] (0: no surface)"),
                 Field("wall_foot", components="dim", doc="a fluid particle's nearest point of a wall surface [m]"),
                 Field("wall_facing", components="dim", doc="that surface's outward normal (0: no wall faces the particle)"),
                 Field("wall_bounded", doc="1 where the last step took a fluid particle's velocity toward a wall")]
        return (bound if self.config.bound is not None else []) + [
                Field("u_bc", components="dim", doc="wall velocity presented to the viscous term [m/s]"),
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
        self.bounded = 0
        self.bounded_particles_max = 0
        if self.config.bound is not None:
            g = sim.nbrs.grid
            normal, depth = surface_geometry(P["x"][wall], sim.dx, sim.h, sim.kernel,
                                             g.lo[:sim.dim], g.hi[:sim.dim], g.periodic[:sim.dim])
            P["wall_normal"][wall] = normal
            P["wall_depth"][wall] = depth

    def pair_terms(self, scene):
        terms = [PairTerm("extrapolate", "wall-fluid", pair=fluid_average, sums=6, finish=wall_values,
                          writes=("p", "u_bc", "rho_wall"), args=("g", "p_floor", "clamp", "no_slip"),
                          hook="prepare")]
        if self.config.bound is not None:
            terms += [PairTerm("surface", "fluid-wall", pair=surface_distance, sums=5, finish=store_surface,
                               writes=("wall_foot", "wall_facing"), args=("sharpness",)),
                      PairTerm("bound", "fluid", finish=bound_to_surface, writes=("u", "wall_bounded"),
                               args=("d_min",), hook="after_step")]
        return terms

    def pair_args(self, sim):
        return {"g": sim.gravity, "p_floor": self.p_floor, "clamp": self.config.clamp_pressure,
                "no_slip": self.config.no_slip, "d_min": (self.config.bound or 0.0) * sim.dx, "sharpness": SOFT_MIN_PER_DX / sim.dx}

    def after_step(self, sim):
        if self.config.bound is not None:
            n = int(np.count_nonzero(sim.particles["wall_bounded"]))
            self.bounded += n
            self.bounded_particles_max = max(self.bounded_particles_max, n)

    def diagnostics(self, sim):
        if self.config.bound is None:
            return {}
        nan = float("nan")
        # informational: how often the bound acted (0 where the pressure terms kept the fluid off)
        return {"walls_bounded": {"value": float(self.bounded), "reference": nan, "error": nan, "tolerance": nan},
                "walls_bounded_per_step_max": {"value": float(self.bounded_particles_max), "reference": nan,
                                               "error": nan, "tolerance": nan}}


@hookimpl
def sphkit_physics():
    return [Walls]
