"""Cell-list neighbour search: counting sort into cells, then a CSR list of pairs.

The list is a gather list (each particle stores all its neighbours, except that with `mobile`
set two fixed particles are not paired: no relation needs wall-wall pairs), so every physics
loop is a `prange` over particles with no atomics. It stores only the neighbour indices: the
generated pair loops (sphkit.loops) compute r_ab = x_a - x_b (minimum image on periodic
axes), |r_ab|, W_ab and F_ab = W'(r)/r on the fly, which costs less than streaming them from
memory. For hand-written loops and probes the same geometry is available as `rij, r, w, f`,
computed on first access after an update at the current positions.

Verlet skin: the pairs are searched within 2h + skin and reused while no particle has moved
more than skin/2 since. A listed pair may therefore lie beyond the support: generated loops
skip it, and in `w, f` it carries exactly zero, so every sum over W or grad W is unaffected
(code that uses r alone must test r < 2h).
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


@njit(cache=True)
def _neighbor_cell(c: int, off: int, n: int, periodic: int) -> int:
    """Cell index along one axis after an offset, or -1 outside a non-periodic grid."""
    cc = c + off
    if cc < 0 or cc >= n:
        if periodic:
            return cc % n
        return -1
    return cc


@njit(cache=True)
def _capacity(cell_of, ncell, periodic, counts, dim, slots):
    """Upper bound of each particle's neighbours (the population of its 3^d cells), as padded
    CSR offsets: one scan can then store the pairs without counting them first."""
    nx, ny, nz = ncell[0], ncell[1], ncell[2]
    s = 0
    for i in range(cell_of.size):
        slots[i] = s
        c = cell_of[i]
        cx = c % nx
        cy = (c // nx) % ny
        cz = c // (nx * ny)
        for oz in range(-1 if dim > 2 else 0, 2 if dim > 2 else 1):
            kz = _neighbor_cell(cz, oz, nz, periodic[2])
            if kz < 0:
                continue
            for oy in range(-1 if dim > 1 else 0, 2 if dim > 1 else 1):
                ky = _neighbor_cell(cy, oy, ny, periodic[1])
                if ky < 0:
                    continue
                for ox in range(-1, 2):
                    kx = _neighbor_cell(cx, ox, nx, periodic[0])
                    if kx >= 0:
                        s += counts[kx + nx * (ky + ny * kz)]
    slots[cell_of.size] = s
    return s


@njit(parallel=True, cache=True)
def _scan_pairs(x, lo, hi, ncell, periodic, starts, order, cell_of, radius, slots, padded, nnb,
                mobile, skip_fixed):
    """Visit the 3^d cells around each particle and store its pairs from slots[i] on; with
    skip_fixed, pairs of two fixed particles (wall-wall: no relation uses them) are left out."""
    n, dim = x.shape
    r2max = radius * radius
    nx, ny, nz = ncell[0], ncell[1], ncell[2]
    for i in prange(n):
        c = cell_of[i]
        cx = c % nx
        cy = (c // nx) % ny
        cz = c // (nx * ny)
        p = slots[i]
        for oz in range(-1 if dim > 2 else 0, 2 if dim > 2 else 1):
            kz = _neighbor_cell(cz, oz, nz, periodic[2])
            if kz < 0:
                continue
            for oy in range(-1 if dim > 1 else 0, 2 if dim > 1 else 1):
                ky = _neighbor_cell(cy, oy, ny, periodic[1])
                if ky < 0:
                    continue
                for ox in range(-1, 2):
                    kx = _neighbor_cell(cx, ox, nx, periodic[0])
                    if kx < 0:
                        continue
                    cell = kx + nx * (ky + ny * kz)
                    for k in range(starts[cell], starts[cell + 1]):
                        j = order[k]
                        if j == i or (skip_fixed and mobile[i] == 0 and mobile[j] == 0):
                            continue
                        r2 = 0.0
                        for a in range(dim):
                            d = _min_image(x[i, a] - x[j, a], hi[a] - lo[a], periodic[a])
                            r2 += d * d
                        if r2 < r2max:
                            padded[p] = j
                            p += 1
        nnb[i] = p - slots[i]


@njit(cache=True)
def _compact(slots, padded, nnb, offsets, idx):
    """Padded pairs to CSR: idx[offsets[i]:offsets[i+1]] are the neighbours of i."""
    s = 0
    for i in range(nnb.size):
        offsets[i] = s
        src = slots[i]
        for k in range(nnb[i]):
            idx[s + k] = padded[src + k]
        s += nnb[i]
    offsets[nnb.size] = s
    return s


@njit(parallel=True, cache=True)
def _refresh_geometry(x, lo, hi, periodic, offsets, idx, rij, r):
    n, dim = x.shape
    for i in prange(n):
        for k in range(offsets[i], offsets[i + 1]):
            j = idx[k]
            r2 = 0.0
            for a in range(dim):
                d = _min_image(x[i, a] - x[j, a], hi[a] - lo[a], periodic[a])
                rij[k, a] = d
                r2 += d * d
            r[k] = np.sqrt(r2)


@njit(parallel=True, cache=True)
def _refresh_kernel(r, w, f, npairs, kind, dim, h):
    for k in prange(npairs):
        w[k], f[k] = w_and_f(r[k], kind, dim, h)  # exactly 0 beyond the support


def _refresh_pairs(x, lo, hi, periodic, offsets, idx, rij, r, w, f, kind, h, npairs):
    """Recompute separations and kernel values of the listed pairs (two vectorisable passes)."""
    _refresh_geometry(x, lo, hi, periodic, offsets, idx, rij, r)
    _refresh_kernel(r, w, f, npairs, kind, x.shape[1], h)


@njit(cache=True)
def _max_displacement(x, x_ref, lo, hi, periodic):
    n, dim = x.shape
    m2 = 0.0
    for i in range(n):
        s = 0.0
        for a in range(dim):
            d = _min_image(x[i, a] - x_ref[i, a], hi[a] - lo[a], periodic[a])
            s += d * d
        m2 = max(m2, s)
    return np.sqrt(m2)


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
    npairs: int = 0
    skin: float = 0.0  # [m], beyond the support 2h
    #: the particles' `mobile` field (0 = fixed); when set, two fixed particles are not paired
    mobile: np.ndarray | None = None
    builds: int = 0
    refreshes: int = 0
    _x_ref: np.ndarray = field(default=None, repr=False)
    _x: np.ndarray = field(default=None, repr=False)  # the positions of the last update
    _geometry_valid: bool = False
    _rij: np.ndarray = field(default=None, repr=False)
    _r: np.ndarray = field(default=None, repr=False)
    _w: np.ndarray = field(default=None, repr=False)
    _f: np.ndarray = field(default=None, repr=False)
    # scratch for the cell list, reused between builds
    _cell_of: np.ndarray = field(default=None, repr=False)
    _counts: np.ndarray = field(default=None, repr=False)
    _starts: np.ndarray = field(default=None, repr=False)
    _order: np.ndarray = field(default=None, repr=False)
    _nnb: np.ndarray = field(default=None, repr=False)
    _slots: np.ndarray = field(default=None, repr=False)
    _padded: np.ndarray = field(default=None, repr=False)

    @property
    def support(self) -> float:
        return SUPPORT_RADIUS * self.h

    @property
    def box(self) -> np.ndarray:
        """Length of the grid box per axis (3 entries): the period on periodic axes."""
        return self.grid.hi - self.grid.lo

    def _geometry(self):
        if not self._geometry_valid:
            cap = self.idx.size
            if self._r is None or self._r.size < cap:
                self._rij = np.empty((cap, self.dim))
                self._r = np.empty(cap)
                self._w = np.empty(cap)
                self._f = np.empty(cap)
            g = self.grid
            _refresh_pairs(self._x, g.lo, g.hi, g.periodic, self.offsets, self.idx, self._rij,
                           self._r, self._w, self._f, self.kernel, self.h, self.npairs)
            self._geometry_valid = True
        return self._rij, self._r, self._w, self._f

    @property
    def rij(self) -> np.ndarray:
        """x_a - x_b of every listed pair (minimum image), at the current positions."""
        return self._geometry()[0]

    @property
    def r(self) -> np.ndarray:
        return self._geometry()[1]

    @property
    def w(self) -> np.ndarray:
        """W_ab of every listed pair; exactly 0 beyond the support."""
        return self._geometry()[2]

    @property
    def f(self) -> np.ndarray:
        """F_ab = W'(r)/r of every listed pair (grad_a W_ab = f rij); 0 beyond the support."""
        return self._geometry()[3]

    @property
    def radius(self) -> float:
        """Search radius: the kernel support plus the skin."""
        return SUPPORT_RADIUS * self.h + self.skin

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

    def needs_rebuild(self, x: np.ndarray) -> bool:
        """Whether the list is stale for positions x (a particle moved more than skin/2)."""
        g = self.grid
        return (self._x_ref is None or self._x_ref.shape != x.shape or self.skin <= 0.0
                or _max_displacement(x, self._x_ref, g.lo, g.hi, g.periodic) > 0.5 * self.skin)

    def update(self, x: np.ndarray) -> None:
        """Make the list valid for positions x: keep the pairs, or rebuild if needed."""
        self._x = x
        self._geometry_valid = False
        if self.needs_rebuild(x):
            self.build(x)
            return
        self.refreshes += 1

    def invalidate(self) -> None:
        """Force a rebuild at the next update (particles were reordered, added or removed)."""
        self._x_ref = None

    def _allocate_pairs(self, cap: int) -> None:
        self.idx = np.empty(cap, dtype=np.int32)

    def build(self, x: np.ndarray) -> None:
        """Rebuild the pair list for positions x (n, dim)."""
        self.sort_order(x)
        g = self.grid
        n = x.shape[0]
        if self._slots is None or self._slots.size != n + 1:
            self._slots = np.empty(n + 1, dtype=np.int64)
        bound = _capacity(self._cell_of, g.ncell, g.periodic, self._counts, x.shape[1], self._slots)
        if self._padded is None or self._padded.size < bound:
            self._padded = np.empty(int(bound * 1.25) + 16, dtype=np.int32)
        skip = self.mobile is not None
        mobile = self.mobile if skip else self._slots[:0].astype(np.int8)  # unused without skip
        _scan_pairs(x, g.lo, g.hi, g.ncell, g.periodic, self._starts, self._order, self._cell_of,
                    self.radius, self._slots, self._padded, self._nnb, mobile, skip)
        total = int(self._nnb.sum())
        if self.idx is None or self.idx.size < total:
            self._allocate_pairs(int(total * 1.25) + 16)  # headroom: rebuilds rarely allocate
        _compact(self._slots, self._padded, self._nnb, self.offsets, self.idx)
        self.npairs = total
        self.builds += 1
        self._x = x
        self._geometry_valid = False
        if self.skin > 0.0:
            if self._x_ref is None or self._x_ref.shape != x.shape:
                self._x_ref = np.empty_like(x)
            self._x_ref[...] = x

    def neighbors_of(self, a: int) -> np.ndarray:
        """Indices of the neighbours of particle a (for tests and diagnostics)."""
        return self.idx[self.offsets[a]:self.offsets[a + 1]]
