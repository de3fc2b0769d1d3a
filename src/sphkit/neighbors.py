"""Cell-list neighbour search: counting sort into cells, then a CSR list of pairs.

The list is a gather list (each particle stores all its neighbours), so every physics loop
is a `prange` over particles with no atomics. For each pair it stores the separation
r_ab = x_a - x_b (minimum image on periodic axes), |r_ab|, W_ab and F_ab = W'(r)/r, so
plugins never recompute kernels.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit, prange

from .kernels import SUPPORT_RADIUS, w_and_f


@dataclass
class Grid:
    """Cells of side >= the kernel support covering the domain box."""

    lo: np.ndarray
    hi: np.ndarray
    periodic: np.ndarray  # int8 per axis
    cell_size: np.ndarray
    ncell: np.ndarray  # int64 per axis (always 3 entries; unused axes are 1)

    @classmethod
    def for_domain(cls, lo, hi, periodic, support: float) -> "Grid":
        lo = np.asarray(lo, dtype=float)
        hi = np.asarray(hi, dtype=float)
        dim = lo.size
        length = hi - lo
        ncell = np.ones(3, dtype=np.int64)
        size = np.ones(3, dtype=float)
        per = np.zeros(3, dtype=np.int8)
        for a in range(dim):
            n = max(int(np.floor(length[a] / support)), 1)
            per[a] = 1 if periodic[a] else 0
            if per[a] and n < 3:
                raise ValueError(
                    f"periodic axis {a} is {length[a]:g} long, less than 3 kernel supports "
                    f"({3 * support:g}); enlarge the domain or reduce h"
                )
            ncell[a] = n
            size[a] = length[a] / n
        lo3 = np.zeros(3)
        hi3 = np.ones(3)
        lo3[:dim] = lo
        hi3[:dim] = hi
        return cls(lo3, hi3, per, size, ncell)


@njit(cache=True)
def _cell_coord(xa: float, lo: float, size: float, n: int, periodic: int) -> int:
    c = int(np.floor((xa - lo) / size))
    if periodic:
        c = c % n
    elif c < 0:
        c = 0
    elif c >= n:
        c = n - 1
    return c


@njit(cache=True)
def bin_particles(x, lo, size, ncell, periodic, cell_of, counts, starts, order):
    """Counting sort of particles into cells: fills cell_of, counts, starts and order."""
    n, dim = x.shape
    counts[:] = 0
    for i in range(n):
        c = 0
        stride = 1
        for a in range(dim):
            c += stride * _cell_coord(x[i, a], lo[a], size[a], ncell[a], periodic[a])
            stride *= ncell[a]
        cell_of[i] = c
        counts[c] += 1
    s = 0
    for c in range(counts.size):
        starts[c] = s
        s += counts[c]
    starts[counts.size] = s
    fill = starts[:-1].copy()
    for i in range(n):
        c = cell_of[i]
        order[fill[c]] = i
        fill[c] += 1


@njit(cache=True)
def _min_image(d: float, length: float, periodic: int) -> float:
    if periodic:
        if d > 0.5 * length:
            d -= length
        elif d < -0.5 * length:
            d += length
    return d


@njit(parallel=True, cache=True)
def _count_pairs(x, lo, hi, size, ncell, periodic, starts, order, cell_of, radius, nnb):
    n, dim = x.shape
    r2max = radius * radius
    for i in prange(n):
        c = cell_of[i]
        ci = np.zeros(3, dtype=np.int64)
        rem = c
        for a in range(3):
            ci[a] = rem % ncell[a]
            rem //= ncell[a]
        cnt = 0
        for dz in range(-1 if dim > 2 else 0, 2 if dim > 2 else 1):
            for dy in range(-1 if dim > 1 else 0, 2 if dim > 1 else 1):
                for dxc in range(-1, 2):
                    off = (dxc, dy, dz)
                    cell = 0
                    stride = 1
                    ok = True
                    for a in range(3):
                        cc = ci[a] + off[a]
                        if cc < 0 or cc >= ncell[a]:
                            if periodic[a]:
                                cc = cc % ncell[a]
                            else:
                                ok = False
                        cell += stride * cc
                        stride *= ncell[a]
                    if not ok:
                        continue
                    for k in range(starts[cell], starts[cell + 1]):
                        j = order[k]
                        if j == i:
                            continue
                        r2 = 0.0
                        for a in range(dim):
                            d = _min_image(x[i, a] - x[j, a], hi[a] - lo[a], periodic[a])
                            r2 += d * d
                        if r2 < r2max:
                            cnt += 1
        nnb[i] = cnt


@njit(parallel=True, cache=True)
def _fill_pairs(x, lo, hi, size, ncell, periodic, starts, order, cell_of, radius,
                offsets, idx, rij, r, w, f, kind, h):
    n, dim = x.shape
    r2max = radius * radius
    for i in prange(n):
        c = cell_of[i]
        ci = np.zeros(3, dtype=np.int64)
        rem = c
        for a in range(3):
            ci[a] = rem % ncell[a]
            rem //= ncell[a]
        p = offsets[i]
        d = np.zeros(3)
        for dz in range(-1 if dim > 2 else 0, 2 if dim > 2 else 1):
            for dy in range(-1 if dim > 1 else 0, 2 if dim > 1 else 1):
                for dxc in range(-1, 2):
                    off = (dxc, dy, dz)
                    cell = 0
                    stride = 1
                    ok = True
                    for a in range(3):
                        cc = ci[a] + off[a]
                        if cc < 0 or cc >= ncell[a]:
                            if periodic[a]:
                                cc = cc % ncell[a]
                            else:
                                ok = False
                        cell += stride * cc
                        stride *= ncell[a]
                    if not ok:
                        continue
                    for k in range(starts[cell], starts[cell + 1]):
                        j = order[k]
                        if j == i:
                            continue
                        r2 = 0.0
                        for a in range(dim):
                            d[a] = _min_image(x[i, a] - x[j, a], hi[a] - lo[a], periodic[a])
                            r2 += d[a] * d[a]
                        if r2 < r2max:
                            idx[p] = j
                            for a in range(dim):
                                rij[p, a] = d[a]
                            rr = np.sqrt(r2)
                            r[p] = rr
                            wv, fv = w_and_f(rr, kind, dim, h)
                            w[p] = wv
                            f[p] = fv
                            p += 1


@njit(cache=True)
def _prefix(nnb, offsets):
    s = 0
    for i in range(nnb.size):
        offsets[i] = s
        s += nnb[i]
    offsets[nnb.size] = s
    return s


@dataclass
class NeighborList:
    """Pairs (a, b) within the support, grouped by a (CSR).

    For the pair k of particle a (offsets[a] <= k < offsets[a+1]): b = idx[k],
    rij[k] = x_a - x_b, r[k] = |rij[k]|, w[k] = W_ab, f[k] = W'(r)/r (grad_a W = f * rij).
    """

    dim: int
    kernel: int
    h: float
    grid: Grid
    offsets: np.ndarray = field(default=None)
    idx: np.ndarray = field(default=None)
    rij: np.ndarray = field(default=None)
    r: np.ndarray = field(default=None)
    w: np.ndarray = field(default=None)
    f: np.ndarray = field(default=None)
    npairs: int = 0
    # scratch for the cell list, reused between builds
    _cell_of: np.ndarray = field(default=None, repr=False)
    _counts: np.ndarray = field(default=None, repr=False)
    _starts: np.ndarray = field(default=None, repr=False)
    _order: np.ndarray = field(default=None, repr=False)
    _nnb: np.ndarray = field(default=None, repr=False)

    @property
    def radius(self) -> float:
        return SUPPORT_RADIUS * self.h

    def _ensure_particles(self, n: int) -> None:
        if self._cell_of is None or self._cell_of.size != n:
            ncells = int(np.prod(self.grid.ncell))
            self._cell_of = np.empty(n, dtype=np.int64)
            self._counts = np.empty(ncells, dtype=np.int64)
            self._starts = np.empty(ncells + 1, dtype=np.int64)
            self._order = np.empty(n, dtype=np.int64)
            self._nnb = np.empty(n, dtype=np.int64)
            self.offsets = np.empty(n + 1, dtype=np.int64)

    def sort_order(self, x: np.ndarray) -> np.ndarray:
        """Bin particles and return the permutation that orders them by cell."""
        self._ensure_particles(x.shape[0])
        g = self.grid
        bin_particles(x, g.lo, g.cell_size, g.ncell, g.periodic,
                      self._cell_of, self._counts, self._starts, self._order)
        return self._order

    def build(self, x: np.ndarray) -> None:
        """Rebuild the pair list for positions x (n, dim)."""
        self.sort_order(x)
        g = self.grid
        _count_pairs(x, g.lo, g.hi, g.cell_size, g.ncell, g.periodic, self._starts,
                     self._order, self._cell_of, self.radius, self._nnb)
        total = _prefix(self._nnb, self.offsets)
        if self.idx is None or self.idx.size < total:
            cap = int(total * 1.25) + 16  # grow with headroom so rebuilds rarely allocate
            self.idx = np.empty(cap, dtype=np.int64)
            self.rij = np.empty((cap, self.dim))
            self.r = np.empty(cap)
            self.w = np.empty(cap)
            self.f = np.empty(cap)
        _fill_pairs(x, g.lo, g.hi, g.cell_size, g.ncell, g.periodic, self._starts,
                    self._order, self._cell_of, self.radius, self.offsets, self.idx,
                    self.rij, self.r, self.w, self.f, self.kernel, self.h)
        self.npairs = total

    def neighbors_of(self, a: int) -> np.ndarray:
        """Indices of the neighbours of particle a (for tests and diagnostics)."""
        return self.idx[self.offsets[a]:self.offsets[a + 1]]
