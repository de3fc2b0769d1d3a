"""Open boundaries: a region that holds given values (a reservoir) and an outflow.

* ``hold``: in the region ``where`` (an expression in x, y, z and the case parameters; fixed
  in space, not attached to particles), fluid particles carry the given values of the named
  fields before every rate evaluation and after every step: the far field of an evaporating
  drop at Y = Y_L, the open end of a Stefan tube at Y_H. Particles flow through the region;
  whichever particle is inside holds the value, so the held surface does not move with the flow.
  ``mirrored`` (default): a held particle carries 2 value - (Shepard average of the free
  particles around it), so the value holds on the region's surface, not on its first particles'
  centres (a dx/2 offset: measured in the Stefan tube, 0.8 % of the flux at 80 per H).
* ``outlet``: the region is a pressure outlet (a buffer): its particles carry the background
  pressure p_r (the ambient the flow leaves into) and the velocity of the free fluid next to
  them (its Shepard average: zero gradient), and they leave the domain through its sides. The
  buffer's first layer takes the free fluid's density too (`outlet_volume: free`), so that its
  volume m/rho in the pressure term is the free fluid's and the free fluid feels p - p_r only;
  the deeper buffer, which no free particle reaches, carries rho_0. Without an outlet a gas at
  p_r > 0 drains through an open side at once, and at p_r = 0 it separates from a liquid (both
  measured); mass scaled to rho_0 in place instead pumps (a one-way sink) or crowds particles
  until they blow up (two-way).
* ``outflow``: fluid particles that leave the domain across a non-periodic side are removed
  (the Stefan flow and an evaporating drop's vapour push gas out of the domain). The mass they
  carry is counted, so mass accounting stays exact: summary metric ``outflow_mass``.

Axisymmetric runs: the region's expression reads x = r, y = z (``x**2 + y**2 > r_L**2`` is a
sphere); the axis r = 0 is not an outflow side (no particle crosses it); the held values reach
the mirror particles when they are refreshed from their originals.
"""
from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit
from pydantic import Field as F

from sphkit.api import Field, Physics, PluginConfig, hookimpl
from sphkit.scene import evaluate


class OpenBoundaryConfig(PluginConfig):
    where: str | None = F(None, description="region that holds the values of `hold` (expression in x, y, z "
                                            "and the parameters, e.g. 'x**2 + y**2 > r_L**2')")
    hold: dict[str, float] = F(default_factory=dict, description="field -> value held in the region")
    mirrored: bool = F(True, description="held values on the region's surface: a held particle carries 2 value - "
                                         "(average of the free neighbours), as the heat plugin's walls do")
    outlet: bool = F(False, description="the region is a pressure outlet: p = p_r and the velocity of the fluid "
                                         "next to it; its particles leave through the domain's sides")
    outflow: bool = F(True, description="remove fluid particles that leave the domain across a non-periodic side")
    outlet_volume: Literal["free", "rho0"] = F(
        "free", description="outlet: the density, and so the volume m/rho in the pressure term, of the buffer "
                            "particles next to the free fluid: free, the free fluid's (its Shepard average, zero "
                            "gradient as the velocity); rho0, their phase's rho_0 (until December 22: a buffer "
                            "whose volume exceeds the space it fills pushes back, and the Stefan tube's gas "
                            "compressed by the vapour's whole mass, docs/evaporation.md). p is p_r either way")


@njit(cache=True)
def free_average(offsets, idx, w, inside, mobile, values, out):
    """out[a] = Shepard average of `values` over the free fluid neighbours of each region
    particle a (NaN where it has none)."""
    for a in range(inside.size):
        out[a] = np.nan
        if not inside[a]:
            continue
        ws = 0.0
        acc = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = idx[k]
            if mobile[b] == 1 and not inside[b]:
                ws += w[k]
                acc += w[k] * values[b]
        if ws > 0.0:
            out[a] = acc / ws


@njit(cache=True)
def sweep_velocities(offsets, idx, w, inside, mobile, u, max_sweeps):
    """Region particles take the Shepard average velocity of their known fluid neighbours,
    sweep after sweep (Jacobi: a sweep reads only what earlier sweeps set), starting from the
    free fluid; a region particle no sweep reaches is set at rest."""
    n, dim = u.shape
    known = np.empty(n, np.bool_)
    for a in range(n):
        known[a] = not inside[a]
    acc = np.zeros(dim)
    for _ in range(max_sweeps):
        reached = np.zeros(n, np.bool_)
        for a in range(n):
            if known[a]:
                continue
            ws = 0.0
            acc[:] = 0.0
            for k in range(offsets[a], offsets[a + 1]):
                b = idx[k]
                if mobile[b] == 1 and known[b]:
                    ws += w[k]
                    for d in range(dim):
                        acc[d] += w[k] * u[b, d]
            if ws > 0.0:
                for d in range(dim):
                    u[a, d] = acc[d] / ws
                reached[a] = True
        if not reached.any():
            break
        for a in range(n):
            known[a] = known[a] or reached[a]
    for a in range(n):
        if not known[a]:
            for d in range(dim):
                u[a, d] = 0.0


class OpenBoundary(Physics):
    name = "open_boundary"
    stage = "topology"
    summary = "a region holding given field values (reservoir) and an outflow through the domain's sides"
    Config = OpenBoundaryConfig
    axisymmetric = True

    def fields(self, scene):
        return [Field(name, doc=f"held at {value:g} in the reservoir region") for name, value in self.config.hold.items()]

    def setup(self, sim):
        c = self.config
        if (c.hold or c.outlet) and not c.where:
            raise ValueError("physics.open_boundary.where: give the region that holds "
                             f"{', '.join(c.hold) or 'the density'} (an expression in x, y, z)")
        for name in c.hold:
            if name in ("x", "u", "m", "rho", "phase", "mobile", "id"):
                raise ValueError(f"physics.open_boundary.hold.{name}: a core field cannot be held; "
                                 "hold a transported value (Y, T)")
        d = sim.case.domain
        self.lo, self.hi = np.array(d.lo, float), np.array(d.hi, float)
        self.open_axes = [a for a, p in enumerate(d.periodic or [False] * sim.dim) if not p]
        self.params = dict(sim.case.parameters)
        self.removed = 0
        self.removed_mass = 0.0
        self.sweeps = 64  # Jacobi sweeps of the buffer velocity: each reaches 2h deeper
        self._hold(sim)

    def _region(self, sim) -> np.ndarray:
        """Fluid particles in the region, from the current positions (not cached: a reorder
        permutes the arrays in place at the same time and count; a cached mask applied the
        held values to other particles and put NaN into a drop's temperature)."""
        P = sim.particles
        return (P["mobile"] == 1) & (evaluate(self.config.where, P["x"], self.params,
                                              "physics.open_boundary.where") != 0)

    def _hold(self, sim, mirrored: bool = False) -> None:
        if not self.config.hold:
            return
        P = sim.particles
        inside = self._region(sim)
        for name, value in self.config.hold.items():
            if mirrored:
                avg, near = self._free_average(sim, inside, name)
                P[name][inside & ~near] = value
                P[name][near] = 2.0 * value - avg[near]
            else:
                P[name][inside] = value

    @staticmethod
    def _free_average(sim, inside: np.ndarray, name: str) -> tuple[np.ndarray, np.ndarray]:
        """The Shepard average of field `name` over the free (not held) fluid around each region
        particle, and which region particles have free neighbours (the region's first layer)."""
        P, nb = sim.particles, sim.nbrs
        avg = np.empty(P.n)
        free_average(nb.offsets, nb.idx, nb.w, inside, P["mobile"], P[name], avg)
        return avg, inside & np.isfinite(avg)

    def _outlet(self, sim) -> None:
        """Buffer particles: rho_0 of their phase, and the velocity of the free fluid carried
        into the buffer (zero gradient): Jacobi sweeps of the Shepard average over their fluid
        neighbours, starting from the free fluid alone, so the acceleration that the domain's
        edge gives the outer buffer (no neighbours beyond it) never enters (measured: averaging
        the integrated buffer velocities drained a gas at rest through the sides)."""
        P = sim.particles
        inside = self._region(sim)
        if not inside.any():
            return
        P["rho"][inside] = sim.phases["rho0"][P["phase"][inside]]
        nb = sim.nbrs
        sweep_velocities(nb.offsets, nb.idx, nb.w, inside, P["mobile"], P["u"], self.sweeps)

    def rates(self, sim):
        """Buffer particles move kinematically: no acceleration, no density change (the outlet
        sets u and rho after each step); without this the domain's edge accelerates the outer
        buffer out within each step (1e6 m/s^2 at p_r = 10 Pa) and the buffer drains."""
        if self.config.outlet:
            P = sim.particles
            inside = self._region(sim)
            P.rate("u")[inside] = 0.0
            P.rate("rho")[inside] = 0.0

    def prepare(self, sim):
        """Before every evaluation: the held values, and in an outlet rho_0 and p_r (after the
        generated passes: a summation density, physics.continuity.summation, would otherwise
        give the buffer the density of its arrangement; particles leaving through the
        domain's sides thin it, and a thinned buffer at p < p_r drained the gas: measured)."""
        if self.config.outlet:
            P = sim.particles
            inside = self._region(sim)
            k = P["phase"][inside]
            P["rho"][inside] = sim.phases["rho0"][k]
            if self.config.outlet_volume == "free":  # the first layer: the only one the free fluid reaches
                avg, near = self._free_average(sim, inside, "rho")
                P["rho"][near] = avg[near]
            P["p"][inside] = sim.phases["p_r"][k]
        self._hold(sim, mirrored=self.config.mirrored)

    def after_step(self, sim):
        P = sim.particles
        if self.config.outlet:  # before any removal: the pair list is the step's
            self._outlet(sim)
        if self.config.outflow and self.open_axes:
            x = P["x"]
            out = np.zeros(P.n, bool)
            for a in self.open_axes:
                if not (a == 0 and sim.scene.axisymmetric):  # the axis is not a side
                    out |= x[:, a] < self.lo[a]
                out |= x[:, a] >= self.hi[a]
            out &= P["mobile"] == 1
            if out.any():
                self.removed += int(out.sum())
                self.removed_mass += float(P["m"][out].sum())
                sim.resize(~out)
        self._hold(sim)

    def diagnostics(self, sim):
        return {"outflow_particles": {"value": self.removed, "reference": None, "error": None, "tolerance": None},
                "outflow_mass": {"value": self.removed_mass, "reference": None, "error": None, "tolerance": None}}


@hookimpl
def sphkit_physics():
    return [OpenBoundary]
