"""Case files: YAML validated by a pydantic schema that grows with the installed plugins.

The core owns the geometry, resolution, bodies, time and output sections; every physics
plugin owns its section ``physics.<name>`` (or ``analysis.<name>``) through its Config model,
and may declare per-phase properties (``phases.<phase>.<property>``).
"""
from __future__ import annotations

import difflib

import copy
import json
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import (BaseModel, ConfigDict, Field, FiniteFloat, PositiveFloat, PrivateAttr, ValidationError,
                      create_model, field_validator, model_validator)

from .materials import MaterialError, MaterialsSection, phase_properties_from, resolve_materials
from .plugins import Offer, discover, material_backends

Scalar = float | str  # a number or an expression in x, y, z and the case parameters


class CaseError(Exception):
    """A case file that cannot be run; the message names the field and the fix."""


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Domain(Strict):
    lo: list[FiniteFloat] = Field(description="lower corner of the fluid domain [m]")
    hi: list[FiniteFloat] = Field(description="upper corner of the fluid domain [m]")
    periodic: list[bool] | None = Field(None, description="periodic axes; default none")

    @model_validator(mode="after")
    def _check(self):
        if len(self.lo) != len(self.hi):
            raise ValueError("lo and hi must have the same length")
        if any(h <= l for l, h in zip(self.lo, self.hi)):
            raise ValueError(f"hi must exceed lo on every axis (lo={self.lo}, hi={self.hi})")
        if self.periodic is not None and len(self.periodic) != len(self.lo):
            raise ValueError("periodic needs one entry per axis")
        return self


class Resolution(Strict):
    dx: PositiveFloat | None = Field(None, description="particle spacing [m]")
    nx: int | None = Field(None, ge=4, le=100000,
                           description="particles across the domain's first axis (sets dx)")
    h_over_dx: float = Field(1.3, ge=1.0, le=3.0, description="smoothing length h / dx")
    kernel: Literal["hyperbolic", "cubic_spline", "wendland_c2"] = "wendland_c2"
    max_particles: int = Field(5_000_000, ge=1, description="refuse a case whose bodies would place more "
                                                               "particles (a guard against a mistyped dx or nx)")
    neighbor_skin: float = Field(0.2, ge=0.0, le=1.0,
                                 description="Verlet skin / h: pairs are reused until a particle moves half of it (0: search every evaluation)")

    @model_validator(mode="after")
    def _one_of(self):
        if (self.dx is None) == (self.nx is None):
            raise ValueError("give exactly one of dx (spacing in m) or nx (particles across)")
        return self


class TimeControl(Strict):
    t_end: PositiveFloat = Field(description="simulated end time [s]")
    dt: Literal["auto"] | PositiveFloat = Field("auto", description="fixed step [s] or auto")
    dt_max: PositiveFloat | None = Field(None, description="upper bound on an auto step [s]")
    cfl: float = Field(1.0, gt=0.0, le=2.0, description="multiplier on every plugin dt limit")
    max_steps: int | None = Field(None, ge=1, description="stop after this many steps")
    settle_steps: int = Field(0, ge=0, le=1_000_000,
                              description="steps run from rest before t = 0 (velocities damped after each step, "
                                          "no probes) so that a drop cut from a lattice starts settled; then "
                                          "the bodies' values are evaluated at the settled positions "
                                          "(sphkit.settle). 0: start from the lattice")
    settle_damping: float = Field(0.02, gt=0.0, le=1.0,
                                  description="share of every velocity removed after each settling step: about "
                                              "2 omega dt damps a mode of angular frequency omega critically "
                                              "(1: velocities zeroed, which settles the slow modes, a drop's "
                                              "breathing under its Laplace pressure, far too slowly)")
    min_dt_ratio: float = Field(1e-4, gt=0.0, lt=1.0,
                                description="stop as unstable if dt falls below this fraction of the first dt")
    progress_s: float = Field(2.0, gt=0.0, description="seconds between progress lines")


class Output(Strict):
    snapshots: int = Field(10, ge=1, le=100000, description="snapshots written over the run")
    fields: list[str] | None = Field(None, description="fields to write; default all")
    pictures: int = Field(3, ge=0, le=1000, description="PNG snapshots over the run")
    color_by: str = Field("phase", description="field that colours the pictures (or 'speed')")
    view: list[list[float]] | None = Field(
        None, description="region the pictures frame, [[x_lo, y_lo], [x_hi, y_hi]] in m (axisymmetric: r may be "
                          "negative, the mirrored side); default: every particle")
    checkpoint_every: int | None = Field(1000, ge=1, description="steps between checkpoints (DIR/checkpoint.pkl, "
                                                                 "for sphkit run --resume DIR); null: none")
    checkpoint_every_s: float | None = Field(None, gt=0, description="also a checkpoint when this many wall-clock "
                                                                      "seconds passed since the last")

    @field_validator("view")
    @classmethod
    def _view(cls, v):
        if v is not None and (len(v) != 2 or any(len(c) != 2 for c in v) or v[1][0] <= v[0][0] or v[1][1] <= v[0][1]):
            raise ValueError(f"give [[x_lo, y_lo], [x_hi, y_hi]] with hi above lo (got {v}); "
                             "e.g. view: [[-1e-4, 0], [1e-4, 1e-4]]")
        return v


class Body(Strict):
    name: str | None = None
    shape: Literal["box", "circle", "sphere", "container"]
    role: Literal["fluid", "wall"] = "fluid"
    phase: str | None = Field(None, description="phase name from `phases`; walls default to the first phase")
    lo: list[float] | None = None
    hi: list[float] | None = None
    center: list[float] | None = None
    radius: PositiveFloat | None = None
    layers: int = Field(3, ge=1, le=10, description="wall particle layers (container)")
    open_sides: list[Literal["left", "right", "bottom", "top", "front", "back"]] = []
    where: str | None = Field(None, description="condition in x, y, z and the parameters that restricts the "
                                                "shape, e.g. 'y > 0.5 + 0.025*cos(8*pi*x)'")
    velocity: list[Scalar] | None = None
    pressure: Scalar | None = None
    temperature: Scalar | None = None
    fields: dict[str, Scalar] = Field(default_factory=dict,
                                      description="initial values of other fields by name")

    @model_validator(mode="after")
    def _shape_params(self):
        if self.shape in ("box", "container") and (self.lo is None or self.hi is None):
            raise ValueError(f"shape {self.shape!r} needs lo and hi")
        if self.shape in ("circle", "sphere") and (self.center is None or self.radius is None):
            raise ValueError(f"shape {self.shape!r} needs center and radius")
        if self.shape == "container" and self.role != "wall":
            raise ValueError("shape 'container' is a wall: set role: wall")
        return self


def _phase_model(offers: dict[str, Offer]) -> type[BaseModel]:
    """The phases.<name> model: rho0 plus every property that an installed plugin declares."""
    specs: dict[str, tuple] = {}  # a property several plugins declare: the first spec, all users
    for offer in offers.values():
        for prop, spec in offer.cls.phase_properties.items():
            first, users = specs.get(prop, (spec, []))
            specs[prop] = (first, users + [offer.cls.name])
    extra: dict[str, Any] = {
        prop: (float | None, Field(spec.default, ge=spec.ge, le=spec.le,
                                   description=f"{spec.doc} (used by {', '.join(users)})"))
        for prop, (spec, users) in specs.items()}
    return create_model("Phase", __base__=Strict,
                        rho0=(PositiveFloat, Field(description="reference density [kg/m^3]")),
                        **extra)


def _sections_model(offers: dict[str, Offer], section: str) -> type[BaseModel]:
    fields = {name: (o.cls.Config | None, None) for name, o in offers.items()
              if o.cls.section == section}
    return create_model(section.capitalize(), __base__=Strict, **fields)


class CaseBase(Strict):
    """The core sections of a case; phases, physics and analysis are added per installation."""

    name: str = Field(description="short case name, used in outputs")
    description: str = ""
    dimension: Literal[1, 2, 3, "axisymmetric"] = Field(
        description="1, 2, 3, or axisymmetric: (r, z) in the first two coordinates, the axis at r = 0 "
                    "(docs/axisymmetric.md)")
    parameters: dict[str, float] = Field(default_factory=dict,
                                         description="names usable in expressions")
    domain: Domain
    resolution: Resolution
    gravity: list[float] | None = Field(None, description="body acceleration [m/s^2]")
    bodies: list[Body] = Field(min_length=1)
    materials: MaterialsSection | None = Field(
        None, description="fluids of the phases and the backends that supply them")
    plugins: list[str] = Field(default_factory=list,
                               description="extra plugin modules or .py files")
    time: TimeControl
    output: Output = Field(default_factory=Output)
    _materials: dict = PrivateAttr(default_factory=dict)

    @property
    def resolved_materials(self) -> dict:
        """Phase name -> sphkit.materials.Material, as the backends resolved them."""
        return self._materials

    @property
    def axisymmetric(self) -> bool:
        """(r, z) with the axis at r = 0: 2D kernels and pair lists, ring masses (sphkit.axisymmetric)."""
        return self.dimension == "axisymmetric"

    @property
    def ndim(self) -> int:
        """Number of coordinates: 2 for an axisymmetric case."""
        return 2 if self.dimension == "axisymmetric" else int(self.dimension)

    @model_validator(mode="after")
    def _consistent(self):
        d = self.ndim
        if self.axisymmetric:
            self._check_axis()
        if len(self.domain.lo) != d:
            raise ValueError(f"domain.lo has {len(self.domain.lo)} entries; dimension is {d}")
        if self.gravity is not None and len(self.gravity) != d:
            raise ValueError(f"gravity has {len(self.gravity)} entries; dimension is {d}")
        phases = self.phases  # type: ignore[attr-defined]
        if not phases:
            raise ValueError("phases: define at least one phase")
        for i, b in enumerate(self.bodies):
            for key in ("lo", "hi", "center", "velocity"):
                v = getattr(b, key)
                if v is not None and len(v) != d:
                    raise ValueError(f"bodies.{i}.{key} has {len(v)} entries; dimension is {d}")
            if b.phase is not None and b.phase not in phases:
                raise ValueError(f"bodies.{i}.phase {b.phase!r} is not in phases ({', '.join(phases)})")
            if b.role == "fluid" and b.phase is None:
                raise ValueError(f"bodies.{i}: a fluid body needs a phase (one of {', '.join(phases)})")
            if self.axisymmetric:
                if b.shape == "sphere" and b.center[0] != 0.0:
                    raise ValueError(f"bodies.{i}.center: an axisymmetric sphere is centred on the axis "
                                     f"(r = center[0] = 0; got {b.center[0]}); a circle off the axis is a torus")
            elif (b.shape == "circle" and d != 2) or (b.shape == "sphere" and d != 3):
                raise ValueError(f"bodies.{i}: shape {b.shape} does not fit dimension {d}")
        return self

    def _check_axis(self) -> None:
        """The axis r = 0 is the domain's lower r bound, and r is not periodic."""
        if len(self.domain.lo) != 2:
            raise ValueError(f"domain.lo has {len(self.domain.lo)} entries; an axisymmetric case has two (r, z)")
        if self.domain.lo[0] != 0.0:
            raise ValueError(f"domain.lo.0: dimension axisymmetric puts the axis at r = 0, so the domain's "
                             f"lower r bound must be 0 (got {self.domain.lo[0]})")
        if self.domain.periodic and self.domain.periodic[0]:
            raise ValueError("domain.periodic.0: r cannot be periodic in an axisymmetric case")

    @property
    def dx(self) -> float:
        r = self.resolution
        return r.dx if r.dx is not None else (self.domain.hi[0] - self.domain.lo[0]) / r.nx

    @property
    def h(self) -> float:
        return self.resolution.h_over_dx * self.dx


def case_model(offers: dict[str, Offer]) -> type[BaseModel]:
    """The pydantic model of a whole case for the given installed physics."""
    phase = _phase_model(offers)
    physics = _sections_model(offers, "physics")
    analysis = _sections_model(offers, "analysis")
    return create_model(
        "Case", __base__=CaseBase,
        phases=(dict[str, phase], Field(description="phases by name with their properties")),
        physics=(physics, Field(default_factory=physics, description="physics sections by plugin")),
        analysis=(analysis, Field(default_factory=analysis, description="validation probes by plugin")),
    )


# --- loading -------------------------------------------------------------------------------

def parse_override(text: str) -> tuple[list[str], Any]:
    """'a.b.0.c=value' -> (['a', 'b', '0', 'c'], value parsed as YAML)."""
    if "=" not in text:
        raise CaseError(f"--set {text!r}: expected KEY=VALUE, e.g. resolution.nx=50")
    key, value = text.split("=", 1)
    try:
        return key.strip().split("."), yaml.safe_load(value)
    except yaml.YAMLError as exc:
        first = str(exc).splitlines()[0]
        raise CaseError(f"--set {text!r}: the value is not valid YAML ({first})") from None


def apply_override(raw: dict, path: list[str], value: Any) -> None:
    """Set a dotted path in the raw case mapping (list indices allowed)."""
    node: Any = raw
    for i, part in enumerate(path[:-1]):
        if isinstance(node, list):
            node = node[int(part)]
            continue
        nxt = path[i + 1]
        if part not in node or node[part] is None:
            node[part] = [] if nxt.isdigit() else {}
        node = node[part]
    last = path[-1]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


def _field_names_at(model, path: list) -> list[str]:
    """Field names of the sub-model at a validation error's location (best effort)."""
    import typing
    ann = model
    for part in path + [None]:
        for _ in range(4):  # unwrap Optional / list / dict / Union down to a model
            if isinstance(ann, type) and issubclass(ann, BaseModel):
                break
            args = [a for a in typing.get_args(ann) if a is not type(None)]
            if not args:
                return []
            models = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
            ann = models[0] if models else args[-1]
        if not (isinstance(ann, type) and issubclass(ann, BaseModel)):
            return []
        if part is None:
            return list(ann.model_fields)
        if isinstance(part, str) and part in ann.model_fields:
            ann = ann.model_fields[part].annotation
        elif not isinstance(part, int):
            return []
    return []


def format_errors(err: ValidationError, model: type[BaseModel] | None = None) -> str:
    """One line per problem: the dotted field, what is wrong, and what is allowed."""
    lines = []
    for e in err.errors():
        loc = ".".join(str(p) for p in e["loc"])
        msg = e["msg"]
        if e["type"] == "extra_forbidden":
            msg = "unknown field (check the spelling; `sphkit schema` lists the allowed ones)"
            known = _field_names_at(model, list(e["loc"][:-1])) if model is not None else []
            guess = difflib.get_close_matches(str(e["loc"][-1]), known, 1)
            if guess:
                msg = f"unknown field; did you mean {'.'.join([*map(str, e['loc'][:-1]), guess[0]])!r}?"
        ctx = e.get("ctx") or {}
        allowed = ""
        for k in ("ge", "gt", "le", "lt"):
            if k in ctx:
                allowed += f" {k} {ctx[k]}"
        inp = e.get("input")
        shown = "" if isinstance(inp, dict) else f" (got {inp!r})"
        lines.append(f"  {loc}: {msg}{shown}" + (f"; allowed:{allowed}" if allowed and "allowed" not in msg else ""))
    return "invalid case:\n" + "\n".join(lines)


def read_mapping(path: Path, what: str, shape: str, error: type[Exception] | None = None) -> dict:
    """A YAML file that must hold a mapping (a case or a sweep file), or `error` saying why not."""
    error = error or CaseError
    if not path.exists():
        raise error(f"{what} file {str(path)!r} does not exist")
    try:
        raw = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise error(f"{path}: not valid YAML: {exc}") from None
    if not isinstance(raw, dict):
        raise error(f"{path}: a {what} file is a mapping {shape}")
    return raw


def load_raw(path: str | Path, overrides: list[str] = ()) -> dict:
    path = Path(path)
    raw = read_mapping(path, "case", "of sections")
    for text in overrides:
        keys, value = parse_override(text)
        try:
            apply_override(raw, keys, value)
        except (KeyError, IndexError, ValueError, TypeError) as exc:
            raise CaseError(f"--set {text!r}: no such place in the case ({exc})") from exc
    return raw


def load_case(path: str | Path, overrides: list[str] = ()):
    """Read, override and validate a case; returns (case, offers, plugin manager)."""
    raw = load_raw(path, overrides)
    return validate_case(raw, base_dir=Path(path).parent)


#: sections of a case that are mappings, and the one that is a list
MAPPINGS = ("domain", "resolution", "phases", "materials", "physics", "analysis", "time", "output", "parameters")


def _check_shape(raw: dict) -> None:
    """Sections of the wrong kind (a number where a mapping belongs) are named before anything
    reads them."""
    for key in MAPPINGS:
        if raw.get(key) is not None and not isinstance(raw[key], dict):
            raise CaseError(f"{key}: expected a mapping (key: value lines), got {type(raw[key]).__name__} "
                            f"{raw[key]!r}")
    for key in ("phases", "physics", "analysis"):
        for name, value in (raw.get(key) or {}).items():
            if value is not None and not isinstance(value, dict):
                raise CaseError(f"{key}.{name}: expected a mapping, got {type(value).__name__} {value!r}")
    if raw.get("bodies") is not None and not isinstance(raw["bodies"], list):
        raise CaseError(f"bodies: expected a list of bodies, got {type(raw['bodies']).__name__}")


def validate_case(raw: dict, base_dir: Path | None = None):
    _check_shape(raw)
    extra = raw.get("plugins") or []
    if not isinstance(extra, list):
        raise CaseError("plugins: must be a list of module names or .py files")
    try:
        pm, offers = discover(extra, base_dir)
    except (ImportError, FileNotFoundError, TypeError, ValueError) as exc:
        raise CaseError(str(exc)) from exc
    raw = copy.deepcopy(raw)
    materials = _apply_materials(raw, offers, pm)
    model = case_model(offers)
    try:
        case = model.model_validate(raw)
    except ValidationError as exc:
        raise CaseError(format_errors(exc, model)) from None
    case._materials = materials
    return case, offers, pm


def _apply_materials(raw: dict, offers: dict[str, Offer], pm) -> dict:
    """Resolve `materials:` through the backends and fill the phases' properties from it.

    Values written in `phases:` win over the material's; the plan reports each source.
    """
    if not raw.get("materials"):
        return {}
    try:
        section = MaterialsSection.model_validate(raw["materials"])
        materials = resolve_materials(section, material_backends(pm))
        wanted = {"rho0"} | {k for o in offers.values() for k in o.cls.phase_properties}
        given = {p: set(v or {}) for p, v in (raw.get("phases") or {}).items() if isinstance(v, dict) or v is None}
        values = phase_properties_from(materials, wanted, given)
    except ValidationError as exc:
        raise CaseError(format_errors(exc).replace("  ", "  materials.", 1)) from None
    except MaterialError as exc:
        raise CaseError(str(exc)) from None
    phases = raw.get("phases") or {}
    raw["phases"] = phases
    for phase, props in values.items():
        entry = phases.get(phase) or {}
        phases[phase] = entry
        for key, value in props.items():
            if key in entry:
                materials[phase].sources[key] = f"case file (phases.{phase}.{key})"
            else:
                entry[key] = value
        _note_case_values(materials[phase], phase, entry)
    return materials


def _note_case_values(mat, phase: str, entry: dict) -> None:
    """Values the case gives where the material had none: the plan names the case as source."""
    for key in [k for k in mat.missing if isinstance(entry.get(k), (int, float))]:
        mat.properties[key] = entry[key]
        mat.sources[key] = f"case file (phases.{phase}.{key})"
        del mat.missing[key]
    if "D_vapour" in entry and mat.state == "gas":
        mat.sources["D_vapour"] = f"case file (phases.{phase}.D_vapour)"


def case_json(case: BaseModel) -> str:
    """The resolved case (defaults filled in) as JSON, stored with every result."""
    return json.dumps(case.model_dump(mode="json"), sort_keys=True)
