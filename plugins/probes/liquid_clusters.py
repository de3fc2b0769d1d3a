"""Connected pieces of one phase, from the simulation's pair list.

Two particles of the phase belong to the same piece when a chain of pairs closer than `link`
joins them (scipy's connected components on the pair graph). The impact probes use it to
tell the drop's main body from splashed droplets and stray particles, so that a metric is
decided by a piece of liquid, never by a single particle.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components


@njit(cache=True)
def linked_pairs(offsets, idx, r, sel, link):
    """(a, b) of the listed pairs with both ends selected and r <= link (each pair once)."""
    ia = np.empty(idx.size, np.int64)
    ib = np.empty(idx.size, np.int64)
    count = 0
    for a in range(offsets.size - 1):
        if sel[a]:
            for k in range(offsets[a], offsets[a + 1]):
                b = idx[k]
                if b > a and sel[b] and r[k] <= link:
                    ia[count] = a
                    ib[count] = b
                    count += 1
    return ia[:count], ib[:count]


@dataclass(frozen=True)
class Pieces:
    """The pieces of the selected particles, largest mass first."""

    members: list[np.ndarray]   # particle indices of each piece (into the full store)
    masses: np.ndarray          # mass of each piece

    @property
    def total(self) -> float:
        return float(self.masses.sum())

    def main(self) -> np.ndarray:
        return self.members[0] if self.members else np.zeros(0, np.int64)


def pieces(offsets, idx, r, sel: np.ndarray, m: np.ndarray, link: float) -> Pieces:
    """Split the selected particles into connected pieces (pairs closer than `link`).

    `link` must not exceed the pair list's search radius; isolated particles are pieces of one.
    """
    chosen = np.flatnonzero(sel)
    if chosen.size == 0:
        return Pieces([], np.zeros(0))
    ia, ib = linked_pairs(offsets, idx, r, sel, link)
    local = np.full(sel.size, -1, np.int64)
    local[chosen] = np.arange(chosen.size)
    graph = coo_matrix((np.ones(ia.size, np.int8), (local[ia], local[ib])), shape=(chosen.size,) * 2)
    count, label = connected_components(graph, directed=False)
    masses = np.bincount(label, weights=m[chosen], minlength=count)
    order = np.argsort(-masses, kind="stable")
    by_label = np.argsort(label, kind="stable")
    bounds = np.searchsorted(label[by_label], np.arange(count + 1))
    members = [chosen[by_label[bounds[c]:bounds[c + 1]]] for c in order]
    return Pieces(members, masses[order])
