"""The plan of a run: which physics are active and why, which fields exist, how big it is."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from pydantic import ValidationError

from .api import STAGES, Physics, PluginConfig, Scene
from .axisymmetric import ALIASES, AXIS_FIELDS
from .kernels import kernel_id
from .loops import build_loops
from .particles import CORE_FIELDS, Field
from .plugins import Offer
from .scene import Layout, build_layout, make_scene
from .terms import BoundTerm, Namespace


@dataclass
class Decision:
    name: str
    section: str
    stage: str
    active: bool
    reason: str
    source: str


@dataclass
class ActivePhysics:
    """An active physics as the plan holds it: class and config; each simulation makes its own
    instance. `declared` is an instance used only to ask for declarations (fields, terms,
    estimates), never run."""

    cls: type[Physics]
    config: PluginConfig
    declared: Physics = field(repr=False, default=None)

    def __post_init__(self):
        if self.declared is None:
            self.declared = self.cls(self.config)

    @property
    def name(self) -> str:
        return self.cls.name

    @property
    def stage(self) -> str:
        return self.cls.stage

    def make(self) -> Physics:
        return self.cls(self.config)


@dataclass
class Plan:
    case: object
    scene: Scene
    layout: Layout
    decisions: list[Decision]
    physics: list[ActivePhysics]  # active, in stage order
    fields: list[Field]  # beyond the core fields
    dt_estimate: float | None
    passes: list[tuple[str, list[str]]] = field(default_factory=list)  # generated loops: label, terms

    @property
    def n_particles(self) -> int:
        return int(self.layout.x.shape[0])

    @property
    def steps_estimate(self) -> int | None:
        if not self.dt_estimate:
            return None
        steps = self.case.time.t_end / self.dt_estimate
        return int(steps) + 1 if math.isfinite(steps) else None

    def physics_named(self, name: str) -> Physics | None:
        """A fresh instance of an active physics (for questions about the plan), or None."""
        return next((p.make() for p in self.physics if p.name == name), None)


def bound_terms(physics: list[Physics], scene: Scene) -> list[BoundTerm]:
    """The pair terms of the given instances, in stage order (the program order of the loops)."""
    out, order = [], 0
    for phys in physics:
        for term in phys.pair_terms(scene):
            out.append(BoundTerm(phys.name, term, order))
            order += 1
    return out


def field_widths(fields: dict[str, Field], dim: int):
    def width(name: str) -> int:
        f = fields[name]
        return 3 if f.components == "dim" else int(f.components)
    return width


def providers(offers: dict[str, Offer], scene: Scene) -> dict[str, list[str]]:
    """Field or constant name -> the installed physics that declare or provide it."""
    out: dict[str, list[str]] = {}
    for name, offer in offers.items():
        try:
            inst = offer.cls(offer.cls.Config())
            names = [f.name for f in inst.fields(scene)] + list(offer.cls.provides)
        except Exception:  # a physics that needs its section filled in: no hint from it
            continue
        for n in names:
            out.setdefault(n, []).append(name)
    return out


def check_contracts(physics: list[Physics], scene: Scene, fields: dict[str, Field],
                    phase_constants: set[str], dim: int, kernel: int, periodic,
                    hints: dict[str, list[str]] | None = None, aliases: dict[str, str] | None = None) -> list:
    """Every name a plugin reads is provided by someone, every field it writes is its own.
    Returns the pass layout (label, terms); raises ValueError naming the plugin otherwise."""
    core = {f.name for f in CORE_FIELDS}
    provided = set(phase_constants)
    for phys in physics:
        provided |= set(phys.provides)
    for phys in physics:
        where = f"{phys.section}.{phys.name}"
        for key in phys.phase_config:
            value = getattr(phys.config, key, None)
            if value is not None and value not in scene.phases:
                raise ValueError(f"{where}.{key}: {value!r} is not a phase of the case "
                                 f"(phases: {', '.join(scene.phases)})")
        for name in phys.reads:
            if name not in fields and name not in core:
                who = sorted(h for h in (hints or {}).get(name, []) if h != phys.name)
                raise ValueError(f"{where} reads the particle field {name!r}, which no active physics "
                                 f"allocates{' (' + ' or '.join(who) + ' would)' if who else ''}; enable it or "
                                 f"remove {where}")
        for name in phys.requires:
            if name not in provided:
                who = sorted(p.name for p in physics if name in p.provides)
                raise ValueError(f"{phys.section}.{phys.name} requires {name!r}, which no active physics "
                                 f"provides{' (' + ', '.join(who) + ')' if who else ''}; "
                                 "enable the physics that provides it or disable this one")
    own = {phys.name: {f.name for f in phys.fields(scene)} | core for phys in physics}
    bound = bound_terms(physics, scene)
    for b in bound:
        for w in b.term.writes:
            if not w.startswith("rate:") and w not in own[b.plugin]:
                raise ValueError(f"physics.{b.plugin}: pair term {b.term.name!r} writes {w!r}, a field "
                                 "it does not declare in fields(); a plugin writes only its own fields")
    ns = Namespace(fields, {n for n, f in fields.items() if f.integrated}, provided, hints or {}, aliases)
    _, layout = build_loops(bound, ns, field_widths(fields, dim), dim, kernel, periodic, compile=False)
    return [(label, [u.bound.label for u in group]) for label, group in layout]


#: names people write for the fields (a hint when the field name is wrong)
_FIELD_ALIASES = {"pressure": "p", "velocity": "u", "density": "rho", "temperature": "T",
                  "position": "x", "mass": "m", "vapour": "Y", "vapor": "Y"}


def check_output_fields(output, fields: dict[str, Field]) -> None:
    """output.color_by and output.fields name fields this run allocates (checked before a
    particle exists: a run must not fail at its first picture)."""
    import difflib
    known = sorted(fields)

    def fail(where: str, name: str, extra: list[str]) -> None:
        guess = _FIELD_ALIASES.get(name.lower()) or next(iter(difflib.get_close_matches(name, known + extra, 1)), None)
        hint = f" (did you mean {guess!r}?)" if guess in known + extra else ""
        raise ValueError(f"{where}: {name!r} is not a field of this run{hint}; choose "
                         f"{', '.join(extra + known)}")

    if output.color_by not in ("phase", "speed") and output.color_by not in fields:
        fail("output.color_by", output.color_by, ["phase", "speed"])
    for name in output.fields or []:
        if name not in fields:
            fail("output.fields", name, [])


def _declared_fields(active: list[ActivePhysics], scene: Scene) -> dict[str, Field]:
    fields: dict[str, Field] = {}
    core = {f.name for f in CORE_FIELDS}
    for phys in (a.declared for a in active):
        for f in phys.fields(scene):
            if f.name not in core or f.integrated:
                fields.setdefault(f.name, f)
                if f.integrated and not fields[f.name].integrated:
                    fields[f.name] = f
    return fields


def make_plan(case, offers: dict[str, Offer]) -> Plan:
    """Decide the active physics from the scene (or the case's explicit enabled flags)."""
    layout = build_layout(case)
    scene = make_scene(case, layout)
    decisions, active = [], []
    for name, offer in sorted(offers.items(), key=lambda kv: (STAGES.index(kv[1].cls.stage), kv[0])):
        cls = offer.cls
        section = getattr(case, cls.section)
        config = getattr(section, name, None)
        given = config is not None
        if not given:
            try:
                config = cls.Config()
            except ValidationError:  # its section has required fields: only on request
                decisions.append(Decision(name, cls.section, cls.stage, False,
                                          f"not requested (no {cls.section}.{name} section)",
                                          offer.source))
                continue
        if config.enabled is False:
            ok, why = False, f"disabled in the case ({cls.section}.{name}.enabled: false)"
        elif config.enabled is True:
            ok, why = True, f"enabled in the case ({cls.section}.{name}.enabled: true)"
        else:
            ok, why = cls.needed(scene, config)
        decisions.append(Decision(name, cls.section, cls.stage, ok, why, offer.source))
        if ok:
            active.append(ActivePhysics(cls, config))
    fields = _declared_fields(active, scene)
    # a physics the scene asked for (auto) that acts on a rate nobody integrates has nothing
    # to act on (surface tension with momentum off): it stays off, and the plan says why
    integrated = {n for n, f in fields.items() if f.integrated} | {f.name for f in CORE_FIELDS if f.integrated}
    for a in list(active):
        targets = {w[5:] for t in a.declared.pair_terms(scene) for w in t.into + t.writes
                   if w.startswith("rate:")}
        missing = sorted(targets - integrated)
        if missing and a.config.enabled == "auto":
            active.remove(a)
            d = next(d for d in decisions if d.name == a.name)
            d.active = False
            d.reason = f"it acts on {', '.join(missing)}, which no active physics integrates"
    fields = _declared_fields(active, scene)
    aliases = None
    if case.axisymmetric:
        check_axisymmetric(active)
        for f in AXIS_FIELDS:
            fields.setdefault(f.name, f)
        aliases = ALIASES
    estimates = [e for e in (p.declared.dt_estimate(scene) for p in active) if e]
    dt = min(estimates) * case.time.cfl if estimates else None
    if case.time.dt != "auto":
        dt = case.time.dt
    elif dt and case.time.dt_max:
        dt = min(dt, case.time.dt_max)
    all_fields = {f.name: f for f in CORE_FIELDS}
    all_fields.update(fields)
    phase_constants = {k for props in scene.phases.values() for k in props}
    periodic = tuple(case.domain.periodic or [False] * case.ndim)
    check_output_fields(case.output, all_fields)
    passes = check_contracts([a.declared for a in active], scene, all_fields, phase_constants,
                             case.ndim, kernel_id(case.resolution.kernel), periodic,
                             providers(offers, scene), aliases)
    return Plan(case, scene, layout, decisions, active, list(fields.values()), dt, passes)


def check_axisymmetric(active: list[ActivePhysics]) -> None:
    """Every active physics must have its axisymmetric form (hoop terms, ring masses); one
    without would run the planar equations of a cylinder, so it is refused by name."""
    missing = [f"{a.cls.section}.{a.cls.name}" for a in active if not a.cls.axisymmetric]
    if missing:
        raise ValueError(f"dimension axisymmetric: {', '.join(missing)} has no axisymmetric form yet "
                         "(docs/axisymmetric.md, what does not work yet); disable it "
                         "(enabled: false) or run the case in 2D or 3D")


def format_plan(plan: Plan) -> str:
    """What `sphkit check` prints."""
    c, s = plan.case, plan.scene
    lines = [f"case {c.name}: {'axisymmetric (r, z)' if c.axisymmetric else f'{c.dimension}D'}, dx = {c.dx:.4g} m, h = {c.h:.4g} m "
             f"({c.resolution.h_over_dx:g} dx, {c.resolution.kernel} kernel)",
             f"particles: {plan.n_particles} ({s.n_fluid} fluid, {s.n_wall} wall); "
             f"fluid phases: {', '.join(s.fluid_phases) or 'none'}"]
    if plan.dt_estimate:
        lines.append(f"time: t_end = {c.time.t_end:g} s, dt ~ {plan.dt_estimate:.3g} s, "
                     f"~{plan.steps_estimate} steps, ~{plan.steps_estimate * plan.n_particles:.3g} particle-steps")
    for phase, mat in c.resolved_materials.items():
        lines.append(f"material {phase}: {mat.fluid} ({mat.state}) via backend {mat.backend}")
        for key, value in mat.properties.items():
            shown = s.phases.get(phase, {}).get(key, value) if key in s.phases.get(phase, {}) else value
            lines.append(f"    {key:<9} = {shown:<12.6g} from {mat.sources.get(key, '?')}")
        if "D_vapour" in mat.sources:
            lines.append(f"    {'D_vapour':<9} = {s.phases[phase].get('D_vapour'):<12.6g} from {mat.sources['D_vapour']}")
        if mat.saturation is not None:
            sat = mat.saturation
            lines.append(f"    saturation: {sat.T0:g}..{sat.T_max:g} K, {sat.p_sat.size} points, from {sat.source}")
    lines.append("physics and analyses (stage order):")
    for d in plan.decisions:
        mark = "ON " if d.active else "off"
        lines.append(f"  [{mark}] {d.section}.{d.name:<18} stage {d.stage:<12} {d.reason}")
    for phys in plan.physics:
        for line in getattr(phys.declared, "plan_notes", lambda scene: [])(s):
            lines.append(f"      {phys.name}: {line}")
    if plan.passes:
        lines.append("generated loops, in the order they run (each one walk over the particles and their pairs):")
        for label, terms in plan.passes:
            lines.append(f"  {label:<13} {', '.join(terms)}")
    integrated = {f.name for f in plan.fields if f.integrated}
    core = ", ".join(f.name + ("*" if f.name in integrated else "") for f in CORE_FIELDS)
    core_names = {f.name for f in CORE_FIELDS}
    extra = ", ".join(f.name + ("*" if f.integrated else "") for f in plan.fields
                      if f.name not in core_names) or "none"
    lines.append(f"fields: core [{core}]; from plugins [{extra}] (* integrated)")
    unused = [k for k in s.initial if k not in {f.name for f in CORE_FIELDS} | {f.name for f in plan.fields}]
    for k in unused:
        lines.append(f"note: bodies set {k!r} but no active physics uses it; it is not allocated")
    return "\n".join(lines)
