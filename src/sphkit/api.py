"""The public API for writing physics: everything a plugin (first-party or a user's) uses.

A physics is a small class::

    class MyForce(Physics):
        name = "my_force"            # the section of the case file it owns: physics.my_force
        stage = "forces"             # where it runs in the explicit stage order (STAGES)
        Config = MyForceConfig       # pydantic model of its section (subclass PluginConfig)

        @classmethod
        def needed(cls, scene, config):   # -> (bool, reason): model only what a scene needs
            return scene.n_fluid > 0, "the scene has fluid"

        def pair_terms(self, scene):      # the pair interactions: the core writes the loop
            return [PairTerm("push", relation="fluid-fluid", pair=my_pair, into=("rate:u",))]

and a module that offers it::

    @hookimpl
    def sphkit_physics():
        return [MyForce]

registered under the entry-point group ``sphkit`` or named in a case's ``plugins:`` list.
The contract (what each stage method may do, what a plugin may read) is written on
:class:`Physics` and :class:`SimulationView`; pair terms are described in :mod:`sphkit.terms`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict

from .hookspecs import hookimpl
from .kernels import CUBIC_SPLINE, HYPERBOLIC, WENDLAND_C2, w_and_f, w_self
from .axisymmetric import GHOST as MIRROR  # mobile flag of an axisymmetric run's mirror particles
from .particles import Field
from .terms import PairTerm, RELATIONS

#: The explicit order in which the stages of the active physics run in every hook.
STAGES = (
    "density",        # continuity and equation of state
    "boundary",       # wall values extrapolated from the fluid
    "forces",         # momentum: pressure, viscosity, gravity
    "interface",      # surface tension, wetting
    "heat",
    "species",
    "phase_change",
    "regularize",     # particle shifting
    "topology",       # periodic wrapping, splitting and merging
    "analysis",       # validation probes: no effect on the flow
)


class PluginConfig(BaseModel):
    """Base of every plugin's case-file section."""

    model_config = ConfigDict(extra="forbid")
    enabled: Literal["auto"] | bool = "auto"
    """'auto': active when the scene needs it; true/false force it on or off."""


@dataclass(frozen=True)
class PhaseProperty:
    """A per-phase material property a plugin reads from `phases.<name>` in the case."""

    default: float | None
    doc: str
    ge: float | None = None
    le: float | None = None


@dataclass(frozen=True)
class SeriesAxes:
    """How a probe's time series are drawn (its `series_axes()`): the time axis in a scale of
    the scene's own (t U/D for an impact: `time_scale` D/U seconds per unit, `time_label`) or
    in s, ms or µs (time_scale None), and
    each series' unit; the series that share a unit share a panel, labelled with it."""

    time_scale: float | None = None  # None: the time in s, ms or µs, as it reads best
    time_label: str = "t"
    units: dict[str, str] = field(default_factory=dict)  # series key -> unit ("-": a pure number)
    labels: dict[str, str] = field(default_factory=dict)  # series key -> legend text (default: the key)


@dataclass
class Scene:
    """What a case puts in the domain, before any physics field is allocated."""

    dim: int
    dx: float
    h: float
    kernel: str
    phases: dict[str, dict[str, Any]]
    fluid_phases: list[str]
    n_fluid: int
    n_wall: int
    periodic: tuple[bool, ...]
    gravity: np.ndarray
    max_speed: float
    fluid_extent: np.ndarray  # (dim,) size of the bounding box of the fluid [m]
    initial: dict[str, np.ndarray]  # per-particle values that bodies set ("u", "T", ...)
    sections: set[str]  # "physics.<name>" / "analysis.<name>" present in the case
    t_end: float
    disabled: set[str] = field(default_factory=set)  # those of them with enabled: false
    phase_extent: dict[str, np.ndarray] = field(default_factory=dict)  # bounding box size per fluid phase
    wall_temperatures: np.ndarray = field(default_factory=lambda: np.zeros(0))  # held wall T's [K]
    fall_height: float = 0.0  # along gravity: from the highest fluid to the lowest point of domain or walls [m]
    axisymmetric: bool = False  # (r, z) coordinates, the axis at r = 0 (dim is 2; sphkit.axisymmetric)

    def values(self, name: str) -> np.ndarray | None:
        """Initial values the bodies give for a field, or None if none does."""
        return self.initial.get(name)


class SimulationView(Protocol):
    """What a plugin may use of the simulation it runs in (the rest is the core's).

    Stage rules:

    * ``particles``: fields by name (``P["rho"]``), rates of integrated fields
      (``P.rate("u")``); a plugin reads the fields of the run and writes only the fields it
      declares in ``fields()`` (and the core's ``x``, ``u`` in ``after_step``).
    * ``nbrs``: the pair list (CSR ``offsets``, ``idx``) with geometry ``rij, r, w, f`` at the
      current positions; listed pairs beyond the support carry W = grad W = 0 exactly. In
      ``prepare`` and ``rates`` it is valid for the positions being evaluated; in
      ``after_step`` it has been updated to the end-of-step positions.
    * ``phases``: per-phase constants by name, indexed by the field ``phase``; a plugin adds
      only the constants it declares in ``provides`` (at ``setup``).
    * ``shared``: run-wide values by name; a plugin sets only what it declares in ``provides``
      and reads only what it declares in ``requires`` (checked at ``sphkit check``).
    * ``real_particles()``: a context in which the store holds no mirror particles (an
      axisymmetric run's axis ghosts, ``mobile == 2``), made again from the real ones when it
      ends; a plugin that changes the topology (split, merge) works inside it. A no-op in
      planar runs.
    """

    dim: int
    dx: float
    h: float
    kernel: int
    t: float
    dt: float
    step: int
    max_speed: float
    gravity: np.ndarray
    scene: "Scene"
    particles: Any
    nbrs: Any
    phases: Any
    shared: dict[str, Any]

    def real_particles(self) -> Any: ...


class Physics:
    """Base of a physics plugin: class attributes describe it, methods implement stages.

    Each simulation builds its own instance from (class, config): state kept on ``self``
    belongs to one run. Per-particle state must be a declared field (``fields()``) so that
    reordering, splitting and merging carry it along.

    Stage methods, each optional, called once per simulation step in stage order:

    * ``setup(sim)``: once, after the particles exist: resolve parameters, set initial
      values, put declared ``provides`` into ``sim.phases`` / ``sim.shared``.
    * ``prepare(sim)``: before each rate evaluation, after the generated ``prepare`` passes:
      derived quantities; may overwrite the plugin's own fields.
    * ``rates(sim)``: after the generated ``rates`` passes; only *adds* to rate arrays
      (they were zeroed before the evaluation).
    * ``dt_limit(sim) -> float | None``: the largest stable step this physics allows [s].
    * ``after_step(sim)``: after a complete step, after the generated ``after_step`` passes:
      corrections, topology changes (``sim.resize``).
    * ``diagnostics(sim) -> dict``: at the end: ``{metric: {value, reference, error,
      tolerance}}``.

    Pair interactions are not written as loops: ``pair_terms(scene)`` declares them and
    ``pair_args(sim)`` hands them their parameters; a hand-written numba loop in ``rates``
    remains possible for what does not fit a pair term (the documented exception).
    """

    name: ClassVar[str] = ""
    stage: ClassVar[str] = "forces"
    section: ClassVar[str] = "physics"  # or "analysis"
    summary: ClassVar[str] = ""
    Config: ClassVar[type[PluginConfig]] = PluginConfig
    phase_properties: ClassVar[dict[str, PhaseProperty]] = {}
    #: per-phase constants (sim.phases) or run values (sim.shared) this physics sets at setup
    provides: ClassVar[tuple[str, ...]] = ()
    #: per-phase constants or run values it reads outside its pair terms (checked at plan)
    requires: ClassVar[tuple[str, ...]] = ()
    #: run values (sim.shared) it reads if some active physics provides them
    optional: ClassVar[tuple[str, ...]] = ()
    #: names of its config fields that name a phase (checked against the case at plan time)
    phase_config: ClassVar[tuple[str, ...]] = ()
    #: whether it is written for axisymmetric runs (its hoop terms, ring masses); a physics
    #: without them is refused in an axisymmetric case rather than run with planar equations
    axisymmetric: ClassVar[bool] = False
    #: particle fields it reads outside its pair terms (checked at plan time: a probe must
    #: not find at its first step that the field it measures is not allocated)
    reads: ClassVar[tuple[str, ...]] = ()

    def __init__(self, config: PluginConfig):
        self.config = config

    @classmethod
    def needed(cls, scene: Scene, config: PluginConfig) -> tuple[bool, str]:
        """Whether the scene needs this physics, and why (shown by `sphkit check`).

        The default: active when the case has its section (analyses, numerical options).
        """
        key = f"{cls.section}.{cls.name}"
        if key in scene.sections:
            return True, f"requested in the case ({key})"
        return False, f"not requested (no {key} section)"

    def fields(self, scene: Scene) -> list[Field]:
        """Per-particle arrays this physics reads or writes beyond the core ones."""
        return []

    def pair_terms(self, scene: Scene) -> list[PairTerm]:
        """The pair (and per-particle) terms this physics adds to the generated loops."""
        return []

    def pair_args(self, sim: SimulationView) -> dict[str, Any]:
        """Values of the ``args`` its pair terms take, before every pass (scalars or arrays)."""
        return {}

    def dt_estimate(self, scene: Scene) -> float | None:
        """A time-step estimate before the run (for the plan); None if no limit."""
        return None

    def series_axes(self, sim: SimulationView) -> SeriesAxes | None:
        """A probe with ``series()``: the time scale and the unit of each series for its plot
        (None: time in s, ms or µs and every series in one panel)."""
        return None

    def phase_index(self, sim, name: str, key: str = "phase") -> int:
        """Index of phase `name` in sim.phases, or an error naming this plugin's config field."""
        names = list(sim.phases.names)
        if name not in names:
            raise ValueError(f"{self.section}.{self.name}.{key}: {name!r} is not a phase of the case "
                             f"(phases: {', '.join(names)})")
        return names.index(name)


__all__ = [
    "STAGES", "PluginConfig", "PhaseProperty", "Scene", "Physics", "Field", "hookimpl",
    "PairTerm", "RELATIONS", "SimulationView", "MIRROR", "SeriesAxes",
    "w_and_f", "w_self", "HYPERBOLIC", "CUBIC_SPLINE", "WENDLAND_C2",
]
