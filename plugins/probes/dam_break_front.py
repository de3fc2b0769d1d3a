"""Dam-break surge front against Koshizuka & Oka (1996).

The front Z is the largest distance from the left wall of the column's *main piece* (the
heaviest connected piece of its fluid, pairs closer than `link` dx: liquid_clusters) plus dx/2
(the particle's own extent), recorded every `every` steps as Z/a against T = t sqrt(2 g / a);
the error at each measured point with T <= T_max is |Z_sim - Z_exp| / Z_exp. A droplet or a
single particle thrown ahead of the surge does not move the front; the front of all the fluid
is kept as a second series (`Z_any_over_a`) to show how far the spray runs ahead.
"""
from __future__ import annotations

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, hookimpl

from .liquid_clusters import pieces

#: Koshizuka & Oka (1996) as collected in PHYSICS.md section 7: (T, Z/a).
KOSHIZUKA_OKA = np.array([
    (0.0, 1.000), (0.381, 1.111), (0.769, 1.252), (1.153, 1.505), (1.537, 1.892),
    (1.935, 2.241), (2.323, 2.615), (2.719, 3.003), (3.096, 3.624)])


class DamBreakConfig(PluginConfig):
    column_width: float = F(gt=0.0, description="initial column width a [m]")
    left_wall: float = F(0.0, description="x of the wall the column leans on [m]")
    t_max: float = F(3.0, gt=0.0, description="compare up to this T = t sqrt(2g/a)")
    tolerance: float = F(0.10, gt=0.0, description="goal for the mean relative error")
    phase: str | None = F(None, description="the column's phase (needed with air in the tank); none: all fluid")
    every: int = F(5, ge=1, description="sample every this many steps")
    link: float = F(1.5, gt=0.0, le=2.0, description="particles closer than this many dx belong to the "
                                                     "same piece")


def column_fluid(mobile: np.ndarray, phase: np.ndarray, k: int) -> np.ndarray:
    """The column's fluid: mobile particles of phase k (k < 0: any fluid)."""
    return (mobile == 1) & ((phase == k) if k >= 0 else True)


def main_piece_front(x: np.ndarray, sel: np.ndarray, m: np.ndarray, offsets, idx, r, link: float) -> float:
    """Largest x of the heaviest connected piece of the selected particles."""
    body = pieces(offsets, idx, r, sel, m, link).main()
    return float(x[body, 0].max()) if body.size else float("nan")


class DamBreakFront(Physics):
    name = "dam_break_front"
    stage = "analysis"
    section = "analysis"
    summary = "surge-front position against Koshizuka & Oka (1996)"
    Config = DamBreakConfig
    phase_config = ("phase",)


    def setup(self, sim):
        self.g = float(np.linalg.norm(sim.gravity))
        self.k = self.phase_index(sim, self.config.phase) if self.config.phase else -1
        self.samples: list[tuple[float, float, float]] = []
        self.calls = 0
        self._record(sim)

    def _record(self, sim):
        c = self.config
        P, nb = sim.particles, sim.nbrs
        sel = column_fluid(P["mobile"], P["phase"], self.k)
        z = main_piece_front(P["x"], sel, P["m"], nb.offsets, nb.idx, nb.r, c.link * sim.dx)
        z_any = float(P["x"][sel, 0].max())
        scale = 1.0 / c.column_width
        self.samples.append((sim.t * np.sqrt(2 * self.g / c.column_width),
                             (z + 0.5 * sim.dx - c.left_wall) * scale, (z_any + 0.5 * sim.dx - c.left_wall) * scale))

    def after_step(self, sim):
        self.calls += 1
        if self.calls % self.config.every == 0:
            self._record(sim)

    def diagnostics(self, sim):
        self._record(sim)
        T, Z, _ = np.array(self.samples).T
        ref = KOSHIZUKA_OKA[(KOSHIZUKA_OKA[:, 0] > 0) & (KOSHIZUKA_OKA[:, 0] <= min(self.config.t_max, T[-1]))]
        if ref.size == 0:
            return {}
        z_sim = np.interp(ref[:, 0], T, Z)
        err = np.abs(z_sim - ref[:, 1]) / ref[:, 1]
        tol = self.config.tolerance
        return {
            "front_mean_error": {"value": float(err.mean()), "reference": 0.0,
                                 "error": float(err.mean()), "tolerance": tol},
            "front_max_error": {"value": float(err.max()), "reference": 0.0,
                                "error": float(err.max()), "tolerance": 2 * tol},
        }

    def series(self):
        T, Z, Z_any = np.array(self.samples).T
        return {"T": T, "Z_over_a": Z, "Z_any_over_a": Z_any, "reference_T": KOSHIZUKA_OKA[:, 0],
                "reference_Z_over_a": KOSHIZUKA_OKA[:, 1]}


@hookimpl
def sphkit_physics():
    return [DamBreakFront]
