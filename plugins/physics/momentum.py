"""Momentum equation: pressure, Monaghan artificial viscosity, laminar viscosity, gravity.

    du_a/dt = g - sum_b m_b (P_ab + Pi_ab) grad_a W_ab
              + sum_b m_b (mu_a + mu_b) r_ab.grad_a W_ab / (rho_a rho_b (r_ab^2 + eta)) u_ab

P_ab is (p_a + p_b)/(rho_a rho_b) in the seed's form, p_a/rho_a^2 + p_b/rho_b^2 in
Monaghan's, and in the tensile-instability-control form (Sun et al. 2018) the seed's form
where p_a >= 0 and (p_b - p_a)/(rho_a rho_b) where p_a < 0. The viscous term is Morris et
al. (1997). Pi_ab = -alpha c_ab h u_ab.r_ab / (rho_ab (r^2 + eta)) on approach (Monaghan 1992).

Walls are not a phase: a wall particle presents the mirrored velocity `u_bc`, the mass
rho_0,a V_w and the density rho_w,a of a's own phase at the wall pressure (fields of the walls
plugin), and the viscous coefficient is a's own (2 mu_a in Morris' form, mu_a in Hu & Adams'),
so a wall's label cannot change the physics.

The multiphase form (Hu & Adams, JCP 213, 2006), the default where the scene has two fluid
phases, sums volumes instead of densities, so a density jump of 1000 is not smoothed:

    du_a/dt = g - (1/m_a) sum_b (V_a^2 + V_b^2) [ p~_ab F_ab r_ab - eta~_ab F_ab u_ab ] + Pi term
    p~_ab = (rho_b p_a + rho_a p_b)/(rho_a + rho_b),  eta~_ab = 2 mu_a mu_b/(mu_a + mu_b)

with V = m/rho and F = W'(r)/r. Next to a wall particle w the pair pressure is, by default
(`wall_pressure: own`), particle a's own pressure carried hydrostatically to the wall,
p~ = (p_a + p_w,a)/2 with p_w,a = p_a + rho_a g.(x_w - x_a), never below zero (a wall does not
pull on fluid under tension). Clamping at the background pressure instead, as the walls plugin
does for the Adami pressure, biased the sessile drops toward larger angles (90 deg read 95.0
instead of 92.3: the wall pushes low-pressure gas away but never pulls). With `extrapolated` it is
(p_a + p_w)/2 with the wall's Adami pressure. The Adami pressure is a Shepard average over the
fluid around the wall particle, so at a contact line it mixes the liquid's Laplace pressure
with the gas's; its variation along the wall then pushes the liquid's bottom row outward
(measured: the foot of a sessile drop creeps along a free-slip wall). The own pressure has no
such variation. Single-phase forms always use the Adami pressure.
"""
from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit
from pydantic import Field as F

from sphkit.api import Field, PairTerm, PhaseProperty, Physics, PluginConfig, hookimpl, w_and_f
from sphkit.operators import component, dot_diff, dot_r, separation2

FORMS = {"seed": 0, "monaghan": 1, "tic": 2, "hu_adams": 3, "volume_product": 4}
#: auto artificial viscosity: the largest cell Reynolds number U h / nu_total left undamped
#: (measured on the 50 m/s cold impact, 16 per D: at alpha = 0, Re_h = 351, the liquid next to
#: the gas trapped under the drop went into tension and the run blew apart by 0.7 us; at
#: alpha = 0.005, Re_h = 65, it went into tension by 1.2 us; at 0.01 (35) and 0.05 (8) it did
#: not; checked on the hot 50 m/s impact; docs/impact.md)
CELL_REYNOLDS_MAX = 35.0
#: default interface repulsion eps in p_int = eps sigma / R_L (measured choice;
#: docs/interface.md)
AUTO_REPULSION = 0.05


class MomentumConfig(PluginConfig):
    pressure_form: Literal["auto", "seed", "monaghan", "tic", "hu_adams", "volume_product"] = F(
        "auto", description="pressure and viscous terms: seed (p_a+p_b)/(rho_a rho_b), monaghan, tic, "
                            "hu_adams (multiphase volume form), or volume_product (hu_adams with 2 V_a V_b in "
                            "place of V_a^2 + V_b^2); auto: with two fluid phases "
                            "hu_adams (planar, 3D) or volume_product (axisymmetric), else seed")
    alpha: float | Literal["auto"] = F(
        "auto", description="Monaghan artificial viscosity alpha; auto: the smallest alpha that keeps every fluid's "
                            f"cell Reynolds number U h / (nu + alpha h c / (2 (d + 2))) at or below {CELL_REYNOLDS_MAX:g} "
                            "(U: the fastest initial speed), 0 where its own viscosity does")
    eta: float = F(0.01, gt=0.0, le=0.1, description="regulariser eta / h^2")
    interface_repulsion: float | None = F(
        None, ge=0.0, le=10.0,
        description="hu_adams form: extra pressure eps sigma / R_L between particles of different phases "
                    "(R_L: half the smallest extent of a liquid with surface tension); none: "
                    f"{AUTO_REPULSION} where a liquid with surface tension meets another fluid phase, else 0")
    axisymmetric_pressure: Literal["ring", "planar"] = F(
        "planar", description="axisymmetric runs with volume_product: planar, the planar gradient of p; ring, "
                              "the force conjugate to the continuity equation with its hoop term, "
                              "-sum_b V_b (r_a + r_b) p~ grad W / (rho_a r_a) + p_a / (rho_a r_a) e_r "
                              "(conserves axial momentum; measured in docs/axisymmetric.md, not the default)")
    tension: Literal["plain", "tic"] = F(
        "plain", description="multiphase forms: plain, p~ in every pair; tic, a particle below zero pressure feels "
                             "p~ - p_a (Sun et al. 2018's tensile-instability control in the volume form: a uniform "
                             "tension does not pull particles together; not momentum conserving where p < 0; the "
                             "single-phase forms have it as pressure_form: tic)")
    carry_inclusions: int = F(
        4, ge=0, le=8,
        description="multiphase forms: after each step a particle with fewer than this many of its own phase in its "
                    "kernel and under half the density of the fluid around it (a gas particle enclosed in the "
                    "liquid) takes that fluid's velocity, its momentum handed to it; 0: off. Such a particle is an "
                    "unresolved bubble: the pressure term gave it 5000 times the liquid's acceleration and it "
                    "blew the 24-per-D impact film apart (docs/impact.md, 'Gas enclosed in the film')")
    wall_pressure: Literal["own", "extrapolated"] = F(
        "own", description="hu_adams form next to walls: own, the particle's pressure carried hydrostatically "
                           "to the wall particle; extrapolated, the wall's Adami pressure (mixes the phases at a contact line)")


@njit(inline="always")
def artificial_viscosity(udotr, inv_d, alpha, h, c_ab, rho_ab):
    """Monaghan's Pi_ab on approach (u_ab . r_ab < 0), else 0; inv_d = 1/(r^2 + eta)."""
    if alpha > 0.0 and udotr < 0.0:
        return -alpha * c_ab * (h * udotr * inv_d) / rho_ab
    return 0.0


@njit(inline="always")
def accelerations(fp, visc, a, b, rx, ry, rz, dim, u, ub):
    """fp r_ab + visc (u_a - u_b): the x, y, z parts of one pair's acceleration."""
    return (fp * rx + visc * (u[a, 0] - ub[b, 0]),
            fp * ry + visc * (component(u, a, 1, dim) - component(ub, b, 1, dim)),
            fp * rz + visc * (component(u, a, 2, dim) - component(ub, b, 2, dim)))


@njit(inline="always")
def single_phase_pressure(form, pa, pb, rho_a, rho_b, inv_rr):
    """P_ab: the seed's (p_a + p_b)/(rho_a rho_b), Monaghan's, or tensile-instability control
    (inv_rr = 1/(rho_a rho_b): the loops are bound by division throughput)."""
    if form == 1:
        return pa / (rho_a * rho_a) + pb / (rho_b * rho_b)
    if form == 2 and pa < 0.0:
        return (pb - pa) * inv_rr
    return (pa + pb) * inv_rr


@njit(inline="always")
def single_phase(a, b, r, f, rx, ry, rz, dim, h, u, m, rho, p, phase, mu, c, form, alpha, eta2):
    ka, kb = phase[a], phase[b]
    inv_rr = 1.0 / (rho[a] * rho[b])
    r2 = r * r
    inv_d = 1.0 / (r2 + eta2)
    pab = single_phase_pressure(form, p[a], p[b], rho[a], rho[b], inv_rr)
    udotr = dot_diff(u, a, b, rx, ry, rz, dim)
    pi_ab = artificial_viscosity(udotr, inv_d, alpha, h, 0.5 * (c[ka] + c[kb]), 0.5 * (rho[a] + rho[b]))
    visc = m[b] * (mu[ka] + mu[kb]) * f * r2 * inv_rr * inv_d
    return accelerations(-m[b] * (pab + pi_ab) * f, visc, a, b, rx, ry, rz, dim, u, u)


@njit(inline="always")
def single_phase_wall(a, b, r, f, rx, ry, rz, dim, h, u, u_bc, m, rho, p, phase, mu, c, rho0,
                      V_wall, rho_wall, form, alpha, eta2):
    """A wall particle with the fluid's own coefficients: mass rho_0,a V_w, density rho_w,a,
    viscosity 2 mu_a against the mirrored velocity u_bc."""
    ka = phase[a]
    rho_w = rho_wall[b, ka]
    m_w = rho0[ka] * V_wall[b]
    inv_rr = 1.0 / (rho[a] * rho_w)
    r2 = r * r
    inv_d = 1.0 / (r2 + eta2)
    pab = single_phase_pressure(form, p[a], p[b], rho[a], rho_w, inv_rr)
    udotr = dot_diff(u, a, b, rx, ry, rz, dim)
    pi_ab = artificial_viscosity(udotr, inv_d, alpha, h, c[ka], 0.5 * (rho[a] + rho_w))
    visc = m_w * (2.0 * mu[ka]) * f * r2 * inv_rr * inv_d
    return accelerations(-m_w * (pab + pi_ab) * f, visc, a, b, rx, ry, rz, dim, u, u_bc)


@njit(inline="always")
def pair_pressure(a, b, ka, kb, rho, p, p_int):
    """The multiphase forms' inter-particle pressure p~ = (rho_b p_a + rho_a p_b)/(rho_a + rho_b),
    plus p_int between phases."""
    pab = (rho[b] * p[a] + rho[a] * p[b]) / (rho[a] + rho[b])
    if kb != ka:
        pab += p_int
    return pab


@njit(inline="always")
def wall_pair_pressure(a, b, rx, ry, rz, dim, rho, p, g, wall_own):
    """The multiphase forms' pressure next to a wall particle: a's own carried hydrostatically
    to the wall (p_w = p_a + rho_a g.(x_w - x_a), x_w - x_a = -r_ab; never pulls), or the
    mean with the wall's Adami pressure."""
    if wall_own:
        return max(p[a] - 0.5 * rho[a] * dot_r(g, rx, ry, rz, dim), 0.0)
    return 0.5 * (p[a] + p[b])


@njit(inline="always")
def interface_pair(a, b, ka, kb, r, rx, ry, rz, dim, h, u, rho, p, mu, c, alpha, eta2, p_int, tic):
    """What the multiphase forms share: the inter-particle pressure p~ (pair_pressure),
    Monaghan's Pi_ab and the harmonic viscosity."""
    pab = pair_pressure(a, b, ka, kb, rho, p, p_int)
    if tic and p[a] < 0.0:
        pab -= p[a]
    udotr = dot_diff(u, a, b, rx, ry, rz, dim)
    pi_ab = artificial_viscosity(udotr, 1.0 / (r * r + eta2), alpha, h, 0.5 * (c[ka] + c[kb]),
                                 0.5 * (rho[a] + rho[b]))
    mab = mu[ka] + mu[kb]
    eta_ab = 2.0 * mu[ka] * mu[kb] / mab if mab > 0.0 else 0.0
    return pab, pi_ab, eta_ab


@njit(inline="always")
def hu_adams(a, b, r, f, rx, ry, rz, dim, h, u, m, rho, p, phase, mu, c, fed, alpha, eta2, p_int, tic):
    """No viscous term across an evaporating interface (one side a gas the liquid feeds,
    continuity's `fed`): the normal velocity jumps by the Stefan flow there, and taken as a
    velocity difference it dragged the liquid's surface particles out into the gas (static
    drop, 6 per r_0: 17 of 112 liquid particles beyond 1.15 r_0 at 1 ms, moving out at
    0.06-0.11 m/s; the drop broke up and the run failed at 2-3 ms). Keeping only the part of
    u_ab normal to r_ab still dragged them (irregular pairs: 8 dx out at 1.4 ms, against 4 dx
    with the full term); without the term none escape (1 ms). Limitation: no shear coupling
    of the phases there (a drop in a cross flow would need the Stefan jump taken out of u_ab)."""
    ka, kb = phase[a], phase[b]
    va = m[a] / rho[a]
    vb = m[b] / rho[b]
    vv = va * va + vb * vb
    pab, pi_ab, eta_ab = interface_pair(a, b, ka, kb, r, rx, ry, rz, dim, h, u, rho, p, mu, c, alpha, eta2, p_int, tic)
    fp = -(vv / m[a] * pab + m[b] * pi_ab) * f
    visc = vv / m[a] * eta_ab * f
    if fed[ka] != fed[kb]:  # no viscous coupling across an evaporating interface
        visc = 0.0
    return accelerations(fp, visc, a, b, rx, ry, rz, dim, u, u)


@njit(inline="always")
def volume_product(a, b, r, f, rx, ry, rz, dim, h, u, m, rho, p, phase, mu, c, fed, alpha, eta2, p_int, tic):
    """Hu & Adams' multiphase form with the product of the volumes, 2 V_a V_b, in place of
    V_a^2 + V_b^2:

        du_a/dt = -(1/m_a) sum_b 2 V_a V_b [(p~_ab + p_int) F r_ab - eta~_ab F u_ab] + Pi term

    (p~, eta~ and p_int as in hu_adams). Equal to hu_adams where neighbouring volumes are
    equal; where they differ a particle is pushed in proportion to its neighbour's volume, not
    to V_b^2 / V_a. That matters in axisymmetric runs, where a ring particle's planar volume
    follows 1/r as it moves radially: with hu_adams a gas box with a small perturbation went
    unstable near the axis (8 m/s at 26 us, then a blow-up), with this form it did not
    (docs/axisymmetric.md). m_a a_a is antisymmetric per pair (planar momentum). (Colagrossi &
    Landrini's (p_a + p_b) in the same weights let the liquid's pressure shoot gas through the
    floor in the planar impact: 2 particles at 2.7 us; p~ does not.)"""
    ka, kb = phase[a], phase[b]
    vb = m[b] / rho[b]
    pab, pi_ab, eta_ab = interface_pair(a, b, ka, kb, r, rx, ry, rz, dim, h, u, rho, p, mu, c, alpha, eta2, p_int, tic)
    vv = 2.0 * vb / rho[a]  # 2 V_a V_b / m_a
    fp = -(vv * pab + m[b] * pi_ab) * f
    visc = vv * eta_ab * f
    if fed[ka] != fed[kb]:  # no viscous coupling across an evaporating interface (see hu_adams)
        visc = 0.0
    return accelerations(fp, visc, a, b, rx, ry, rz, dim, u, u)


@njit(inline="always")
def product_wall(a, b, r, f, rx, ry, rz, dim, h, u, u_bc, m, rho, p, phase, mu, c, rho0, g,
                 V_wall, rho_wall, alpha, eta2, wall_own):
    """The wall term of the volume_product form: volume rho_0,a V_w / rho_w,a, viscosity mu_a
    against the mirrored velocity; pressure as in hu_adams_wall."""
    ka = phase[a]
    rho_w = rho_wall[b, ka]
    m_w = rho0[ka] * V_wall[b]
    vb = m_w / rho_w
    pab = wall_pair_pressure(a, b, rx, ry, rz, dim, rho, p, g, wall_own)
    udotr = dot_diff(u, a, b, rx, ry, rz, dim)
    pi_ab = artificial_viscosity(udotr, 1.0 / (r * r + eta2), alpha, h, c[ka], 0.5 * (rho[a] + rho_w))
    vv = 2.0 * vb / rho[a]
    fp = -(vv * pab + m_w * pi_ab) * f
    return accelerations(fp, vv * mu[ka] * f, a, b, rx, ry, rz, dim, u, u_bc)


@njit(inline="always")
def hu_adams_wall(a, b, r, f, rx, ry, rz, dim, h, u, u_bc, m, rho, p, phase, mu, c, rho0, g,
                  V_wall, rho_wall, alpha, eta2, wall_own):
    """A wall particle with the fluid's own coefficients: volume rho_0,a V_w / rho_w,a,
    viscosity mu_a against the mirrored velocity; pressure a's own carried to the wall."""
    ka = phase[a]
    rho_w = rho_wall[b, ka]
    m_w = rho0[ka] * V_wall[b]
    va = m[a] / rho[a]
    vb = m_w / rho_w
    vv = va * va + vb * vb
    pab = wall_pair_pressure(a, b, rx, ry, rz, dim, rho, p, g, wall_own)
    udotr = dot_diff(u, a, b, rx, ry, rz, dim)
    pi_ab = artificial_viscosity(udotr, 1.0 / (r * r + eta2), alpha, h, c[ka], 0.5 * (rho[a] + rho_w))
    fp = -(vv / m[a] * pab + m_w * pi_ab) * f
    return accelerations(fp, vv / m[a] * mu[ka] * f, a, b, rx, ry, rz, dim, u, u_bc)


@njit(inline="always")
def ring_pressure_pair(a, b, r, f, rx, ry, m, rho, p, phase, p_int):
    """Axisymmetric runs, the ring form of the pressure force (below): one pair's share of
    sum_b V_b (r_b - r_a) p~_ab grad_a W_ab (r_b - r_a = -rx; p~ and p_int as in hu_adams)."""
    pab = pair_pressure(a, b, phase[a], phase[b], rho, p, p_int)
    s = -m[b] / rho[b] * rx * pab * f
    return s * rx, s * ry


@njit(inline="always")
def ring_pressure_wall(a, b, f, rx, ry, rz, dim, x, p, rho, phase, rho0, g, V_wall, rho_wall, wall_own):
    """The wall pairs' share of the ring form, -V_w (r_w - r_a) p~_aw grad_a W / (rho_a r_a)
    with the wall pressure of product_wall (a wall particle at r < 0 stands for the ring at
    |r|: the signed r is the odd extension the sum needs)."""
    ka = phase[a]
    vb = rho0[ka] * V_wall[b] / rho_wall[b, ka]
    pab = wall_pair_pressure(a, b, rx, ry, rz, dim, rho, p, g, wall_own)
    s = vb * rx * pab * f / (rho[a] * x[a, 0])
    return s * rx, s * ry


@njit(inline="always")
def ring_pressure(a, acc, x, rho, p, rate_u):
    """Axisymmetric runs: turn the planar pressure force of volume_product into the ring form

        du_a/dt = -(1/(rho_a r_a)) sum_b V_b (r_a + r_b) p~_ab grad_a W_ab + p_a / (rho_a r_a) e_r

    (planar volumes V = m_planar / rho). It is the force conjugate to the continuity equation
    with its hoop term, drho_a/dt = rho_a sum_b V_b u_ab.grad_a W_ab - rho_a u_r,a / r_a, for a
    uniform pressure exactly (the ring forces 2 pi r_a m_a a_a of the pair part are
    antisymmetric per pair, so the axial momentum sum m u_z is conserved), and it reads
    grad p / rho in the continuum (Garcia-Senz & Relano 2012 differentiate 2 pi r p in the same
    way). volume_product gives the 2 r_a part of (r_a + r_b); this adds the (r_b - r_a) part
    and the hoop pressure p_a / (rho_a r_a). A mirror particle enters with its r < 0 (the odd
    extension of r p, which keeps a uniform pressure in balance next to the axis), so pairs
    with mirror particles conserve the axial momentum only approximately. The conjugacy holds
    for the plain hoop divergence u_r / r (continuity's axis_blend = 0): with the blended one
    its adjoint is p (3s - 1) / (rho r), not p / (rho r), and the drop at rest went unstable
    (docs/axisymmetric.md)."""
    r = x[a, 0]
    k = 1.0 / (rho[a] * r)
    rate_u[a, 0] -= k * (acc[0] - p[a])
    rate_u[a, 1] -= k * acc[1]


@njit(inline="always")
def gravity(a, dim, g, rate_u):
    for d in range(dim):
        rate_u[a, d] += g[d]


@njit(inline="always")
def radial_velocity_gradient(a, b, f, rx, m, rho, u):
    """(du_r/dr, du_z/dr) at a: sum_b V_b (u_b - u_a) dW_ab/dr_a (planar areas V = m/rho)."""
    s = m[b] / rho[b] * f * rx
    return s * (u[b, 0] - u[a, 0]), s * (u[b, 1] - u[a, 1])


@njit(inline="always")
def hoop_viscosity(a, acc, x, u, rho, phase, mu, rate_u):
    """Axisymmetric runs: the hoop parts of the vector Laplacian that the planar term misses,
    (mu_a / rho_a) ((1/r) du_r/dr - u_r / r^2, (1/r) du_z/dr)."""
    r = x[a, 0]
    nu = mu[phase[a]] / rho[a]
    rate_u[a, 0] += nu * (acc[0] - u[a, 0] / r) / r
    rate_u[a, 1] += nu * acc[1] / r


@njit(inline="always")
def own_phase_pair(a, b, phase):
    """1 if b is of a's phase: the pair's part of a's own-phase count in its kernel support."""
    return 1.0 if phase[b] == phase[a] else 0.0


@njit(inline="always")
def store_own_count(a, acc, carry_n):
    """carry_n: how many particles of its own phase a particle has in its kernel support."""
    carry_n[a] = acc[0]


@njit(inline="always")
def _around_weight(a, b, x, length, periodic, kind, h, phase, mobile):
    """W_ab for a fluid neighbour b of another phase than a, at the current positions (the list's
    own geometry is that of the last evaluation); 0 for the rest."""
    if mobile[b] != 1 or phase[b] == phase[a]:
        return 0.0
    s = separation2(x, a, b, length, periodic)
    return w_and_f(np.sqrt(s), kind, x.shape[1], h)[0] if s < 4.0 * h * h else 0.0


@njit(cache=True)
def carry_inclusions(cands, offsets, idx, x, length, periodic, kind, h, m, rho, phase, mobile, u):
    """Each candidate a (fewer than N of its phase in its kernel) under half the mass-weighted
    density of the other-phase fluid around it takes that fluid's velocity
    u~ = sum m_b W u_b / sum m_b W, and hands the momentum m_a (u_a - u~) to it in proportion to
    m_b W_ab: the total is conserved to round-off. All targets are found before any velocity
    changes, so the result does not depend on the order of the candidates. The kinetic energy
    the exchange removes (of the order of m_a |u_a - u~|^2 / 2, m_a a gas particle's mass) is not
    given to heat. Returns the number of particles carried."""
    dim = u.shape[1]
    target = np.zeros((cands.size, dim))
    norm = np.zeros(cands.size)
    for j in range(cands.size):
        a = cands[j]
        s = 0.0
        sr = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = idx[k]
            wk = _around_weight(a, b, x, length, periodic, kind, h, phase, mobile)
            if wk <= 0.0:
                continue
            mw = m[b] * wk
            s += mw
            sr += mw * rho[b]
            for d in range(dim):
                target[j, d] += mw * u[b, d]
        if s > 0.0 and rho[a] < 0.5 * sr / s:
            norm[j] = s
            for d in range(dim):
                target[j, d] /= s
    carried = 0
    for j in range(cands.size):
        if norm[j] == 0.0:
            continue
        a = cands[j]
        carried += 1
        for k in range(offsets[a], offsets[a + 1]):
            b = idx[k]
            wk = _around_weight(a, b, x, length, periodic, kind, h, phase, mobile)
            if wk <= 0.0:
                continue
            share = m[a] * wk / norm[j]  # du_b = m_a W_ab (u_a - u~) / sum_c m_c W_ac: sum_b m_b du_b = m_a (u_a - u~)
            for d in range(dim):
                u[b, d] += share * (u[a, d] - target[j, d])
        for d in range(dim):
            u[a, d] = target[j, d]
    return carried


@njit(cache=True)
def max_norm(v, mobile):
    n, dim = v.shape
    m2 = 0.0
    for i in range(n):
        s = 0.0
        for d in range(dim):
            s += v[i, d] * v[i, d]
        m2 = max(m2, s if mobile[i] == 1 else 0.0)  # fluid; not walls, not mirror particles
    return np.sqrt(m2)


class Momentum(Physics):
    name = "momentum"
    stage = "forces"
    axisymmetric = True
    summary = "pressure gradient, artificial and laminar viscosity, gravity"
    Config = MomentumConfig
    requires = ("p_r", "c")
    #: tension_control: whether a particle below zero pressure feels p~ - p_a (tension: tic), so
    #: a uniform pressure exerts no force on it (the film's void support reads it)
    provides = ("tension_control",)
    phase_properties = {"mu": PhaseProperty(0.0, "dynamic viscosity mu [Pa s]", ge=0.0)}

    @classmethod
    def needed(cls, scene, config):
        if scene.n_fluid:
            return True, "the scene has fluid that moves"
        return False, "no fluid in the scene"

    def fields(self, scene):
        out = [Field("u", components="dim", integrated=True, doc="velocity [m/s]"),
               Field("p", doc="pressure [Pa]")]
        if self.carries(scene):
            out.append(Field("carry_n", doc="particles of its own phase in its kernel support (at the last evaluation)"))
        return out

    def _nu_max(self, phases) -> float:
        return max((props.get("mu") or 0.0) / props["rho0"] for props in phases.values())

    def dt_estimate(self, scene):
        nu = self._nu_max(scene.phases)
        return 0.125 * scene.h ** 2 / nu if nu > 0 else None

    def resolved_alpha(self, scene, sound_speeds: dict[str, float]) -> tuple[float, str]:
        """(alpha, why): the case's alpha, or the smallest that keeps every fluid's cell Reynolds
        number U h / (nu + alpha h c / (2 (d + 2))) at or below CELL_REYNOLDS_MAX, U the fastest
        initial speed (Monaghan's Pi_ab acts as a viscosity alpha h c / (2 (d + 2)))."""
        if self.config.alpha != "auto":
            return float(self.config.alpha), "set in the case"
        u, h, d = scene.max_speed, scene.h, scene.dim
        nu = {name: (scene.phases[name].get("mu") or 0.0) / scene.phases[name]["rho0"] for name in scene.fluid_phases}
        need = {name: max(0.0, 2.0 * (d + 2) * (u * h / CELL_REYNOLDS_MAX - nu[name]) / (h * sound_speeds[name]))
                if sound_speeds[name] > 0 else 0.0 for name in nu}
        if not need or max(need.values()) == 0.0:
            return 0.0, (f"auto: 0, every fluid's own viscosity keeps its cell Reynolds number U h / nu "
                         f"at or below {CELL_REYNOLDS_MAX:g} (U = {u:.3g} m/s)")
        name = max(need, key=need.get)
        re_h = u * h / nu[name] if nu[name] > 0 else float("inf")
        return need[name], (f"auto: {need[name]:.3g}, so that {name}'s cell Reynolds number U h / nu_total is "
                            f"{CELL_REYNOLDS_MAX:g} (U = {u:.3g} m/s; {re_h:.3g} with its own viscosity)")

    def setup(self, sim):
        cs = dict(zip(sim.phases.names, sim.phases["c"]))
        self.alpha = self.resolved_alpha(sim.scene, cs)[0]
        self.tension_control = self.config.tension == "tic"
        sim.shared["tension_control"] = self.tension_control
        self.mu = np.nan_to_num(sim.phases["mu"])
        self.nu_max = self._nu_max(sim.scene.phases)
        self.form = FORMS[self.resolved_form(sim.scene)]
        self.carrying = self.carries(sim.scene)
        g = sim.nbrs.grid
        self.length = np.ascontiguousarray((g.hi - g.lo)[:sim.dim])
        self.periodic = np.ascontiguousarray(g.periodic[:sim.dim])
        self.carried_max, self.carried_steps = 0, 0
        self.p_interface = (self.interface_pressure(sim.scene)[0]
                            if self.form in (FORMS["hu_adams"], FORMS["volume_product"]) else 0.0)

    def interface_pressure(self, scene) -> tuple[float, str]:
        """(p_int, why): p_int = eps sigma / R_L, R_L half the smallest extent of a liquid with
        a surface tension.

        A stabilising term whose strength follows from the scene. It biases the Laplace jump
        where the background pressure is low (water drop at rest, p_r = 0.34 sigma/R, 12 per
        diameter: eps = 0 / 0.035 / 0.14 gave errors of 5.2 / 8.0 / 18.7 %); with the automatic
        p_r the jump converges at eps = 0.05 (2.4 / 2.3 / 0.16 % at 10 / 15 / 20 per diameter).
        A strength falling with h (0.013 at 20 per diameter) no longer holds low-viscosity
        drops together. By
        default it is on where the capillary noise at the kernel scale is under-damped,
        Oh_h = mu / sqrt(rho sigma h) < 1 (water drop R = 0.5 mm at h = 65 um: 0.015; the
        viscous square drop: 2.8, where it only adds noise). Measurements: docs/interface.md."""
        capillary = []
        for name in scene.fluid_phases:
            props = scene.phases[name]
            sigma = props.get("sigma") or 0.0
            if sigma > 0 and name in scene.phase_extent and len(scene.fluid_phases) > 1:
                r_l = 0.5 * float(np.min(scene.phase_extent[name]))
                oh_h = (props.get("mu") or 0.0) / np.sqrt(props["rho0"] * sigma * scene.h)
                capillary.append((sigma / r_l, name, r_l, oh_h))
        eps = self.config.interface_repulsion
        if not capillary:
            return 0.0, "off: no liquid with surface tension next to another fluid phase"
        p_cap, name, r_l, oh_h = max(capillary)
        why = f"sigma/R_L = {p_cap:.4g} Pa of {name} (R_L = {r_l:.3g} m)"
        if eps is None:
            if oh_h >= 1.0:
                return 0.0, (f"off by default: the kernel-scale Ohnesorge number mu/sqrt(rho sigma h) of "
                             f"{name} is {oh_h:.3g} >= 1, viscosity damps the interface noise")
            eps = AUTO_REPULSION
            why = (f"on by default: the kernel-scale Ohnesorge number mu/sqrt(rho sigma h) of {name} is "
                   f"{oh_h:.3g} < 1, capillary noise at the kernel scale is not damped; " + why)
        return eps * p_cap, f"{eps:g} x {why}"

    def carries(self, scene) -> bool:
        """Whether inclusions are carried: a multiphase form, two fluid phases, carry_inclusions > 0."""
        return (self.resolved_form(scene) in ("hu_adams", "volume_product") and bool(self.config.carry_inclusions)
                and len(scene.fluid_phases) > 1)

    def resolved_form(self, scene) -> str:
        form = self.config.pressure_form
        if form == "auto":
            multi = "volume_product" if scene.axisymmetric else "hu_adams"
            form = multi if len(scene.fluid_phases) > 1 else "seed"
        return form

    def plan_notes(self, scene):
        form = self.resolved_form(scene)
        note = f"pressure/viscous form: {form}"
        if form in ("hu_adams", "volume_product") and scene.n_wall:
            note += f"; wall pressure: {self.config.wall_pressure}"
        if form == "volume_product" and scene.axisymmetric:
            note += f"; axisymmetric pressure force: {self.config.axisymmetric_pressure}"
        notes = [note]
        if self.config.alpha == "auto":
            notes.append(f"artificial viscosity: auto, the smallest alpha keeping every fluid's cell Reynolds number "
                         f"U h / nu_total at or below {CELL_REYNOLDS_MAX:g} (U = {scene.max_speed:.3g} m/s; the value "
                         "needs the sound speeds, so it is chosen at setup and written to summary.json as momentum_alpha)")
        else:
            notes.append(f"artificial viscosity: alpha {self.config.alpha:g} (set in the case)")
        if self.carries(scene):
            notes.append(f"inclusions carried: after each step a particle with fewer than {self.config.carry_inclusions} "
                         "of its phase in its kernel and under half the density around it (gas enclosed in the liquid) "
                         "takes the surrounding fluid's velocity, its momentum handed over (counts in summary.json: "
                         "carried_inclusions_max, carried_inclusion_steps)")
        if form in ("hu_adams", "volume_product"):
            p_int, why = self.interface_pressure(scene)
            notes.append(f"interface repulsion {p_int:.4g} Pa = {why}" if p_int > 0 else f"interface repulsion {why}")
        return notes

    def pair_terms(self, scene):
        form = self.resolved_form(scene)
        multiphase = form in ("hu_adams", "volume_product")
        pair, wall = {"hu_adams": (hu_adams, hu_adams_wall),
                      "volume_product": (volume_product, product_wall)}.get(form, (single_phase, single_phase_wall))
        common = ("alpha", "eta2", "mu")
        terms = [PairTerm("pressure_viscosity", "fluid-fluid", into=("rate:u",), pair=pair,
                          args=common + (("p_int", "tic") if multiphase else ("form",)))]
        if scene.n_wall:
            terms.append(PairTerm("wall", "fluid-wall", into=("rate:u",), pair=wall,
                                  args=common + (("g", "wall_own") if multiphase else ("form",))))
        terms.append(PairTerm("gravity", "fluid", finish=gravity, writes=("rate:u",), args=("g",)))
        if scene.axisymmetric and form == "volume_product" and self.config.axisymmetric_pressure == "ring":
            terms.append(PairTerm("ring_pressure", "fluid-fluid", pair=ring_pressure_pair, sums=2,
                                  finish=ring_pressure, writes=("rate:u",), args=("p_int",)))
            if scene.n_wall:
                terms.append(PairTerm("ring_pressure_wall", "fluid-wall", pair=ring_pressure_wall,
                                      into=("rate:u",), args=("g", "wall_own")))
        if self.carries(scene):  # fused into the pressure term's walk: no pass of its own
            terms.append(PairTerm("own_phase_count", "fluid-fluid", pair=own_phase_pair, sums=1,
                                  finish=store_own_count, writes=("carry_n",)))
        if scene.axisymmetric and any((p.get("mu") or 0.0) > 0 for p in scene.phases.values()):
            terms.append(PairTerm("hoop_viscosity", "fluid-fluid", pair=radial_velocity_gradient, sums=2,
                                  finish=hoop_viscosity, writes=("rate:u",), args=("mu",)))
        return terms

    def pair_args(self, sim):
        return {"alpha": self.alpha, "eta2": self.config.eta * sim.h ** 2, "form": self.form,
                "mu": self.mu,
                "p_int": self.p_interface, "tic": self.tension_control, "g": sim.gravity,
                "wall_own": self.config.wall_pressure == "own"}

    def after_step(self, sim):
        """Carry the inclusions (see carry_inclusions; a serial pass over the few candidates and
        their pairs, which the pair list holds at the end-of-step positions here)."""
        if not self.carrying:
            return
        P = sim.particles
        cands = np.nonzero((P["carry_n"] < self.config.carry_inclusions) & (P["mobile"] == 1))[0]
        n = 0
        if cands.size:
            sim.nbrs.update(P["x"])  # the pairs at the end-of-step positions (a check when they are)
            nb = sim.nbrs
            n = carry_inclusions(cands, nb.offsets, nb.idx, P["x"], self.length, self.periodic, sim.kernel, sim.h,
                                 P["m"], P["rho"], P["phase"], P["mobile"], P["u"])
        self.carried_max = max(self.carried_max, n)
        self.carried_steps += n

    def diagnostics(self, sim):
        nan = float("nan")
        out = {"momentum_alpha": {"value": self.alpha, "reference": nan, "error": nan, "tolerance": nan}}
        if self.carrying:
            out["carried_inclusions_max"] = {"value": float(self.carried_max), "reference": nan, "error": nan,
                                             "tolerance": nan}
            out["carried_inclusion_steps"] = {"value": float(self.carried_steps), "reference": nan, "error": nan,
                                              "tolerance": nan}
        return out

    def dt_limit(self, sim):
        P = sim.particles
        limits = []
        if self.nu_max > 0:
            limits.append(0.125 * sim.h ** 2 / self.nu_max)
        a_max = max_norm(P.rate("u"), P["mobile"])
        if a_max > 0:
            limits.append(0.25 * np.sqrt(sim.h / a_max))
        return min(limits) if limits else None


@hookimpl
def sphkit_physics():
    return [Momentum]
