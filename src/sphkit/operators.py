"""Reusable SPH operators over the pair list (numerics, no physics): part of the public API.

`diffusion_rate` is the pairwise Laplacian of Cleary & Monaghan (1999), the form of the seed's
heat and species equations:

    dphi_a/dt += (1 / C_a) sum_b m_b K_ab r_ab.grad_a W_ab / (rho_a rho_b (r_ab^2 + eta)) (phi_a - phi_b)

with K_ab built from per-particle coefficients k (conductivity kappa for heat, rho D for
species): "arithmetic" K_ab = k_a + k_b (the seed), or "harmonic" K_ab = 4 k_a k_b / (k_a + k_b),
the series conductance of the two half-distances, equal to k_a + k_b for one material.
Each pair's flux is antisymmetric, so sum_a m_a C_a phi_a is conserved to round-off.
"""
from __future__ import annotations

from numba import njit, prange

ARITHMETIC = 0
HARMONIC = 1
MEANS = {"arithmetic": ARITHMETIC, "harmonic": HARMONIC}


@njit(cache=True)
def pair_coefficient(ka: float, kb: float, mean: int) -> float:
    if mean == HARMONIC:
        s = ka + kb
        return 4.0 * ka * kb / s if s > 0.0 else 0.0
    return ka + kb


@njit(parallel=True, cache=True)
def diffusion_rate(offsets, idx, r, f, m, rho, phase, phi, k_phase, times_rho, capacity_phase,
                   mobile, couples, held_factor, mean, eta2, rate):
    """Add the diffusion rate of phi to `rate` for the particles that evolve it: mobile
    particles of a phase with a coefficient (k_phase > 0).

    The coefficient of particle a is k_phase[phase[a]], times rho[a] if times_rho (rho D
    for species); C_a = capacity_phase[phase[a]]. couples[b] = 0 removes b from every sum
    (an adiabatic or impermeable wall). A coupled neighbour without a coefficient holds its
    value (a liquid holding Y_s): it uses K_ab = held_factor * k_a, and 2 makes that value a
    Dirichlet condition, as in the seed's evaporation flux 2 rho_g D_g.
    """
    n = phi.shape[0]
    for a in prange(n):
        if not (mobile[a] and k_phase[phase[a]] > 0.0):
            continue
        ka = k_phase[phase[a]] * (rho[a] if times_rho else 1.0)
        acc = 0.0
        for kk in range(offsets[a], offsets[a + 1]):
            fk = f[kk]
            if fk == 0.0:
                continue
            b = idx[kk]
            if not couples[b]:
                continue
            kb = k_phase[phase[b]] * (rho[b] if times_rho else 1.0)
            if kb == 0.0:  # b holds its value (a liquid at Y_s, a wall at T_w without kappa)
                kab = held_factor * ka
            else:
                kab = pair_coefficient(ka, kb, mean)
            r2 = r[kk] * r[kk]
            acc += m[b] * kab * fk * r2 / (rho[a] * rho[b] * (r2 + eta2)) * (phi[a] - phi[b])
        rate[a] += acc / capacity_phase[phase[a]]


@njit(cache=True)
def kinetic_energy_and_max_speed(m, u, mobile):
    """sum 1/2 m |u|^2 and max |u| over the mobile particles (for probes and progress)."""
    e = 0.0
    v2 = 0.0
    for i in range(m.size):
        if mobile[i]:
            s = 0.0
            for d in range(u.shape[1]):
                s += u[i, d] * u[i, d]
            e += 0.5 * m[i] * s
            v2 = max(v2, s)
    return e, v2 ** 0.5
