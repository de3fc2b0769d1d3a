"""Spreading of a drop that hits a wall: its spread, wetted width and height against time.

Both are read from the drop's *main piece*: the heaviest connected piece of its liquid (pairs
closer than `link` dx, `liquid_clusters`), so that a stray particle or a splashed droplet
cannot decide a metric; the drop particles outside it are counted (`detached_particles`, at
the end and its largest value over the run).

    beta(t) = (x_max - x_min + dx) / D   over the drop's particles (the spread seen from above,
                                         what the experiments behind the correlations measure)
    contact(t) = the same over the drop's particles within 1.5 dx of the wall (the wetted
                 width; zero while the drop rides on a vapour film or has rebounded)
    height(t) = (y_max - y_wall + dx/2) / D   over the drop's particles within 2 dx of its
                                              centre line x_c (the apex height; a splashed
                                              droplet elsewhere does not count)

In axisymmetric runs (r, z) both are discs, beta = 2 (r_max + dx/2) / D, the apex is
read on the axis. In 3D (the wall normal along z) the spread is the disc's mean radius:
r_max of the main piece's particles about its centre of mass, taken in each of 8 sectors of
45 degrees and averaged, so that one particle does not decide it; beta = 2 (mean r_max + dx/2) / D,
the wetted width the same over the particles within 1.5 dx of the wall, the apex within 2 dx of
the vertical through the centre (a film across a periodic edge is not unfolded: the drop must
sit away from the edges, as in the impact cases). In both round geometries beta_max is compared with
Pasandideh-Fard et al. (1996) and Clanet et al. (2004), beta_max = 0.9 We^(1/4)
(`beta_max_clanet`), goal 10 %.

Metrics: beta_max and the time it is reached, in units of D/U (U the impact speed), the
largest wetted width contact_beta_max, and the final height. There is no pass/fail reference: the published correlations (Pasandideh-Fard et
al. 1996; Clanet et al. 2004) are for axisymmetric drops, and this probe also runs in 2D
(planar) scenes, where the spreading differs; the summary names the 3D correlation value only
for orientation. D and U are taken from the drop's body in the case (the last circle or sphere
of the phase: twice its radius and the norm of its velocity), so `--set` on the body changes
them too; the probe's `diameter` / `speed` override them only when given.
"""
from __future__ import annotations

import math

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, SeriesAxes, hookimpl

from .liquid_clusters import pieces


class ImpactSpreadingConfig(PluginConfig):
    phase: str = F(description="the drop's phase")
    diameter: float | None = F(None, gt=0.0, description="drop diameter D [m]; default: from the drop's body")
    speed: float | None = F(None, gt=0.0, description="impact speed U [m/s]; default: from the drop's body")
    wall_y: float = F(0.0, description="height of the wall surface [m]")
    every: int = F(20, ge=1, description="sample every this many steps")
    link: float = F(1.5, gt=0.0, le=2.0, description="drop particles closer than this many dx belong "
                                                     "to the same piece")


def drop_scale(case, phase: str, diameter: float | None = None, speed: float | None = None,
               who: str = "the impact probe") -> tuple[float, float]:
    """(D, U): the given values, else the drop body's diameter and speed (the last circle or
    sphere of the phase: twice its radius, the norm of its velocity)."""
    drops = [b for b in case.bodies if b.phase == phase and b.shape in ("circle", "sphere")]
    body = drops[-1] if drops else None
    D = diameter or (2.0 * body.radius if body is not None else None)
    U = speed
    if U is None and body is not None and body.velocity is not None:
        try:
            U = float(np.linalg.norm([float(v) for v in body.velocity]))
        except (TypeError, ValueError):  # an expression: the probe needs the number
            U = None
    if not D or not U:
        raise ValueError(f"{who}: no circle or sphere body of phase {phase!r} with a numeric velocity "
                         f"gives D and U; set {who}.diameter and .speed")
    return float(D), float(U)


class ImpactSpreading(Physics):
    name = "impact_spreading"
    stage = "analysis"
    section = "analysis"
    summary = "spreading factor and height of a drop hitting a wall"
    Config = ImpactSpreadingConfig
    phase_config = ("phase",)
    optional = ("contact_angle_deg",)
    axisymmetric = True  # beta = 2 r_max / D; the apex on the axis

    def setup(self, sim):
        self.k = self.phase_index(sim, self.config.phase)
        c = self.config
        self.axi = bool(getattr(getattr(sim, "scene", None), "axisymmetric", False))
        self.solid = sim.particles["x"].shape[1] == 3  # a 3D run: the spread read as a disc about the centre of mass
        self.round = self.axi or self.solid  # the geometry the correlations are for
        self.D, self.U = drop_scale(sim.case, c.phase, c.diameter, c.speed, who="analysis.impact_spreading")
        self.t, self.beta, self.contact, self.height, self.detached = [], [], [], [], []
        self.calls = 0
        self._sample(sim)

    def _sample(self, sim):
        P, c = sim.particles, self.config
        drop = (P["phase"] == self.k) & (P["mobile"] == 1)
        nb = sim.nbrs
        body = pieces(nb.offsets, nb.idx, nb.r, drop, P["m"], c.link * sim.dx).main()
        self.detached.append(int(drop.sum() - body.size))
        x = P["x"][body]
        m = P["m"][body]
        y = x[:, -1] - c.wall_y
        self.t.append(sim.t)
        if self.solid:
            lateral = x[:, :2] - (np.average(x[:, :2], axis=0, weights=m) if len(m) else 0.0)
            self.beta.append(self._disc(lateral, sim.dx))
            self.contact.append(self._disc(lateral[y < 1.5 * sim.dx], sim.dx))
            centre = np.hypot(lateral[:, 0], lateral[:, 1]) < 2.0 * sim.dx
        else:
            self.beta.append(self._width(x[:, 0], sim.dx))
            self.contact.append(self._width(x[y < 1.5 * sim.dx, 0], sim.dx))
            xc = 0.0 if self.axi else (float(np.average(x[:, 0], weights=m)) if len(m) else 0.0)
            centre = np.abs(x[:, 0] - xc) < 2.0 * sim.dx
        apex = float(y[centre].max()) if centre.any() else -0.5 * sim.dx
        self.height.append((apex + 0.5 * sim.dx) / self.D)

    def _width(self, xs: np.ndarray, dx: float) -> float:
        """Width of a set of particles over D: x_max - x_min + dx, or 2 (r_max + dx/2) in (r, z)."""
        if xs.size == 0:
            return 0.0
        if self.axi:
            return 2.0 * (float(np.max(xs)) + 0.5 * dx) / self.D
        return (float(np.ptp(xs)) + dx) / self.D

    def _disc(self, lateral: np.ndarray, dx: float, sectors: int = 8) -> float:
        """Diameter over D of a spread disc in 3D: 2 (mean over the sectors of r_max + dx/2);
        an empty sector counts as r = 0 (a film that has not reached round yet reads small)."""
        if lateral.shape[0] == 0:
            return 0.0
        r = np.hypot(lateral[:, 0], lateral[:, 1])
        sector = np.floor((np.arctan2(lateral[:, 1], lateral[:, 0]) + np.pi) / (2.0 * np.pi) * sectors)
        sector = np.clip(sector.astype(np.int64), 0, sectors - 1)
        r_max = np.zeros(sectors)
        np.maximum.at(r_max, sector, r)
        return 2.0 * (float(r_max.mean()) + 0.5 * dx) / self.D

    def after_step(self, sim):
        self.calls += 1
        if self.calls % self.config.every == 0:
            self._sample(sim)

    def diagnostics(self, sim):
        self._sample(sim)
        c = self.config
        props = sim.scene.phases[c.phase]
        rho, sigma, mu = props["rho0"], props.get("sigma") or float("nan"), props.get("mu") or float("nan")
        D, U = self.D, self.U
        we, re = rho * U ** 2 * D / sigma, rho * U * D / mu
        theta = math.radians(sim.shared.get("contact_angle_deg") or 90.0)
        pf = math.sqrt((we + 12.0) / (3.0 * (1.0 - math.cos(theta)) + 4.0 * we / math.sqrt(re)))
        i = int(np.argmax(self.beta))
        nan = float("nan")
        out = {}
        if self.round:  # the correlations are for axisymmetric drops: errors against them
            clanet = 0.9 * we ** 0.25  # Clanet et al. (2004), low-viscosity drops (We Re^-4/5 < 1)
            out["beta_max_clanet"] = {"value": self.beta[i], "reference": clanet,
                                      "error": abs(self.beta[i] - clanet) / clanet, "tolerance": 0.1}
            out["impact_parameter_P"] = {"value": we * re ** -0.8, "reference": 1.0, "error": nan,
                                         "tolerance": nan}
        error_pf = abs(self.beta[i] - pf) / pf if self.round else nan
        return out | {"beta_max": {"value": self.beta[i], "reference": pf, "error": error_pf,
                                   "tolerance": 0.1 if self.round else nan},
                "t_beta_max": {"value": self.t[i] * U / D, "reference": nan, "error": nan,
                               "tolerance": nan},
                "contact_beta_max": {"value": max(self.contact), "reference": nan, "error": nan,
                                     "tolerance": nan},
                "final_height": {"value": self.height[-1], "reference": nan, "error": nan, "tolerance": nan},
                "weber": {"value": we, "reference": nan, "error": nan, "tolerance": nan},
                "reynolds": {"value": re, "reference": nan, "error": nan, "tolerance": nan},
                "impact_speed": {"value": U, "reference": nan, "error": nan, "tolerance": nan},
                "drop_diameter": {"value": D, "reference": nan, "error": nan, "tolerance": nan},
                "detached_particles": {"value": self.detached[-1], "reference": 0, "error": nan,
                                       "tolerance": nan},
                "detached_particles_max": {"value": max(self.detached), "reference": 0, "error": nan,
                                           "tolerance": nan}}

    def series_axes(self, sim):
        return SeriesAxes(self.D / self.U, "t U/D [-]",
                          units={"spreading_factor": "-", "wetted_width": "-", "height": "D"},
                          labels={"spreading_factor": "spreading factor β", "wetted_width": "wetted width / D",
                                  "height": "apex height"})

    def series(self):
        return {"t": np.array(self.t), "spreading_factor": np.array(self.beta),
                "wetted_width": np.array(self.contact), "height": np.array(self.height)}


@hookimpl
def sphkit_physics():
    return [ImpactSpreading]
