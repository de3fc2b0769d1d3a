"""Reusable SPH pieces for pair terms (numerics, no physics): part of the public API.

All are ``@njit(inline="always")``, so a pair term that calls them compiles into the
generated loop with no call overhead.

`diffusion_flux` is one pair of the Cleary & Monaghan (1999) Laplacian, the form of the
seed's heat and species equations:

    dphi_a/dt += (1 / C_a) sum_b V_b K_ab r_ab.grad_a W_ab / (rho_a (r_ab^2 + eta)) (phi_a - phi_b)

with V_b = m_b / rho_b and K_ab from per-particle coefficients k (conductivity kappa for heat,
rho D for species): "arithmetic" K_ab = k_a + k_b (the seed), or "harmonic"
K_ab = 4 k_a k_b / (k_a + k_b), the series conductance of the two half-distances, equal to
k_a + k_b for one material. Each pair's flux is antisymmetric, so sum_a m_a C_a phi_a is
conserved to round-off.
"""
from __future__ import annotations

import numpy as np
from numba import njit

ARITHMETIC = 0
HARMONIC = 1
MEANS = {"arithmetic": ARITHMETIC, "harmonic": HARMONIC}


@njit(inline="always")
def pair_coefficient(ka: float, kb: float, mean: int) -> float:
    if mean == HARMONIC:
        s = ka + kb
        return 4.0 * ka * kb / s if s > 0.0 else 0.0
    return ka + kb


@njit(inline="always")
def diffusion_flux(vb: float, rho_a: float, kab: float, f: float, r: float, eta2: float,
                   dphi: float) -> float:
    """V_b K_ab F_ab r^2 / (rho_a (r^2 + eta)) (phi_a - phi_b): one pair of the Laplacian."""
    r2 = r * r
    return vb * kab * f * r2 / (rho_a * (r2 + eta2)) * dphi


@njit(inline="always")
def radial_derivative(vb: float, f: float, rx: float, dphi: float) -> float:
    """V_b (phi_b - phi_a) dW_ab/dr_a: one pair of d phi/dr, the radial derivative the
    axisymmetric hoop terms divide by r (with the mirror particles the sum is complete at the axis)."""
    return vb * f * rx * dphi


@njit(inline="always")
def dot_diff(v, a, b, rx, ry, rz, dim):
    """(v_a - v_b) . r_ab for a vector field v of shape (n, dim)."""
    s = (v[a, 0] - v[b, 0]) * rx
    if dim > 1:
        s += (v[a, 1] - v[b, 1]) * ry
    if dim > 2:
        s += (v[a, 2] - v[b, 2]) * rz
    return s


@njit(inline="always")
def dot_r(g, rx, ry, rz, dim):
    """g . r_ab for a constant vector g (gravity)."""
    s = g[0] * rx
    if dim > 1:
        s += g[1] * ry
    if dim > 2:
        s += g[2] * rz
    return s


@njit(inline="always")
def component(v, a, d, dim):
    """v[a, d], or 0 for d >= dim (pair terms return x, y, z in every dimension)."""
    return v[a, d] if d < dim else 0.0


@njit(inline="always")
def separation2(x, a, b, length, periodic):
    """|x_a - x_b|^2 by minimum image on the periodic axes (length: the period per axis)."""
    s = 0.0
    for d in range(x.shape[1]):
        r = x[a, d] - x[b, d]
        if periodic[d]:
            r -= length[d] * np.round(r / length[d])
        s += r * r
    return s


@njit(cache=True)
def kinetic_energy_and_max_speed(m, u, mobile):
    """sum 1/2 m |u|^2 and max |u| over the mobile particles (for probes and progress)."""
    e = 0.0
    v2 = 0.0
    for i in range(m.size):
        if mobile[i] == 1:  # fluid (not walls, not mirror particles)
            s = 0.0
            for d in range(u.shape[1]):
                s += u[i, d] * u[i, d]
            e += 0.5 * m[i] * s
            v2 = max(v2, s)
    return e, v2 ** 0.5
