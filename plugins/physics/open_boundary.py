"""Open boundaries: a region that holds given values (a reservoir) and an outflow.

* ``hold``: in the region ``where`` (an expression in x, y, z and the case parameters; fixed
  in space, not attached to particles), fluid particles carry the given values of the named
  fields before every rate evaluation and after every step: the far field of an evaporating
  drop at Y = Y_L, the open end of a Stefan tube at Y_H. Particles flow through the region;
  whichever particle is inside holds the value, so the held surface does not move with the flow.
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
    outflow: bool = F(True, description="remove fluid particles that leave the domain across a non-periodic side")


class OpenBoundary(Physics):
    name = "open_boundary"
    stage = "topology"
    summary = "a region holding given field values (reservoir) and an outflow through the domain's sides"
    Config = OpenBoundaryConfig

    def fields(self, scene):
        return [Field(name, doc=f"held at {value:g} in the reservoir region") for name, value in self.config.hold.items()]

    def setup(self, sim):
        c = self.config
        if c.hold and not c.where:
            raise ValueError("physics.open_boundary.where: give the region that holds "
                             f"{', '.join(c.hold)} (an expression in x, y, z)")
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

    def _hold(self, sim) -> None:
        c = self.config
        if not c.hold:
            return
        P = sim.particles
        fluid = P["mobile"] == 1
        inside = fluid & (evaluate(c.where, P["x"], self.params, "physics.open_boundary.where") != 0)
        for name, value in c.hold.items():
            P[name][inside] = value

    def prepare(self, sim):
        self._hold(sim)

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
        self._hold(sim)

    def diagnostics(self, sim):
        return {"outflow_particles": {"value": self.removed, "reference": None, "error": None, "tolerance": None},
                "outflow_mass": {"value": self.removed_mass, "reference": None, "error": None, "tolerance": None}}


@hookimpl
def sphkit_physics():
    return [OpenBoundary]
