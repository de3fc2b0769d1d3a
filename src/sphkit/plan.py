"""The plan of a run: which physics are active and why, which fields exist, how big it is."""
from __future__ import annotations

from dataclasses import dataclass

from pydantic import ValidationError

from .api import STAGES, Physics, Scene
from .particles import CORE_FIELDS, Field
from .plugins import Offer
from .scene import Layout, build_layout, make_scene


@dataclass
class Decision:
    name: str
    section: str
    stage: str
    active: bool
    reason: str
    source: str


@dataclass
class Plan:
    case: object
    scene: Scene
    layout: Layout
    decisions: list[Decision]
    physics: list[Physics]  # active, in stage order
    fields: list[Field]  # beyond the core fields
    dt_estimate: float | None

    @property
    def n_particles(self) -> int:
        return int(self.layout.x.shape[0])

    @property
    def steps_estimate(self) -> int | None:
        if not self.dt_estimate:
            return None
        return int(self.case.time.t_end / self.dt_estimate) + 1

    def physics_named(self, name: str) -> Physics | None:
        return next((p for p in self.physics if p.name == name), None)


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
            active.append(cls(config))
    fields: dict[str, Field] = {}
    core = {f.name for f in CORE_FIELDS}
    for phys in active:
        for f in phys.fields(scene):
            if f.name not in core or f.integrated:
                fields.setdefault(f.name, f)
                if f.integrated and not fields[f.name].integrated:
                    fields[f.name] = f
    estimates = [e for e in (p.dt_estimate(scene) for p in active) if e]
    dt = min(estimates) * case.time.cfl if estimates else None
    if case.time.dt != "auto":
        dt = case.time.dt
    elif dt and case.time.dt_max:
        dt = min(dt, case.time.dt_max)
    return Plan(case, scene, layout, decisions, active, list(fields.values()), dt)


def format_plan(plan: Plan) -> str:
    """What `sphkit check` prints."""
    c, s = plan.case, plan.scene
    lines = [f"case {c.name}: {c.dimension}D, dx = {c.dx:.4g} m, h = {c.h:.4g} m "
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
        for line in getattr(phys, "plan_notes", lambda scene: [])(s):
            lines.append(f"      {phys.name}: {line}")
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
