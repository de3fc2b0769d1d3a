"""Explicit midpoint (predictor-corrector) time integration of all integrated fields."""
from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True)
def speed_check(u, rho, mobile):
    """Largest speed of mobile particles, and whether u and rho are finite (rho > 0) everywhere.
    Serial: a reduction this cheap is not worth a parallel region (see docs/benchmarks.md)."""
    n, dim = u.shape
    v2max = 0.0
    bad = 0
    for i in range(n):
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
        self._update_fn = None
        self._names: tuple = ()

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
        """f = f(n) + dt rate for every integrated field in one generated parallel loop."""
        P = self.particles
        names = tuple(P.rates)
        if names != self._names:
            from .loops import integrator_update
            self._update_fn = integrator_update([(n, _rows(P[n]).shape[1]) for n in names])
            self._names = names
        arrays = []
        for n in names:
            arrays += [_rows(P[n]), _rows(self.saved[n]), _rows(P.rate(n))]
        self._update_fn(dt, P["mobile"], *arrays)

    def step(self, sim, dt: float) -> None:
        """Advance sim by dt; rates at time n must already be evaluated."""
        t0 = sim.t
        self._save()
        self._update(0.5 * dt)
        sim.t = t0 + 0.5 * dt
        sim.evaluate()
        self._update(dt)
        sim.t = t0 + dt
