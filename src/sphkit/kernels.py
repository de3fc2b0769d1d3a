"""SPH smoothing kernels W(r, h) and their radial derivative, as numba functions.

Every kernel here has compact support 2h. A kernel is selected by an integer id so that
numba code can branch on it without Python objects. `w_and_f` returns W and
F = (dW/dr)/r, so that the gradient is grad_a W_ab = F * (r_a - r_b).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

HYPERBOLIC = 0
CUBIC_SPLINE = 1
WENDLAND_C2 = 2

KERNEL_IDS = {"hyperbolic": HYPERBOLIC, "cubic_spline": CUBIC_SPLINE, "wendland_c2": WENDLAND_C2}
SUPPORT_RADIUS = 2.0  # in units of h, the same for all kernels here


@njit(cache=True)
def _sigma(kind: int, dim: int, h: float) -> float:
    """Normalisation constant of the kernel in `dim` dimensions."""
    if kind == HYPERBOLIC:  # Yang, Liu & Peng (2014)
        if dim == 1:
            return 1.0 / (7.0 * h)
        if dim == 2:
            return 1.0 / (3.0 * math.pi * h * h)
        return 15.0 / (62.0 * math.pi * h * h * h)
    if kind == CUBIC_SPLINE:  # Monaghan & Lattanzio (1985)
        if dim == 1:
            return 2.0 / (3.0 * h)
        if dim == 2:
            return 10.0 / (7.0 * math.pi * h * h)
        return 1.0 / (math.pi * h * h * h)
    # Wendland C2 (Wendland 1995; 1D variant is the C2 function psi_{2,1})
    if dim == 1:
        return 5.0 / (8.0 * h)
    if dim == 2:
        return 7.0 / (4.0 * math.pi * h * h)
    return 21.0 / (16.0 * math.pi * h * h * h)


@njit(cache=True)
def w_and_dwdq(q: float, kind: int, dim: int, h: float) -> tuple[float, float]:
    """Kernel value W and dW/dq at q = r/h (q >= 0)."""
    s = _sigma(kind, dim, h)
    if q >= 2.0:
        return 0.0, 0.0
    if kind == HYPERBOLIC:
        if q < 1.0:
            return s * (q * q * q - 6.0 * q + 6.0), s * (3.0 * q * q - 6.0)
        t = 2.0 - q
        return s * t * t * t, -3.0 * s * t * t
    if kind == CUBIC_SPLINE:
        if q < 1.0:
            return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q), s * (-3.0 * q + 2.25 * q * q)
        t = 2.0 - q
        return 0.25 * s * t * t * t, -0.75 * s * t * t
    t = 1.0 - 0.5 * q
    if dim == 1:
        return s * t * t * t * (1.5 * q + 1.0), -3.0 * s * q * t * t
    t3 = t * t * t
    return s * t3 * t * (2.0 * q + 1.0), -5.0 * s * q * t3


@njit(cache=True)
def w_and_f(r: float, kind: int, dim: int, h: float) -> tuple[float, float]:
    """Kernel value W and F = (dW/dr)/r at distance r > 0."""
    w, dwdq = w_and_dwdq(r / h, kind, dim, h)
    if r < 1e-12 * h:
        return w, 0.0
    return w, dwdq / (h * r)


@njit(inline="always")
def w_and_f_pair(r: float, kind: int, dim: int, s: float, inv_h: float) -> tuple[float, float]:
    """W and F = W'(r)/r for the generated pair loops, with the normalisation s = _sigma(kind,
    dim, h) and 1/h computed once per pass: the same values as `w_and_f` to round-off with
    fewer divisions per pair (none for Wendland C2 and the cubic spline's inner core, where
    F = s P(q) / h^2; one in the rest). The loops are bound by division throughput, so this
    matters (docs/benchmarks.md)."""
    q = r * inv_h
    if q >= 2.0:
        return 0.0, 0.0
    ih2 = inv_h * inv_h
    if kind == WENDLAND_C2:
        t = 1.0 - 0.5 * q
        if dim == 1:
            return s * t * t * t * (1.5 * q + 1.0), -3.0 * s * t * t * ih2
        t3 = t * t * t
        return s * t3 * t * (2.0 * q + 1.0), -5.0 * s * t3 * ih2
    if kind == CUBIC_SPLINE:
        if q < 1.0:
            return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q), s * (-3.0 + 2.25 * q) * ih2
        t = 2.0 - q
        return 0.25 * s * t * t * t, -0.75 * s * t * t * inv_h / r
    if r < 1e-12 / inv_h:
        return s * (q * q * q - 6.0 * q + 6.0), 0.0
    if q < 1.0:
        return s * (q * q * q - 6.0 * q + 6.0), s * (3.0 * q * q - 6.0) * inv_h / r
    t = 2.0 - q
    return s * t * t * t, -3.0 * s * t * t * inv_h / r


@njit(cache=True)
def sigma(kind: int, dim: int, h: float) -> float:
    """The kernel's normalisation constant (for w_and_f_pair)."""
    return _sigma(kind, dim, h)


@njit(cache=True)
def w_self(kind: int, dim: int, h: float) -> float:
    """W(0): the self contribution in a density summation."""
    return w_and_dwdq(0.0, kind, dim, h)[0]


def kernel_id(name: str) -> int:
    """Integer id of a kernel by name, with an error that lists the choices."""
    try:
        return KERNEL_IDS[name]
    except KeyError:
        raise ValueError(f"unknown kernel {name!r}; choose one of {sorted(KERNEL_IDS)}") from None


def evaluate(r: np.ndarray, name: str, dim: int, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised W(r) and dW/dr for tests and plots (not for hot loops)."""
    kind = kernel_id(name)
    w = np.empty_like(r, dtype=float)
    dw = np.empty_like(r, dtype=float)
    for i, ri in enumerate(np.ravel(r)):
        wi, dq = w_and_dwdq(float(ri) / h, kind, dim, h)
        w.flat[i] = wi
        dw.flat[i] = dq / h
    return w, dw
