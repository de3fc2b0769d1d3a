"""What a drop does when it hits a wall: one of the seed's six outcomes, with the numbers.

The liquid is split into connected pieces (`liquid_clusters`: pairs closer than `link` dx).
Every `every` steps the probe records, for the main piece (the heaviest) and the rest:

    main_fraction      mass of the main piece / mass of all the liquid
    fragments          pieces other than the main one with >= `min_fragment` particles
    fragment_fraction  their mass / all the liquid; stray_fraction: smaller pieces' mass
    contact            main-piece particles whose centre is within `contact_distance` dx of the
                       wall surface (a wetting liquid sits at dx/2), and their extent (the
                       wetted width, / D)
    gap                mean height of the main piece's `gap_particles` lowest particles above
                       the wall, minus dx/2, / dx (0: sitting on the wall; the film thickness
                       that particles resolve, in spacings)
    com_velocity       the main piece's centre-of-mass velocity normal to the wall, / U
    evaporated         liquid mass lost since the start / initial liquid mass
    wall_heat          heat flow from the walls into the fluid [W per unit depth in 2D]: what
                       the heat plugin conducts plus what crosses a film model's vapour films
                       (nan without heat conduction from a wall)
    film_thinnest      the film model's thinnest vapour film now, / dx (nan: no film model or
                       no liquid on a film)
    rho_p99, rho_max   the main piece's 99th percentile and largest |rho/rho_0 - 1| (rho_0 the
                       liquid's median density at the start); below_zero: its share of particles
                       below zero absolute pressure. Sampled every `every` steps, these catch the
                       impact's compression, which lasts about D/c_l (0.05 us at 50 m/s), where
                       20 snapshots a run do not; a detached particle's density is not the
                       liquid's compression and is left out

    domain_margin      the liquid's closest approach to the domain's top and sides, / D (reported)

and at the end decides, from the record (thresholds in the config, defaults stated there):

    not impacted   the main piece never came within `impact_gap` dx of the wall, nor was its
                   fall stopped (its normal velocity from toward the wall to zero or away)
                   within `stop_gap` dx of it (a drop held off by its vapour film, or by the
                   kernel's reach of the wall, can rebound without coming within `impact_gap`)
    family         'contact' if at some sample >= `contact_particles` main-piece particles
                   touched the wall after impact, else 'film' (held off by a vapour layer);
                   where a film model runs (physics.film_boiling), a particle touches when
                   the model says its film collapsed: a sub-grid film is thinner than dx, so
                   particle heights cannot tell it
    breakup        main_fraction < `breakup_main` at the end: '<family>-breakup'
    splash         at least one fragment at the end: '<family>-splash'
    rebound        the main piece has left the wall (gap > `lift_gap`) and moves away from it
    deposition     otherwise

A single particle never decides an outcome: strays (pieces under `min_fragment` particles)
are reported but neither splash the drop nor keep it on the wall (`contact_particles`).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from pydantic import Field as F

from sphkit.api import Physics, PluginConfig, SeriesAxes, hookimpl

from .impact_spreading import drop_scale
from .liquid_clusters import Pieces, pieces

OUTCOMES = ("deposition", "contact-splash", "contact-breakup", "rebound", "film-splash", "film-breakup")


class ImpactOutcomeConfig(PluginConfig):
    phase: str = F(description="the drop's phase")
    wall_y: float = F(0.0, description="height of the wall surface [m] (the wall below the drop)")
    every: int = F(20, ge=1, description="sample every this many steps")
    link: float = F(1.5, gt=0.0, le=2.0, description="pairs closer than this many dx join a piece")
    min_fragment: int = F(3, ge=1, description="particles a detached piece needs to count as a fragment")
    contact_distance: float = F(0.75, gt=0.0, description="a particle centre this many dx above the wall "
                                                         "touches it (a wetting liquid sits at 0.5)")
    contact_particles: int = F(3, ge=1, description="main-piece particles touching the wall that make "
                                                    "the impact a contact (not film) impact")
    gap_particles: int = F(3, ge=1, description="the main piece's lowest particles averaged into the gap")
    impact_gap: float = F(1.5, gt=0.0, description="the drop has hit the wall once its gap was below "
                                                   "this many dx")
    stop_gap: float = F(4.0, gt=0.0, description="a main piece whose fall stopped with a gap below this "
                                                 "many dx has hit the wall (held off by a film or the "
                                                 "kernel's reach, about 2h)")
    lift_gap: float = F(1.0, gt=0.0, description="a main piece with a gap above this many dx has left "
                                                 "the wall")
    breakup_main: float = F(0.5, gt=0.0, lt=1.0, description="below this mass fraction in the main piece "
                                                             "the drop broke up")


@dataclass(frozen=True)
class ImpactState:
    """One sample of the liquid, in units of D, U and dx as the docstring states."""

    t: float
    main_fraction: float
    fragments: int
    fragment_fraction: float
    stray_fraction: float
    contact: int
    wetted_width: float
    gap: float
    com_velocity: float
    evaporated: float
    film_contact: int = -1  # liquid particles whose vapour film collapsed (-1: no film model)
    wall_heat: float = float("nan")
    film_thinnest: float = float("nan")
    rho_p99: float = float("nan")
    rho_max: float = float("nan")
    below_zero: float = float("nan")


def measure(t: float, x: np.ndarray, u: np.ndarray, m: np.ndarray, parts: Pieces, m0: float,
            c: ImpactOutcomeConfig, dx: float, D: float, U: float, film_contact: int = -1,
            wall_heat: float = float("nan"), film_thinnest: float = float("nan"),
            rho: np.ndarray | None = None, p: np.ndarray | None = None, rho0: float = float("nan")) -> ImpactState:
    """The sample at time t of the liquid split into `parts` (x, u, m of the whole store);
    film_contact: what a film model says touches the wall (-1: none runs); wall_heat [W/m] and
    film_thinnest [m] as the heat and film plugins report them (nan: not running); rho and p
    (whole store) with the liquid's starting density rho0 give the main piece's compression."""
    total = parts.total
    main = parts.main()
    sizes = np.array([p.size for p in parts.members[1:]], dtype=np.int64)
    frag = sizes >= c.min_fragment
    rest = parts.masses[1:]
    height = x[main, 1] - c.wall_y
    low = np.sort(height)[:c.gap_particles]
    touching = main[height < c.contact_distance * dx]
    wetted = (float(np.ptp(x[touching, 0])) + dx) / D if touching.size else 0.0
    mm = m[main]
    nan = float("nan")
    dev = np.abs(rho[main] / rho0 - 1.0) if rho is not None and main.size else None
    return ImpactState(
        t=t, main_fraction=float(mm.sum() / total) if total else 0.0,
        fragments=int(frag.sum()), fragment_fraction=float(rest[frag].sum() / total) if total else 0.0,
        stray_fraction=float(rest[~frag].sum() / total) if total else 0.0,
        contact=int(touching.size), wetted_width=wetted,
        gap=float(low.mean() - 0.5 * dx) / dx if low.size else float("nan"),
        com_velocity=float(np.dot(u[main, 1], mm) / mm.sum()) / U if main.size else 0.0,
        evaporated=float(1.0 - total / m0) if m0 else 0.0, film_contact=film_contact,
        wall_heat=wall_heat, film_thinnest=film_thinnest / dx,
        rho_p99=float(np.percentile(dev, 99)) if dev is not None else nan,
        rho_max=float(dev.max()) if dev is not None else nan,
        below_zero=float(np.mean(p[main] < 0.0)) if dev is not None else nan)


def fall_stopped(v: np.ndarray, gaps: np.ndarray, stop_gap: float) -> np.ndarray:
    """Per sample (normal velocities v, gaps in dx): the main piece moved toward the wall at some
    earlier sample, moves toward it no longer now, and its gap is below stop_gap dx."""
    fell = np.maximum.accumulate(v < 0.0)
    return np.concatenate([[False], fell[:-1]]) & (v >= 0.0) & (gaps <= stop_gap)


def classify(history: list[ImpactState], c: ImpactOutcomeConfig) -> tuple[str, dict]:
    """The outcome and the numbers it was decided from (see the module docstring)."""
    gaps = np.array([s.gap for s in history])
    v = np.array([s.com_velocity for s in history])
    hit = np.flatnonzero((gaps <= c.impact_gap) | fall_stopped(v, gaps, c.stop_gap))
    end = history[-1]
    numbers = {"main_fraction": end.main_fraction, "fragments": end.fragments,
               "fragment_fraction": end.fragment_fraction, "stray_fraction": end.stray_fraction,
               "gap_end": end.gap, "gap_min": float(np.nanmin(gaps)), "com_velocity_end": end.com_velocity,
               "evaporated_fraction": end.evaporated}
    if hit.size == 0:
        return "not-impacted", numbers
    after = history[hit[0]:]
    film = any(s.film_contact >= 0 for s in after)
    contact_max = max((s.film_contact if film else s.contact) for s in after)
    family = "contact" if contact_max >= c.contact_particles else "film"
    numbers.update(contact_max=contact_max, t_impact=history[hit[0]].t, family=family,
                   contact_from="film model" if film else "particle heights")
    if end.main_fraction < c.breakup_main:
        return f"{family}-breakup", numbers
    if end.fragments >= 1:
        return f"{family}-splash", numbers
    if end.gap > c.lift_gap and end.com_velocity > 0.0:
        return "rebound", numbers
    return "deposition", numbers


def compression(history: list[ImpactState]) -> dict:
    """The main piece's worst compression over the samples: liquid_rho_p99 (and the time of that
    sample, liquid_t_rho_p99 [s]), liquid_rho_max, liquid_below_zero (reported, no reference)."""
    p99 = np.array([s.rho_p99 for s in history])
    if np.all(np.isnan(p99)):
        return {}
    worst = int(np.nanargmax(p99))
    values = {"liquid_rho_p99": float(p99[worst]), "liquid_t_rho_p99": history[worst].t,
              "liquid_rho_max": float(np.nanmax([s.rho_max for s in history])),
              "liquid_below_zero": float(np.nanmax([s.below_zero for s in history]))}
    nan = float("nan")
    return {k: {"value": v, "reference": None, "error": nan, "tolerance": nan} for k, v in values.items()}


class ImpactOutcome(Physics):
    name = "impact_outcome"
    stage = "analysis"
    section = "analysis"
    summary = "outcome of a drop impact (deposition, splash, breakup, rebound) from the liquid's pieces"
    Config = ImpactOutcomeConfig
    phase_config = ("phase",)
    optional = ("film_collapsed", "wall_heat_flow", "film_heat_flow", "film_thinnest")

    def setup(self, sim):
        c = self.config
        self.k = self.phase_index(sim, c.phase)
        self.D, self.U = drop_scale(sim.case, c.phase)
        P = sim.particles
        liquid = self.liquid(sim)
        self.m0 = float(P["m"][liquid].sum())
        self.rho0 = float(np.median(P["rho"][liquid]))
        self.history: list[ImpactState] = []
        self.margins: list[float] = []
        self.calls = 0
        self._sample(sim)

    def liquid(self, sim) -> np.ndarray:
        P = sim.particles
        return (P["phase"] == self.k) & (P["mobile"] == 1)

    def _sample(self, sim):
        P, nb, c = sim.particles, sim.nbrs, self.config
        liquid = self.liquid(sim)
        parts = pieces(nb.offsets, nb.idx, nb.r, liquid, P["m"], c.link * sim.dx)
        if parts.members:
            shared = sim.shared
            film = int(shared.get("film_collapsed", -1))
            heat = shared.get("wall_heat_flow", float("nan")) + shared.get("film_heat_flow", 0.0)
            self.history.append(measure(sim.t, P["x"], P["u"], P["m"], parts, self.m0, c, sim.dx,
                                        self.D, self.U, film, heat,
                                        shared.get("film_thinnest", float("nan")), P["rho"], P["p"], self.rho0))
            self.margins.append(self.domain_margin(sim, P["x"][liquid]))

    def domain_margin(self, sim, x: np.ndarray) -> float:
        """The liquid's closest approach, in D, to the top of the domain and to the sides (the
        periodic edges, across which a splash would meet its image): a scene too small for its
        rebound or splash shows it here."""
        lo, hi = sim.case.domain.lo, sim.case.domain.hi
        top = (hi[1] - float(x[:, 1].max())) / self.D
        side = min(float(x[:, 0].min()) - lo[0], hi[0] - float(x[:, 0].max())) / self.D
        return min(top, side)

    def after_step(self, sim):
        self.calls += 1
        if self.calls % self.config.every == 0:
            self._sample(sim)

    def diagnostics(self, sim):
        self._sample(sim)
        if not self.history:
            return {}
        outcome, numbers = classify(self.history, self.config)
        nan = float("nan")
        out = {"outcome": {"value": outcome, "reference": None, "error": nan, "tolerance": nan}}
        numbers["domain_margin"] = min(self.margins)
        for key, value in numbers.items():
            out[f"outcome_{key}"] = {"value": value, "reference": None, "error": nan, "tolerance": nan}
        out.update(compression(self.history))
        return out

    def series_axes(self, sim):
        fraction, count = "-", "particles"
        return SeriesAxes(self.D / self.U, "t U/D [-]", units={
            "main_fraction": fraction, "fragment_fraction": fraction, "stray_fraction": fraction,
            "evaporated": fraction, "fragments": "pieces", "contact": count, "film_contact": count,
            "wetted_width": "D", "gap": "dx", "film_thinnest": "dx", "com_velocity": "U",
            "wall_heat": "W/m" if sim.dim == 2 else "W", "rho_p99": "|ρ/ρ₀−1|", "rho_max": "|ρ/ρ₀−1|",
            "below_zero": fraction},
            labels={"main_fraction": "main piece", "fragment_fraction": "fragments",
                    "stray_fraction": "strays", "evaporated": "evaporated", "contact": "touching the wall",
                    "film_contact": "film collapsed", "gap": "gap under the main piece",
                    "film_thinnest": "thinnest vapour film", "wetted_width": "wetted width",
                    "com_velocity": "normal velocity", "wall_heat": "wall heat flow",
                    "fragments": "fragments", "rho_p99": "main piece, p99",
                    "rho_max": "main piece, max", "below_zero": "below zero pressure"})

    def series(self):
        rows = [asdict(s) for s in self.history]
        return {key: np.array([r[key] for r in rows], dtype=float) for key in rows[0]} if rows else {}


@hookimpl
def sphkit_physics():
    return [ImpactOutcome]
