"""Explicit midpoint (predictor-corrector) time integration of all integrated fields."""
from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(parallel=True, cache=True)
def _axpy_mobile(out, base, rate, dt, mobile):
    """out = base + dt * rate on mobile particles (rows); fixed particles keep base."""
    n = out.shape[0]
    for i in prange(n):
        if mobile[i]:
            for k in range(out.shape[1]):
                out[i, k] = base[i, k] + dt * rate[i, k]
        else:
            for k in range(out.shape[1]):
                out[i, k] = base[i, k]


@njit(parallel=True, cache=True)
def speed_check(u, rho, mobile):
    """Largest speed of mobile particles, and whether u and rho are finite (rho > 0) everywhere."""
    n, dim = u.shape
    v2max = 0.0
    bad = 0
    for i in prange(n):
        s = 0.0
        for a in range(dim):
            s += u[i, a] * u[i, a]
        ok = np.isfinite(s) and np.isfinite(rho[i]) and rho[i] > 0.0
        bad += 0 if ok else 1
        v2max = max(v2max, s if (ok and mobile[i]) else 0.0)
    return np.sqrt(v2max), bad == 0


def _rows(a: np.ndarray) -> np.ndarray:
    return a.reshape(a.shape[0], -1)


class Midpoint:
    """f(n+1) = f(n) + dt * rate(f(n) + dt/2 * rate(f(n))): second order, two evaluations."""

    evaluations_per_step = 2

    def __init__(self, particles):
        self.particles = particles
        self.saved: dict[str, np.ndarray] = {}

    def begin_step(self, sim) -> None:
        """Rates at time n are needed for dt and the predictor."""
        sim.evaluate()

    def _save(self) -> None:
        P = self.particles
        for name in P.rates:
            a = P[name]
            buf = self.saved.get(name)
            if buf is None or buf.shape != a.shape:
                buf = self.saved[name] = np.empty_like(a)
            buf[...] = a

    def _update(self, dt: float) -> None:
        P = self.particles
        mobile = P["mobile"]
        for name, rate in P.rates.items():
            _axpy_mobile(_rows(P[name]), _rows(self.saved[name]), _rows(rate), dt, mobile)

    def step(self, sim, dt: float) -> None:
        """Advance sim by dt; rates at time n must already be evaluated."""
        t0 = sim.t
        self._save()
        self._update(0.5 * dt)
        sim.t = t0 + 0.5 * dt
        sim.evaluate()
        self._update(dt)
        sim.t = t0 + dt
