"""The public API for writing physics: everything a plugin (first-party or a user's) uses.

A physics is a small class::

    class MyForce(Physics):
        name = "my_force"            # the section of the case file it owns: physics.my_force
        stage = "forces"             # where it runs in the explicit stage order (STAGES)
        Config = MyForceConfig       # pydantic model of its section (subclass PluginConfig)

        @classmethod
        def needed(cls, scene, config):   # -> (bool, reason): model only what a scene needs
            return scene.n_fluid > 0, "the scene has fluid"

        def fields(self, scene):          # per-particle arrays it needs
            return [Field("my_quantity")]

        def rates(self, sim):             # add to sim.particles.rate(...) with a numba loop
            ...

and a module that offers it::

    @hookimpl
    def sphkit_physics():
        return [MyForce]

registered under the entry-point group ``sphkit`` or named in a case's ``plugins:`` list.
Optional stage methods: ``setup``, ``prepare``, ``rates``, ``dt_limit``, ``after_step``,
``diagnostics`` (see :mod:`sphkit.hookspecs`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict

from .hookspecs import hookimpl
from .kernels import CUBIC_SPLINE, HYPERBOLIC, WENDLAND_C2, w_and_f, w_self
from .particles import Field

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
    phase_extent: dict[str, np.ndarray] = field(default_factory=dict)  # bounding box size per fluid phase

    def values(self, name: str) -> np.ndarray | None:
        """Initial values the bodies give for a field, or None if none does."""
        return self.initial.get(name)


class Physics:
    """Base of a physics plugin: class attributes describe it, methods implement stages."""

    name: ClassVar[str] = ""
    stage: ClassVar[str] = "forces"
    section: ClassVar[str] = "physics"  # or "analysis"
    summary: ClassVar[str] = ""
    Config: ClassVar[type[PluginConfig]] = PluginConfig
    phase_properties: ClassVar[dict[str, PhaseProperty]] = {}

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

    def dt_estimate(self, scene: Scene) -> float | None:
        """A time-step estimate before the run (for the plan); None if no limit."""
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
    "w_and_f", "w_self", "HYPERBOLIC", "CUBIC_SPLINE", "WENDLAND_C2",
]
