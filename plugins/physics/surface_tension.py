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

The force is a body force on both sides of the interface, so it is not pairwise antisymmetric:
over a closed interface its sum is zero in the continuum (the integral of kappa n ds) but not
in the discrete sum. Where every interface is closed (no walls) the net is removed, spread
over the interface particles in proportion to V |g|, so the total momentum is conserved
(without: a viscous square drop in a periodic box, 20 per D, drifts at 1.7 cm/s after 30 ms,
4x its largest speed in its own frame; docs/interface.md). Next to walls the net is not zero
(the wall takes the reaction of the contact line) and is left alone.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit
from pydantic import Field as F

from sphkit.api import Field, PairTerm, PhaseProperty, Physics, PluginConfig, hookimpl, w_self


#: steps between two samples of the carried share of the colour gradient (a diagnostic)
SHARE_EVERY = 20


class SurfaceTensionConfig(PluginConfig):
    contact_angle: float | None = F(None, gt=0.0, le=180.0,
                                    description="static contact angle at walls [deg], inside the liquid; none: no wetting model")
    normal_threshold: float = F(0.2, gt=0.0, le=1.0,
                                description="|n| h above which a particle is on the interface")
    weighting: str = F("heavy", pattern="^(heavy|symmetric|liquid)$",
                       description="heavy: the force acts on the liquid side; symmetric: plain CSF; liquid: "
                                   "heavy, and none on the particles of the phase without sigma (the gas)")
    gradient_correction: bool = F(
        False, description="colour gradient multiplied by the inverse kernel moment M^-1 (exact for linear "
                           "fields: removes the kernel sum's 1 % from the gradient's integral; with force_band "
                           "band the square drop's jump reads +2 to +3 % at 20-40 per D, docs/interface.md)")
    curvature_at_interface: bool = F(
        False, description="kappa/(1 + kappa d), d the particle's depth below the smoothed colour's 1/2 level: "
                           "the curvature of the interface, not of the particle's own level surface (the force "
                           "sits on the liquid side, at r < R)")
    force_band: str = F("interface", pattern="^(interface|band|redistributed)$",
                        description="interface: the force on the particles above normal_threshold only; band: on "
                                    "every particle with a colour gradient, kappa below the threshold the mean "
                                    "of the interface neighbours'; redistributed: on the interface particles, each "
                                    "of the others' share of the colour gradient handed to its interface neighbours")
    axis_blend: float = F(2.0, ge=0.0, le=4.0,
                          description="axisymmetric runs: -n_r/r is blended with -dn_r/dr nearer the axis than "
                                      "axis_blend h (0: plain -n_r/r)")
    hoop_curvature: bool = F(True, description="axisymmetric runs: the azimuthal curvature -n_r/r (false only "
                                               "to verify that the tests detect its absence)")
    inclusion_size: int = F(
        2, ge=0, le=8,
        description="a particle with fewer than this many particles of its own phase within its kernel support "
                    "(one of an inclusion of at most this many: a gas particle or pair enclosed in the liquid, a "
                    "one- or two-particle droplet) takes its neighbours' mean colour; 0: off. The kernel does not "
                    "resolve such an interface: with its own colour the liquid around an enclosed gas particle reads "
                    "a curvature of about 1/dx (docs/impact.md, 'Gas enclosed in the film')")
    zero_net_force: bool | None = F(
        None, description="remove the net surface force, spread over the interface particles in proportion to "
                          "V |g| (the total over closed interfaces is zero in the continuum, not in the discrete "
                          "sum); none: on in planar and 3D scenes without walls, where every interface is closed")


@njit(inline="always")
def own_phase_count(a, b, phase, colour):
    """(1 if b is of a's phase, 1, c_b): the pair's part of a's own-phase count, neighbour count
    and colour sum over its kernel support."""
    return (1.0 if phase[b] == phase[a] else 0.0), 1.0, colour[phase[b]]


@njit(inline="always")
def inclusion_flag(a, acc, phase, colour, inclusion, st_inclusion, st_around):
    """st_inclusion: 1 for a particle with fewer than `inclusion` particles of its own phase in its
    kernel support (a gas particle enclosed in the liquid, a one-particle droplet), and
    st_around the mean colour of its other-phase neighbours. Computed in the rates walk and used
    at the next evaluation (no walk of its own)."""
    st_inclusion[a] = 0
    if acc[0] < inclusion and acc[1] > acc[0]:
        st_inclusion[a] = 1
        st_around[a] = (acc[2] - acc[0] * colour[phase[a]]) / (acc[1] - acc[0])


@njit(inline="always")
def resolved_colour(a, phase, colour, st_inclusion, st_around, st_colour):
    """st_colour: the phase's colour, or for an inclusion its neighbours' mean: an inclusion
    smaller than the kernel has no interface the colour gradient can resolve (its curvature reads
    about 1/dx), and the surface force of a closed interface sums to zero, so it is left to the
    pressure."""
    st_colour[a] = st_around[a] if st_inclusion[a] else colour[phase[a]]


@njit(inline="always")
def phase_colour(a, phase, colour, st_colour):
    """st_colour: the phase's colour (inclusion_size 0)."""
    st_colour[a] = colour[phase[a]]


@njit(inline="always")
def _colour_sums(a, b, s, rx, ry, rz, rho, st_colour, heavy):
    """V_b (c_b - c_a) grad W and its heavy-phase weighted twin, for fluid b (s = V_b F_ab)."""
    dc = st_colour[b] - st_colour[a]
    if dc == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    wgt = 2.0 * rho[a] / (rho[a] + rho[b]) if heavy else 1.0
    s = s * dc
    return s * rx, s * ry, s * rz, wgt * s * rx, wgt * s * ry, wgt * s * rz


@njit(inline="always")
def _moment(s, rx, ry, rz):
    """-V_b F_ab r_ab (x) r_ab, the upper triangle xx, xy, xz, yy, yz, zz: the pair's part of the
    kernel moment M = sum_b V_b (x_b - x_a) (x) grad_a W, the identity for an exact kernel sum."""
    return -s * rx * rx, -s * rx * ry, -s * rx * rz, -s * ry * ry, -s * ry * rz, -s * rz * rz


@njit(inline="always")
def colour_gradient(a, b, f, rx, ry, rz, m, rho, st_colour, heavy):
    n0, n1, n2, g0, g1, g2 = _colour_sums(a, b, m[b] / rho[b] * f, rx, ry, rz, rho, st_colour, heavy)
    return n0, n1, n2, g0, g1, g2, 0.0, 0.0, 0.0, 0.0


@njit(inline="always")
def colour_gradient_walls(a, b, f, rx, ry, rz, m, rho, st_colour, phase, mobile, heavy, rho0,
                          V_wall, rho_wall):
    """As colour_gradient, plus sum V_w grad W toward the walls (the wall normal)."""
    if mobile[b]:
        return colour_gradient(a, b, f, rx, ry, rz, m, rho, st_colour, heavy)
    ka = phase[a]
    s = rho0[ka] * V_wall[b] / rho_wall[b, ka] * f
    return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, s * rx, s * ry, s * rz, 1.0


@njit(inline="always")
def colour_gradient_moments(a, b, w, f, rx, ry, rz, m, rho, st_colour, heavy):
    """colour_gradient, then the kernel moment M and the smoothed colour's two sums (only where
    gradient_correction or curvature_at_interface asks for them: 8 more sums per pair)."""
    vb = m[b] / rho[b]
    m00, m01, m02, m11, m12, m22 = _moment(vb * f, rx, ry, rz)
    return (colour_gradient(a, b, f, rx, ry, rz, m, rho, st_colour, heavy)
            + (m00, m01, m02, m11, m12, m22, vb * w * st_colour[b], vb * w))


@njit(inline="always")
def colour_gradient_walls_moments(a, b, w, f, rx, ry, rz, m, rho, st_colour, phase, mobile, heavy, rho0,
                                  V_wall, rho_wall):
    """As colour_gradient_moments next to walls; the smoothed colour's sums are over the fluid only."""
    if mobile[b]:
        return colour_gradient_moments(a, b, w, f, rx, ry, rz, m, rho, st_colour, heavy)
    ka = phase[a]
    s = rho0[ka] * V_wall[b] / rho_wall[b, ka] * f
    m00, m01, m02, m11, m12, m22 = _moment(s, rx, ry, rz)
    return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, s * rx, s * ry, s * rz, 1.0, m00, m01, m02, m11, m12, m22,
            0.0, 0.0)


@njit(inline="always")
def _solve_moment(acc, dim, v0, v1, v2):
    """M^-1 v with the kernel moment M in acc[10:16]; v unchanged where M is singular (a particle
    with too few neighbours: its sums are not a gradient to correct)."""
    m00, m01, m02, m11, m12, m22 = acc[10], acc[11], acc[12], acc[13], acc[14], acc[15]
    if dim == 1:
        if m00 <= 0.0:
            return v0, v1, v2
        return v0 / m00, v1, v2
    if dim == 2:
        det = m00 * m11 - m01 * m01
        if det <= 1e-6 * (0.5 * (m00 + m11)) ** 2:
            return v0, v1, v2
        return (m11 * v0 - m01 * v1) / det, (m00 * v1 - m01 * v0) / det, v2
    c00 = m11 * m22 - m12 * m12
    c01 = m02 * m12 - m01 * m22
    c02 = m01 * m12 - m02 * m11
    det = m00 * c00 + m01 * c01 + m02 * c02
    if det <= 1e-6 * ((m00 + m11 + m22) / 3.0) ** 3:
        return v0, v1, v2
    c11 = m00 * m22 - m02 * m02
    c12 = m01 * m02 - m00 * m12
    c22 = m00 * m11 - m01 * m01
    return ((c00 * v0 + c01 * v1 + c02 * v2) / det, (c01 * v0 + c11 * v1 + c12 * v2) / det,
            (c02 * v0 + c12 * v1 + c22 * v2) / det)


@njit(inline="always")
def interface_normal(a, acc, dim, st_unit, st_grad, st_valid, thr, cos_t, sin_t, wetting):
    """Unit normal where |n| > thr; next to a wall turned to the contact angle."""
    _set_normal(a, acc, dim, acc[0], acc[1], acc[2], acc[3], acc[4], acc[5], st_unit, st_grad, st_valid,
                thr, cos_t, sin_t, wetting)


@njit(inline="always")
def interface_normal_moments(a, acc, dim, m, rho, st_colour, st_unit, st_grad, st_valid, st_depth, thr,
                             cos_t, sin_t, wetting, corrected, w0):
    """interface_normal with the moment sums. Corrected: n and g multiplied by M^-1 (a gradient exact
    for linear fields, so its integral across the band is the colour's jump, 1, instead of the kernel
    sum's 1.01 on a lattice and more in disorder). st_depth: the depth below the smoothed colour's
    1/2 level along the normal, (c~ - 1/2)/|n|."""
    n0, n1, n2 = acc[0], acc[1], acc[2]
    g0, g1, g2 = acc[3], acc[4], acc[5]
    if corrected:
        n0, n1, n2 = _solve_moment(acc, dim, n0, n1, n2)
        g0, g1, g2 = _solve_moment(acc, dim, g0, g1, g2)
    s = _set_normal(a, acc, dim, n0, n1, n2, g0, g1, g2, st_unit, st_grad, st_valid, thr, cos_t, sin_t, wetting)
    st_depth[a] = 0.0
    va = m[a] / rho[a]
    shep = acc[17] + va * w0
    if st_valid[a] and shep > 0.0:
        st_depth[a] = ((acc[16] + va * w0 * st_colour[a]) / shep - 0.5) / s


@njit(inline="always")
def _set_normal(a, acc, dim, n0, n1, n2, g0, g1, g2, st_unit, st_grad, st_valid, thr, cos_t, sin_t, wetting):
    """Store g and, where |n| > thr, the unit normal (turned to the contact angle next to a wall);
    returns |n|."""
    st_grad[a, 0] = g0
    st_unit[a, 0] = 0.0
    s = n0 * n0
    if dim > 1:
        st_grad[a, 1] = g1
        st_unit[a, 1] = 0.0
        s += n1 * n1
    if dim > 2:
        st_grad[a, 2] = g2
        st_unit[a, 2] = 0.0
        s += n2 * n2
    s = math.sqrt(s)
    st_valid[a] = 0
    if s <= thr:
        return s
    st_valid[a] = 1
    st_unit[a, 0] = n0 / s
    if dim > 1:
        st_unit[a, 1] = n1 / s
    if dim > 2:
        st_unit[a, 2] = n2 / s
    if wetting and acc[9] > 0.0:
        sw = 0.0
        for d in range(dim):
            sw += acc[6 + d] * acc[6 + d]
        if sw > 0.0:
            sw = math.sqrt(sw)
            nw0 = -acc[6] / sw  # wall normal into the fluid
            nw1 = -acc[7] / sw if dim > 1 else 0.0
            nw2 = -acc[8] / sw if dim > 2 else 0.0
            dot = st_unit[a, 0] * nw0
            if dim > 1:
                dot += st_unit[a, 1] * nw1
            if dim > 2:
                dot += st_unit[a, 2] * nw2
            t0 = st_unit[a, 0] - dot * nw0  # tangent toward the liquid
            t1 = (st_unit[a, 1] - dot * nw1) if dim > 1 else 0.0
            t2 = (st_unit[a, 2] - dot * nw2) if dim > 2 else 0.0
            st = t0 * t0 + t1 * t1 + t2 * t2
            if st > 1e-24:
                st = math.sqrt(st)
                st_unit[a, 0] = t0 / st * sin_t - nw0 * cos_t
                if dim > 1:
                    st_unit[a, 1] = t1 / st * sin_t - nw1 * cos_t
                if dim > 2:
                    st_unit[a, 2] = t2 / st * sin_t - nw2 * cos_t
    return s


@njit(inline="always")
def on_interface(a, st_valid):
    """The particles whose curvature is computed (only they visit their neighbours for it)."""
    return st_valid[a] != 0


@njit(inline="always")
def _has_gradient(a, dim, st_grad):
    """Whether the particle has a colour gradient (a neighbour of the other colour)."""
    for d in range(dim):
        if st_grad[a, d] != 0.0:
            return True
    return False


@njit(inline="always")
def below_threshold_with_gradient(a, dim, st_valid, st_grad):
    """The band particles that take their curvature from their interface neighbours."""
    return not st_valid[a] and _has_gradient(a, dim, st_grad)


@njit(inline="always")
def divergence_sums(a, b, f, rx, ry, rz, dim, m, rho, st_unit, st_valid):
    """G = sum V_b (n_b - n_a) (x) grad W and M = -sum V_b r_ab (x) grad W over interface pairs
    (row-major 3 x 3 each)."""
    if not (st_valid[a] and st_valid[b]):
        return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    vb = m[b] / rho[b] * f
    d0 = st_unit[b, 0] - st_unit[a, 0]
    d1 = (st_unit[b, 1] - st_unit[a, 1]) if dim > 1 else 0.0
    d2 = (st_unit[b, 2] - st_unit[a, 2]) if dim > 2 else 0.0
    return (vb * d0 * rx, vb * d0 * ry, vb * d0 * rz,
            vb * d1 * rx, vb * d1 * ry, vb * d1 * rz,
            vb * d2 * rx, vb * d2 * ry, vb * d2 * rz,
            -vb * rx * rx, -vb * rx * ry, -vb * rx * rz,
            -vb * ry * rx, -vb * ry * ry, -vb * ry * rz,
            -vb * rz * rx, -vb * rz * ry, -vb * rz * rz)


@njit(inline="always")
def _corrected_curvature(acc, dim):
    """kappa = -div(n^) = -trace(G M^-1), the first-order-corrected divergence: exact for a
    linear field whatever the neighbourhood, which matters in the thin band of interface
    particles where the plain or scalar-normalised divergence overestimates the curvature
    (measured by up to 40 %). 0 where M is singular."""
    div = 0.0
    if dim == 1:
        if acc[9] == 0.0:
            return 0.0
        div = acc[0] / acc[9]
    elif dim == 2:
        m00, m01, m10, m11 = acc[9], acc[10], acc[12], acc[13]
        det = m00 * m11 - m01 * m10
        if abs(det) < 1e-12 * (m00 * m11 + 1e-300):
            return 0.0
        i00, i01, i10, i11 = m11 / det, -m01 / det, -m10 / det, m00 / det
        div = acc[0] * i00 + acc[1] * i10 + acc[3] * i01 + acc[4] * i11
    else:
        m00, m01, m02 = acc[9], acc[10], acc[11]
        m10, m11, m12 = acc[12], acc[13], acc[14]
        m20, m21, m22 = acc[15], acc[16], acc[17]
        c00 = m11 * m22 - m12 * m21
        c01 = m12 * m20 - m10 * m22
        c02 = m10 * m21 - m11 * m20
        det = m00 * c00 + m01 * c01 + m02 * c02
        if abs(det) < 1e-300:
            return 0.0
        # inverse, row-major: inv[i][j]
        v00, v10, v20 = c00 / det, c01 / det, c02 / det
        v01 = (m02 * m21 - m01 * m22) / det
        v11 = (m00 * m22 - m02 * m20) / det
        v21 = (m01 * m20 - m00 * m21) / det
        v02 = (m01 * m12 - m02 * m11) / det
        v12 = (m02 * m10 - m00 * m12) / det
        v22 = (m00 * m11 - m01 * m10) / det
        div = (acc[0] * v00 + acc[1] * v10 + acc[2] * v20
               + acc[3] * v01 + acc[4] * v11 + acc[5] * v21
               + acc[6] * v02 + acc[7] * v12 + acc[8] * v22)
    return -div


@njit(inline="always")
def curvature(a, acc, dim, st_valid, st_kappa):
    """The corrected curvature of each interface particle's own level surface; 0 off the interface."""
    st_kappa[a] = _corrected_curvature(acc, dim) if st_valid[a] else 0.0


@njit(inline="always")
def curvature_of_half_level(a, acc, dim, st_valid, st_kappa, st_depth):
    """curvature_at_interface: kappa/(1 + kappa d), the curvature of the smoothed colour's 1/2 level
    at the particle's depth d below it (unchanged where |kappa d| >= 1/2)."""
    st_kappa[a] = 0.0
    if st_valid[a]:
        kap = _corrected_curvature(acc, dim)
        q = kap * st_depth[a]
        st_kappa[a] = kap / (1.0 + q) if -0.5 < q < 0.5 else kap


@njit(inline="always")
def radial_normal_gradient(a, b, f, rx, m, rho, st_unit, st_valid):
    """(sum_b V_b (n_r,b - n_r,a) dW/dr_a, -sum_b V_b r_ab,r dW/dr_a) over interface pairs: their
    ratio is dn_r/dr, normalised in r (exact for a field linear in r)."""
    if not (st_valid[a] and st_valid[b]):
        return 0.0, 0.0
    s = m[b] / rho[b] * f * rx
    return s * (st_unit[b, 0] - st_unit[a, 0]), -s * rx


@njit(inline="always")
def hoop_curvature(a, acc, x, st_valid, st_unit, st_kappa, r_axis):
    """Axisymmetric runs: the second principal curvature, from the azimuthal direction,
    kappa_2 = -n_r / r (n the unit normal into the liquid: a sphere has n_r / r = -1/R, so
    kappa = 1/R + 1/R), added to the curvature. Nearer the axis
    than r_axis it is blended, in proportion r / r_axis, with its limit on the axis,
    -dn_r/dr (L'Hopital): on the first column of particles 1/r turns a few per cent of noise
    in n_r into tens of per cent of kappa_2 (measured: liquid squeezed out along the axis at
    the poles)."""
    if not st_valid[a]:
        return
    r = x[a, 0]
    k2 = -st_unit[a, 0] / r
    if r < r_axis and acc[1] > 0.0:
        s = r / r_axis
        k2 = s * k2 - (1.0 - s) * acc[0] / acc[1]
    st_kappa[a] += k2


@njit(inline="always")
def _add_force(a, kap, dim, rho, phase, st_grad, rate_u, sigma, colour, liquid_only):
    """sigma kappa g / rho into the acceleration (not on the phase without sigma if liquid_only)."""
    if kap == 0.0 or (liquid_only and colour[phase[a]] == 0.0):
        return
    for d in range(dim):
        rate_u[a, d] += sigma * kap * st_grad[a, d] / rho[a]


@njit(inline="always")
def force_on_interface(a, dim, rho, phase, st_grad, st_kappa, rate_u, sigma, colour, liquid_only):
    """The force on the interface particles only (|n| h > normal_threshold; kappa is 0 elsewhere)."""
    _add_force(a, st_kappa[a], dim, rho, phase, st_grad, rate_u, sigma, colour, liquid_only)


@njit(inline="always")
def band_curvature_sums(a, b, w, m, rho, st_valid, st_grad, st_kappa):
    """sum V_b W kappa_b and sum V_b W over the interface neighbours b of a particle a that has a
    colour gradient but is below the threshold (its own kappa, from a noisy normal, is not used)."""
    if st_valid[a] or not st_valid[b]:
        return 0.0, 0.0
    s = m[b] / rho[b] * w
    return s * st_kappa[b], s


@njit(inline="always")
def force_on_band(a, acc, dim, rho, phase, st_valid, st_grad, st_kappa, rate_u, sigma, colour, liquid_only):
    """The force on every particle with a colour gradient: an interface particle with its own kappa,
    one below the threshold with the Shepard mean of its interface neighbours' (so the force's
    integral across the band is sigma kappa times the gradient's, whichever particles carry it)."""
    if not st_valid[a]:
        gg = 0.0
        for d in range(dim):
            gg += st_grad[a, d] * st_grad[a, d]
        st_kappa[a] = acc[0] / acc[1] if (acc[1] > 0.0 and gg > 0.0) else 0.0
    _add_force(a, st_kappa[a], dim, rho, phase, st_grad, rate_u, sigma, colour, liquid_only)


@njit(inline="always")
def _weight(a, dim, m, rho, st_grad):
    """V_a |g_a|: a particle's part of the colour gradient's integral."""
    gg = 0.0
    for d in range(dim):
        gg += st_grad[a, d] * st_grad[a, d]
    return m[a] / rho[a] * math.sqrt(gg)


@njit(inline="always")
def not_carrying_with_gradient(a, dim, st_grad, st_kappa):
    """A particle with a colour gradient that does not carry the force (kappa 0: below the threshold)."""
    return st_kappa[a] == 0.0 and _has_gradient(a, dim, st_grad)


@njit(inline="always")
def carrier_sums(a, b, w, dim, m, rho, st_grad, st_kappa):
    """sum W V_b |g_b| over the carrying neighbours b of a particle that does not carry the force."""
    if st_kappa[b] == 0.0:
        return 0.0
    return w * _weight(b, dim, m, rho, st_grad)


@njit(inline="always")
def store_carrier_sum(a, acc, st_spread):
    """st_spread: the denominator of how a non-carrier's gradient is shared among its carriers."""
    st_spread[a] = acc[0]


@njit(inline="always")
def received_sums(a, b, w, dim, m, rho, st_grad, st_kappa, st_spread):
    """sum W V_b |g_b| / D_b over the non-carrying neighbours b (D_b their carrier sums)."""
    if st_kappa[b] != 0.0 or st_spread[b] <= 0.0:
        return 0.0
    return w * _weight(b, dim, m, rho, st_grad) / st_spread[b]


@njit(inline="always")
def force_redistributed(a, acc, dim, m, rho, phase, st_grad, st_kappa, rate_u, sigma, colour, liquid_only):
    """force_band redistributed: each non-carrier's V |g| is shared among its carrying neighbours a in
    proportion to W V_a |g_a|, so a carrier's kappa is scaled by 1 + sum_b W V_b |g_b| / D_b. The sum of
    V |g| over the carriers, scaled, is then the sum over every particle with a carrying neighbour:
    the force integrates to sigma kappa times the whole gradient, applied along the carriers' reliable
    normals (the band puts it on the noisy low-gradient particles instead)."""
    if st_kappa[a] == 0.0:
        return
    st_kappa[a] *= 1.0 + acc[0]
    _add_force(a, st_kappa[a], dim, rho, phase, st_grad, rate_u, sigma, colour, liquid_only)


@njit(cache=True)
def carried_share(m, rho, mobile, st_grad, st_kappa) -> float:
    """sum V |g| over the particles that carry the force (kappa != 0) over the sum over all: the
    share of the colour gradient's integral that the surface force is applied with (1 for the
    band; below 1 the force, and so the Laplace jump, is short by about that factor). nan
    where no particle has a gradient."""
    n, dim = st_grad.shape
    carried = 0.0
    total = 0.0
    for a in range(n):
        if not mobile[a]:
            continue
        w = _weight(a, dim, m, rho, st_grad)
        total += w
        if st_kappa[a] != 0.0:
            carried += w
    return carried / total if total > 0.0 else math.nan


@njit(cache=True)
def remove_net_force(rate_u, m, rho, phase, mobile, st_grad, st_kappa, colour, sigma, liquid_only):
    """Subtract sum_a V_a sigma kappa_a g_a (the net of the surface force) from the particles that
    carry it (kappa != 0), in proportion to V_a |g_a|: two passes, no allocation."""
    n, dim = st_grad.shape
    net = np.zeros(3)
    total = 0.0
    for a in range(n):
        if st_kappa[a] != 0.0 and mobile[a] and not (liquid_only and colour[phase[a]] == 0.0):
            vol = m[a] / rho[a]
            gg = 0.0
            for d in range(dim):
                net[d] += vol * sigma * st_kappa[a] * st_grad[a, d]
                gg += st_grad[a, d] * st_grad[a, d]
            total += vol * math.sqrt(gg)
    if total <= 0.0:
        return
    for a in range(n):
        if st_kappa[a] != 0.0 and mobile[a] and not (liquid_only and colour[phase[a]] == 0.0):
            gg = 0.0
            for d in range(dim):
                gg += st_grad[a, d] * st_grad[a, d]
            share = math.sqrt(gg) / (rho[a] * total)  # V_a |g_a| / (m_a total)
            for d in range(dim):
                rate_u[a, d] -= share * net[d]


class SurfaceTension(Physics):
    name = "surface_tension"
    stage = "interface"
    axisymmetric = True
    summary = "CSF surface tension weighted toward the heavy phase; static contact angle at walls"
    Config = SurfaceTensionConfig
    provides = ("contact_angle_deg",)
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

    def fields(self, scene):
        return [Field("st_unit", components="dim", doc="unit interface normal, into the liquid"),
                Field("st_grad", components="dim", doc="colour gradient weighted toward the heavy phase [1/m]"),
                Field("st_valid", dtype="int8", doc="1: on the interface (|n| h > normal_threshold)"),
                Field("st_kappa", doc="interface curvature [1/m]"),
                Field("st_colour", doc="colour seen by the interface terms: the phase's, or its neighbours' for "
                                       "an inclusion")] + (
                [Field("st_inclusion", dtype="int8", doc="1: fewer than inclusion_size of its phase in its kernel "
                                                         "(at the last evaluation)"),
                 Field("st_around", doc="mean colour of an inclusion's other-phase neighbours")]
                if self.config.inclusion_size else []) + (
                [Field("st_depth", doc="depth below the smoothed colour's 1/2 level along the normal [m]")]
                if self._moments() else []) + (
                [Field("st_spread", doc="below the threshold: sum W V |g| of the interface neighbours [1/m]")]
                if self.config.force_band == "redistributed" else [])

    def _moments(self) -> bool:
        """Whether the normals pass also sums the kernel moment and the smoothed colour."""
        return self.config.gradient_correction or self.config.curvature_at_interface

    def setup(self, sim):
        self.sigma, self.colour = self._sigma(sim.scene.phases)
        self.dt = self.dt_estimate(sim.scene)
        theta = math.radians(self.config.contact_angle or 90.0)
        self.cos_t, self.sin_t = math.cos(theta), math.sin(theta)
        sim.shared["contact_angle_deg"] = self.config.contact_angle  # None: no wetting model
        self._zero_net = self.zero_net_force(sim.scene)[0]
        self.shares: list[tuple[float, float]] = []  # (t, carried_share), every SHARE_EVERY steps
        self.inclusions: list[int] = []  # particles taking their neighbours' colour, every SHARE_EVERY steps
        self.steps = 0

    def pair_terms(self, scene):
        if self.config.zero_net_force and scene.axisymmetric:  # here, so that `sphkit check` says it
            raise ValueError("physics.surface_tension.zero_net_force: not written for axisymmetric runs (ring "
                             "masses: only the axial net would be a momentum error); leave it unset there")
        wetting = scene.n_wall > 0
        if self._moments():
            pair = colour_gradient_walls_moments if wetting else colour_gradient_moments
            finish, sums, writes = interface_normal_moments, 18, ("st_unit", "st_grad", "st_valid", "st_depth")
            args = ("colour", "heavy", "thr", "cos_t", "sin_t", "wetting", "corrected", "w0")
        else:
            pair = colour_gradient_walls if wetting else colour_gradient
            finish, sums, writes = interface_normal, 10, ("st_unit", "st_grad", "st_valid")
            args = ("colour", "heavy", "thr", "cos_t", "sin_t", "wetting")
        if self.config.inclusion_size:
            colour_terms = [PairTerm("resolved_colour", "fluid", finish=resolved_colour, writes=("st_colour",),
                                     args=("colour",), hook="prepare"),
                            PairTerm("inclusions", "fluid-fluid", pair=own_phase_count, sums=3,
                                     finish=inclusion_flag, writes=("st_inclusion", "st_around"),
                                     args=("colour", "inclusion"))]
        else:
            colour_terms = [PairTerm("resolved_colour", "fluid", finish=phase_colour, writes=("st_colour",),
                                     args=("colour",), hook="prepare")]
        normals = PairTerm("normals", "fluid-any" if wetting else "fluid-fluid", pair=pair, sums=sums,
                           finish=finish, writes=writes, args=args)
        terms = colour_terms + [normals, PairTerm("curvature", "fluid-fluid", pair=divergence_sums, sums=18,
                                   finish=curvature_of_half_level if self.config.curvature_at_interface else curvature,
                                   only=on_interface, writes=("st_kappa",))]
        if scene.axisymmetric and self.config.hoop_curvature:
            terms.append(PairTerm("hoop_curvature", "fluid-fluid", pair=radial_normal_gradient, sums=2,
                                  finish=hoop_curvature, only=on_interface, writes=("st_kappa",),
                                  args=("r_axis",)))
        force_args = ("sigma", "colour", "liquid_only")
        if self.config.force_band == "redistributed":
            terms.append(PairTerm("carrier_sums", "fluid-fluid", pair=carrier_sums, sums=1,
                                  only=not_carrying_with_gradient, finish=store_carrier_sum,
                                  writes=("st_spread",)))
            terms.append(PairTerm("surface_force", "fluid-fluid", pair=received_sums, sums=1,
                                  only=on_interface, finish=force_redistributed,
                                  writes=("st_kappa", "rate:u"), args=force_args))
        elif self.config.force_band == "band":
            terms.append(PairTerm("surface_force", "fluid-fluid", pair=band_curvature_sums, sums=2,
                                  only=below_threshold_with_gradient, finish=force_on_band,
                                  writes=("st_kappa", "rate:u"), args=force_args))
        else:
            terms.append(PairTerm("surface_force", "fluid", finish=force_on_interface, writes=("rate:u",),
                                  args=force_args))
        return terms

    def zero_net_force(self, scene) -> tuple[bool, str]:
        """Whether the net surface force is removed, and why (printed by `sphkit check`)."""
        if self.config.zero_net_force is not None:
            return self.config.zero_net_force, "set in the case"
        if scene.n_wall:
            return False, "off by default: walls take the reaction of a contact line, so the net is not zero"
        if scene.axisymmetric:
            return False, "off by default in axisymmetric runs (ring masses; not measured there)"
        return True, "on by default: no walls, every interface is closed, so the net surface force is zero"

    def plan_notes(self, scene):
        _, why = self.zero_net_force(scene)
        return [f"zero net surface force: {why}"]

    def rates(self, sim):
        """Subtract the net surface force (see the module docstring) after the generated loops."""
        if self._zero_net:
            P = sim.particles
            remove_net_force(P.rate("u"), P["m"], P["rho"], P["phase"], P["mobile"],
                             P["st_grad"], P["st_kappa"], self.colour, self.sigma,
                             self.config.weighting == "liquid")

    def after_step(self, sim):
        """Sample the carried share of the colour gradient (a diagnostic; the fields are this plugin's)."""
        if self.steps % SHARE_EVERY == 0:
            P = sim.particles
            self.shares.append((sim.t, carried_share(P["m"], P["rho"], P["mobile"], P["st_grad"], P["st_kappa"])))
            fluid = P["mobile"] == 1
            self.inclusions.append(int(np.count_nonzero(P["st_colour"][fluid] != self.colour[P["phase"][fluid]])))
        self.steps += 1

    def diagnostics(self, sim):
        """`surface_force_share`: the carried share averaged over the run's second half (reference 1,
        informational: the curvature's own error can offset it; docs/interface.md "Pairing").
        `surface_inclusions_max`: the most particles taking their neighbours' colour in one sample."""
        if not self.shares:
            return {}
        t, share = np.array(self.shares).T
        value = float(np.nanmean(share[t >= 0.5 * t[-1]]))
        nan = float("nan")
        out = {"surface_force_share": {"value": value, "reference": 1.0, "error": abs(1.0 - value),
                                       "tolerance": nan}}
        if self.inclusions:
            out["surface_inclusions_max"] = {"value": float(max(self.inclusions)), "reference": nan,
                                             "error": nan, "tolerance": nan}
        return out

    def pair_args(self, sim):
        return {"colour": self.colour, "heavy": self.config.weighting in ("heavy", "liquid"),
                "liquid_only": self.config.weighting == "liquid",
                "thr": self.config.normal_threshold / sim.h, "cos_t": self.cos_t, "sin_t": self.sin_t,
                "wetting": self.config.contact_angle is not None, "sigma": self.sigma,
                "corrected": self.config.gradient_correction,
                "w0": w_self(sim.kernel, sim.dim, sim.h),
                "r_axis": self.config.axis_blend * sim.h, "inclusion": float(self.config.inclusion_size)}

    def dt_limit(self, sim):
        return self.dt


@hookimpl
def sphkit_physics():
    return [SurfaceTension]
