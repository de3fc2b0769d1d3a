"""Open boundaries: a region that holds given values (a reservoir) and an outflow.

* ``hold``: in the region ``where`` (an expression in x, y, z and the case parameters; fixed
  in space, not attached to particles), fluid particles carry the given values of the named
  fields before every rate evaluation and after every step: the far field of an evaporating
  drop at Y = Y_L, the open end of a Stefan tube at Y_H. Particles flow through the region;
  whichever particle is inside holds the value, so the held surface does not move with the flow.
  ``mirrored`` (default): a held particle carries 2 value - (Shepard average of the free
  particles around it), so the value holds on the region's surface, not on its first particles'
  centres (a dx/2 offset: measured in the Stefan tube, 0.8 % of the flux at 80 per H).
* ``hold_density``: the region also keeps its phase's reference density rho_0 (so its pressure
  p_r) by exchanging mass with the far field after every step (removing what the flow brings
  in, restoring what it takes out): an outlet at ambient pressure that needs no open side (a
  periodic box around an evaporating drop, a closed Stefan tube); the net mass removed is counted.
* ``outflow``: fluid particles that leave the domain across a non-periodic side are removed
  (the Stefan flow and an evaporating drop's vapour push gas out of the domain). The mass they
  carry is counted, so mass accounting stays exact: summary metric ``outflow_mass``.
"""
from __future__ import annotations

import numpy as np
from pydantic import Field as F

from sphkit.api import Field, Physics, PluginConfig, hookimpl
from sphkit.scene import evaluate


class OpenBoundaryConfig(PluginConfig):
    where: str | None = F(None, description="region that holds the values of `hold` (expression in x, y, z "
                                            "and the parameters, e.g. 'x**2 + y**2 > r_L**2')")
    hold: dict[str, float] = F(default_factory=dict, description="field -> value held in the region")
    mirrored: bool = F(True, description="held values on the region's surface: a held particle carries 2 value - "
                                         "(average of the free neighbours), as the heat plugin's walls do")
    hold_density: bool = F(False, description="the region keeps rho = rho_0 of its phase by exchanging mass "
                                               "with the far field (an outlet at the background pressure)")
    outflow: bool = F(True, description="remove fluid particles that leave the domain across a non-periodic side")


def free_neighbour_weights(sim, inside: np.ndarray):
    """Pairs (held a, free fluid b) of the pair list with their W, and sum_b W per particle."""
    P, nb = sim.particles, sim.nbrs
    rows = np.repeat(np.arange(P.n), np.diff(nb.offsets[: P.n + 1]))
    cols = nb.idx[: rows.size]
    w = nb.w[: rows.size]
    keep = inside[rows] & ~inside[cols] & (P["mobile"][cols] == 1)
    rows, cols, w = rows[keep], cols[keep], w[keep]
    return rows, cols, w, np.bincount(rows, weights=w, minlength=P.n)


class OpenBoundary(Physics):
    name = "open_boundary"
    stage = "topology"
    summary = "a region holding given field values (reservoir) and an outflow through the domain's sides"
    Config = OpenBoundaryConfig

    def fields(self, scene):
        return [Field(name, doc=f"held at {value:g} in the reservoir region") for name, value in self.config.hold.items()]

    def setup(self, sim):
        c = self.config
        if (c.hold or c.hold_density) and not c.where:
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
        self._hold(sim)

    def _region(self, sim) -> np.ndarray:
        P = sim.particles
        return (P["mobile"] == 1) & (evaluate(self.config.where, P["x"], self.params,
                                              "physics.open_boundary.where") != 0)

    def _hold(self, sim, mirrored: bool = False) -> None:
        if not self.config.hold:
            return
        P = sim.particles
        inside = self._region(sim)
        weights = free_neighbour_weights(sim, inside) if mirrored else None
        for name, value in self.config.hold.items():
            P[name][inside] = value
            if weights is not None:
                rows, cols, w, acc0 = weights
                acc1 = np.bincount(rows, weights=w * P[name][cols], minlength=P.n)
                near = inside & (acc0 > 0)
                P[name][near] = 2.0 * value - acc1[near] / acc0[near]

    def _sink(self, sim) -> None:
        """The region exchanges mass with the far field so that rho = rho_0: m -> m rho_0 / rho.
        Both ways: a one-way sink pumps (it takes mass from every compression of an acoustic
        oscillation and gives none back: measured in the Stefan tube, a drift 6x the Stefan
        velocity and a 2 % low flux)."""
        P = sim.particles
        inside = self._region(sim)
        rho0 = sim.phases["rho0"][P["phase"]]
        over = inside & (P["rho"] > rho0)
        if over.any():
            m_new = P["m"][over] * rho0[over] / P["rho"][over]
            self.removed_mass += float((P["m"][over] - m_new).sum())
            P["m"][over] = m_new
            P["rho"][over] = rho0[over]

    def prepare(self, sim):
        self._hold(sim, mirrored=self.config.mirrored)

    def after_step(self, sim):
        P = sim.particles
        if self.config.outflow and self.open_axes:
            x = P["x"]
            out = np.zeros(P.n, bool)
            for a in self.open_axes:
                out |= (x[:, a] < self.lo[a]) | (x[:, a] >= self.hi[a])
            out &= P["mobile"] == 1
            if out.any():
                self.removed += int(out.sum())
                self.removed_mass += float(P["m"][out].sum())
                sim.resize(~out)
        if self.config.hold_density:
            self._sink(sim)
        self._hold(sim)

    def diagnostics(self, sim):
        return {"outflow_particles": {"value": self.removed, "reference": None, "error": None, "tolerance": None},
                "outflow_mass": {"value": self.removed_mass, "reference": None, "error": None, "tolerance": None}}


@hookimpl
def sphkit_physics():
    return [OpenBoundary]
