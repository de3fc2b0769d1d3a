"""Axisymmetric runs: coordinates (r, z) in x[:, 0], x[:, 1], the axis at r = 0.

Formulation ("planar operators on ring particles", docs/axisymmetric.md). A particle is a
ring about the axis: ``m`` is its ring mass 2 pi r rho dr dz, constant in time (what probes,
sums and conservation checks read). The pair terms see, under the name ``m``, the *planar*
mass ``m_planar = m / (2 pi |r|)``, so that m/rho is the particle's area in the (r, z) plane
and every planar pair sum is the planar SPH operator in (r, z) with the 2D kernel
(the same area as the 2-D density eta = 2 pi r rho of Garcia-Senz & Relano 2012, written with
the true density). What the planar operators miss are the hoop terms of the cylindrical
equations; each physics adds its own as a per-particle term (continuity -rho u_r / r,
viscosity mu ((1/r) du/dr - u_r/r^2 e_r) / rho, curvature -n_r / r). The pressure gradient
needs no hoop term: it is the planar gradient of the true pressure.

Axis: mirror (ghost) particles. Every fluid particle within the kernel support (plus the
Verlet skin) of the axis has a ghost at (-r, z) that carries all its fields, vectors with the
r component negated (u_r -> -u_r), like the reflective ghosts of Brookshaw (1985) and
Wang et al.; their mobile flag is ``GHOST`` (2): pair terms count them as fluid, probes and
output (``mobile == 1``) do not. Ghosts are refreshed from their originals before every
generated pass and re-selected whenever a real particle near the axis has none, or at the
core's reorders. A real particle that lands at r < 0 after a step is reflected back
(r -> -r, u_r -> -u_r) and counted (``axis_reflections`` in summary.json; the tests require 0).
Wall particles are not mirrored: wall bodies reach across the axis (lo r < 0) and are fixed.
"""
from __future__ import annotations

import math

import numpy as np

from .particles import Field

#: mobile flag of a mirror particle (fluid to the pair terms, not to probes and output)
GHOST = 2
#: fields the core adds to an axisymmetric run
AXIS_FIELDS = (Field("m_planar", doc="planar mass m / (2 pi |r|) that the pair terms read as m [kg/m]"),)
#: names a pair term reads that resolve to another field in axisymmetric runs
ALIASES = {"m": "m_planar"}


def ring_masses(x: np.ndarray, rho: np.ndarray, dx: float, mobile: np.ndarray) -> np.ndarray:
    """Ring mass 2 pi r rho dx^2 of fluid particles; walls keep the planar rho dx^2 (they are
    fixed, and their pair terms use their area V_wall = m / rho0)."""
    planar = rho * dx * dx
    return np.where(mobile == 1, 2.0 * math.pi * np.abs(x[:, 0]) * planar, planar)


class Axis:
    """The mirror particles of one axisymmetric simulation."""

    def __init__(self, support: float, skin: float):
        self.need = support            # a real particle nearer the axis than this needs a ghost
        self.select = support + skin   # ghosts are made for real fluid nearer than this
        self.orig = np.empty(0, np.int64)   # index of each ghost's original
        self.first = 0                 # ghosts are the rows first..n-1
        self.n_expected = -1
        self.reflections = 0

    # ------------------------------------------------------------------ ghost set
    def has_ghosts(self, P) -> bool:
        return self.orig.size > 0 and P.n == self.n_expected

    def stale(self, P) -> bool:
        """A real fluid particle within the support of the axis lacks its ghost."""
        if P.n != self.n_expected:
            return True
        real = P["mobile"][: self.first] == 1
        near = real & (P["x"][: self.first, 0] < self.need)
        covered = np.zeros(self.first, dtype=bool)
        covered[self.orig] = True
        return bool(np.any(near & ~covered))

    def remove(self, sim) -> None:
        """Drop every ghost (before a reorder or a re-selection)."""
        P = sim.particles
        ghost = P["mobile"] == GHOST
        if ghost.any():
            sim.resize(~ghost)
        self.orig = np.empty(0, np.int64)
        self.first = P.n
        self.n_expected = P.n

    def add(self, sim) -> None:
        """Append a ghost for every real fluid particle within `select` of the axis."""
        P = sim.particles
        real = P["mobile"] == 1
        orig = np.nonzero(real & (P["x"][:, 0] < self.select))[0]
        self.first = P.n
        if orig.size:
            new = {name: self._mirrored(P, name, orig) for name in P.arrays if name != "id"}
            new["mobile"] = np.full(orig.size, GHOST, np.int8)
            sim.resize(np.ones(P.n, dtype=bool), new)
        self.orig = orig
        self.n_expected = P.n

    def maintain(self, sim) -> None:
        """Re-select the ghosts if a real particle near the axis has none."""
        if self.stale(sim.particles):
            self.remove(sim)
            self.add(sim)

    @staticmethod
    def _mirrored(P, name: str, orig: np.ndarray) -> np.ndarray:
        v = P[name][orig].copy()
        if P.fields[name].components == "dim":
            v[:, 0] = -v[:, 0]
        return v

    # ------------------------------------------------------------------ values
    def refresh(self, P, names=None) -> None:
        """Ghost values from their originals (all fields, or the named ones), and the planar
        masses of every particle."""
        if self.orig.size and P.n == self.n_expected:
            g = slice(self.first, P.n)
            # the planar masses below are computed from m: a pass that reads them (as `m`) needs
            # the mirrors' m refreshed too (m changes by vaporization; until December 2026 the
            # mirrors kept the step's start m at the midpoint: 7e-5 of the transfer unbalanced)
            for name in (P.arrays if names is None else {*names, "m"}):
                if name in ("id", "mobile") or name not in P.arrays:
                    continue
                a = P[name]
                a[g] = a[self.orig]
                if P.fields[name].components == "dim":
                    a[g, 0] = -a[g, 0]
        self.planar_masses(P)

    @staticmethod
    def planar_masses(P) -> None:
        x, m, mobile = P["x"], P["m"], P["mobile"]
        mp = P["m_planar"]
        fluid = mobile != 0
        mp[fluid] = m[fluid] / (2.0 * math.pi * np.abs(x[fluid, 0]))
        mp[~fluid] = m[~fluid]

    def reflect(self, P) -> int:
        """Put real particles that crossed the axis back (r -> -r, u_r -> -u_r); count them."""
        n = self.first if self.orig.size and P.n == self.n_expected else P.n
        x, u = P["x"], P["u"]
        crossed = np.nonzero((P["mobile"][:n] == 1) & (x[:n, 0] < 0.0))[0]
        if crossed.size:
            x[crossed, 0] = -x[crossed, 0]
            u[crossed, 0] = -u[crossed, 0]
            self.reflections += int(crossed.size)
        return int(crossed.size)


def real(P) -> np.ndarray:
    """Particles that are not mirror particles (all of them in a planar run)."""
    return P["mobile"] != GHOST
