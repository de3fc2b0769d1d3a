"""Periodic boundaries: positions wrap into the domain on periodic axes.

The neighbour search already measures distances by minimum image on those axes; this plugin
keeps the positions themselves inside [lo, hi).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from sphkit.api import Physics, hookimpl


@njit(cache=True)
def wrap(x, lo, length, axes):
    for i in range(x.shape[0]):
        for a in axes:
            x[i, a] = lo[a] + (x[i, a] - lo[a]) % length[a]


class Periodic(Physics):
    name = "periodic"
    stage = "topology"
    axisymmetric = True  # z may be periodic; r cannot (the case refuses it)
    summary = "wrap positions on periodic axes"

    @classmethod
    def needed(cls, scene, config):
        axes = [a for a, p in enumerate(scene.periodic) if p]
        if axes:
            return True, f"domain.periodic on axes {axes}"
        return False, "no periodic axis"

    def setup(self, sim):
        d = sim.case.domain
        self.lo = np.array(d.lo, float)
        self.length = np.array(d.hi, float) - self.lo
        self.axes = np.array([a for a, p in enumerate(d.periodic or []) if p], dtype=np.int64)

    def after_step(self, sim):
        wrap(sim.particles["x"], self.lo, self.length, self.axes)


@hookimpl
def sphkit_physics():
    return [Periodic]
