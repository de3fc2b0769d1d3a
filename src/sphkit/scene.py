"""From a validated case to particle positions, initial values and a Scene summary."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .api import Scene
from .case import CaseError
from .expressions import evaluate_expression


def evaluate(expr, x: np.ndarray, params: dict[str, float], where: str) -> np.ndarray:
    """A number or an expression in x, y, z and the case parameters, at positions x (n, d)."""
    n = x.shape[0]
    if not isinstance(expr, str):
        return np.full(n, float(expr))
    names = dict(params)
    for a, axis in enumerate("xyz"[: x.shape[1]]):
        names[axis] = x[:, a]
    try:
        value = evaluate_expression(expr, names)
    except Exception as exc:  # the user's expression: report it with its place in the case
        raise CaseError(f"{where}: cannot evaluate {expr!r}: {exc}") from None
    return np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()


def _lattice(lo: np.ndarray, hi: np.ndarray, anchor: np.ndarray, dx: float) -> np.ndarray:
    """Points anchor + (i + 1/2) dx that lie in [lo, hi) on every axis."""
    axes = []
    for a in range(lo.size):
        i0 = int(np.ceil((lo[a] - anchor[a]) / dx - 0.5 - 1e-9))
        i1 = int(np.floor((hi[a] - anchor[a]) / dx - 0.5 - 1e-9))
        axes.append(anchor[a] + (np.arange(i0, i1 + 1) + 0.5) * dx)
    grids = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in grids], axis=1)


_SIDES = {"left": (0, 0), "right": (0, 1), "bottom": (1, 0), "top": (1, 1),
          "front": (2, 0), "back": (2, 1)}


def body_points(body, dim: int, dx: float, anchor: np.ndarray) -> np.ndarray:
    """Particle positions of one body on the lattice anchored at the domain's corner."""
    if body.shape == "box":
        return _lattice(np.array(body.lo, float), np.array(body.hi, float), anchor, dx)
    if body.shape in ("circle", "sphere"):
        c = np.array(body.center, float)
        pts = _lattice(c - body.radius, c + body.radius, anchor, dx)
        return pts[np.sum((pts - c) ** 2, axis=1) < body.radius ** 2]
    # container: `layers` of wall particles outside [lo, hi], except on open sides
    lo, hi = np.array(body.lo, float), np.array(body.hi, float)
    ext_lo, ext_hi = lo - body.layers * dx, hi + body.layers * dx
    for side in body.open_sides:
        axis, upper = _SIDES[side]
        if axis >= dim:
            raise CaseError(f"open side {side!r} does not exist in {dim}D")
        if upper:
            ext_hi[axis] = hi[axis]
        else:
            ext_lo[axis] = lo[axis]
    pts = _lattice(ext_lo, ext_hi, lo, dx)
    inside = np.all((pts > lo) & (pts < hi), axis=1)
    return pts[~inside]


def inside(body, pts: np.ndarray, params: dict[str, float] | None = None, where: str = "body") -> np.ndarray:
    """Which points lie in a body's region (containers enclose nothing), restricted by its
    `where` expression if it has one."""
    if body.shape == "box":
        sel = np.all((pts >= np.array(body.lo)) & (pts < np.array(body.hi)), axis=1)
    elif body.shape in ("circle", "sphere"):
        sel = np.sum((pts - np.array(body.center)) ** 2, axis=1) < body.radius ** 2
    else:
        return np.zeros(len(pts), dtype=bool)
    if body.where is not None:
        sel &= np.broadcast_to(evaluate(body.where, pts, params or {}, f"{where}.where"), sel.shape).astype(bool)
    return sel


@dataclass
class Layout:
    """Particle positions and what each body set, before fields are allocated."""

    x: np.ndarray
    phase: np.ndarray
    mobile: np.ndarray
    body: np.ndarray
    initial: dict[str, np.ndarray]


def _check_size(case, body, i: int) -> None:
    """Refuse, before allocating it, a body that would hold more than resolution.max_particles."""
    dx, dim = case.dx, case.ndim
    if body.lo is not None and body.hi is not None:
        extent = np.abs(np.array(body.hi, float) - np.array(body.lo, float)) + 2 * body.layers * dx
    else:
        extent = np.full(dim, 2.0 * float(body.radius or 0.0))
    n = float(np.prod(extent / dx + 1.0))
    limit = case.resolution.max_particles
    if not np.isfinite(n) or n > limit:
        raise CaseError(f"bodies.{i}: at dx = {dx:.3g} m it would hold about {n:.3g} particles, more than "
                        f"resolution.max_particles = {limit}; check resolution.dx / resolution.nx "
                        "(or raise max_particles)")


def build_layout(case) -> Layout:
    """Place every body's particles and evaluate their initial values.

    A later body replaces the particles of earlier bodies in its region, so a drop can be
    placed inside a gas that fills the domain.
    """
    dim, dx = case.ndim, case.dx
    anchor = np.array(case.domain.lo, float)
    phase_names = list(case.phases)
    params = dict(case.parameters)
    xs, phases, mobiles, bodies = [], [], [], []
    values: dict[str, list[tuple[int, np.ndarray]]] = {}
    count = 0
    for i, b in enumerate(case.bodies):
        _check_size(case, b, i)
        pts = body_points(b, dim, dx, anchor)
        if b.where is not None:
            pts = pts[inside(b, pts, params, f"bodies.{i}")]
        if b.role == "fluid":  # fluid lives in the domain: a drop centred on a wall is a cap
            lo, hi = np.array(case.domain.lo), np.array(case.domain.hi)
            pts = pts[np.all((pts >= lo) & (pts < hi), axis=1)]
        if i > 0 and b.shape != "container":
            xs, phases, mobiles, bodies, values, count = _carve(b, xs, phases, mobiles, bodies, values,
                                                                params, f"bodies.{i}")
        if pts.shape[0] == 0:
            raise CaseError(f"bodies.{i} ({b.name or b.shape}) holds no particle at dx={dx:g}; "
                            f"enlarge it or refine the resolution")
        n = pts.shape[0]
        xs.append(pts)
        phases.append(np.full(n, phase_names.index(b.phase or phase_names[0]), np.int32))
        mobiles.append(np.full(n, 1 if b.role == "fluid" else 0, np.int8))
        bodies.append(np.full(n, i, np.int32))
        for name, v in body_values(b, pts, params, f"bodies.{i}").items():
            values.setdefault(name, []).append((count, v))
        count += n
    x = np.concatenate(xs)
    return Layout(x, np.concatenate(phases), np.concatenate(mobiles), np.concatenate(bodies),
                  _assemble(values, count))


def body_values(body, pts: np.ndarray, params: dict, where: str) -> dict[str, np.ndarray]:
    """The values a body gives its particles at positions pts (fields, p, T, u), by field name."""
    given = dict(body.fields)
    if body.pressure is not None:
        given["p"] = body.pressure
    if body.temperature is not None:
        given["T"] = body.temperature
    out = {name: evaluate(expr, pts, params, f"{where}.{name}") for name, expr in given.items()}
    if body.velocity is not None:
        out["u"] = np.stack([evaluate(e, pts, params, f"{where}.velocity.{a}")
                             for a, e in enumerate(body.velocity)], axis=1)
    return out


def _assemble(values: dict[str, list[tuple[int, np.ndarray]]], count: int) -> dict[str, np.ndarray]:
    """Per-field arrays over all particles from (first index, values) chunks; nan where unset."""
    initial = {}
    for name, chunks in values.items():
        shape = (count,) + chunks[0][1].shape[1:]
        arr = np.full(shape, np.nan)
        for start, v in chunks:
            arr[start:start + v.shape[0]] = v
        initial[name] = arr
    return initial


def moved_layout(case, layout: Layout, x: np.ndarray, pressure: np.ndarray) -> Layout:
    """The layout with its particles at positions x, the bodies' values evaluated there and the
    pressure given (a settled start: sphkit.settle)."""
    params = dict(case.parameters)
    n = x.shape[0]
    initial: dict[str, np.ndarray] = {}
    for i, b in enumerate(case.bodies):
        idx = np.nonzero(layout.body == i)[0]
        if idx.size == 0:
            continue
        for name, v in body_values(b, x[idx], params, f"bodies.{i}").items():
            if name not in initial:
                initial[name] = np.full((n,) + v.shape[1:], np.nan)
            initial[name][idx] = v
    initial["p"] = np.where(layout.mobile == 1, pressure, initial.get("p", np.full(n, np.nan)))
    return Layout(x, layout.phase, layout.mobile, layout.body, initial)


def wall_temperatures(layout, fluid: np.ndarray) -> np.ndarray:
    """The temperatures wall bodies are held at (those that set one), distinct values."""
    T = layout.initial.get("T")
    if T is None:
        return np.zeros(0)
    held = T[~fluid]
    return np.unique(held[~np.isnan(held)])


def _carve(body, xs, phases, mobiles, bodies, values, params, where):
    """Drop earlier particles that lie inside `body`; keep the value chunks aligned."""
    x = np.concatenate(xs)
    keep = ~inside(body, x, params, where)
    if keep.all():
        return xs, phases, mobiles, bodies, values, x.shape[0]
    new_values = {}
    for name, chunks in values.items():
        kept = []
        for start, v in chunks:
            k = keep[start:start + v.shape[0]]
            new_start = int(keep[:start].sum())
            kept.append((new_start, v[k]))
        new_values[name] = kept
    cat = lambda arrs: [np.concatenate(arrs)[keep]]  # noqa: E731
    return cat(xs), cat(phases), cat(mobiles), cat(bodies), new_values, int(keep.sum())


def fall_height(layout: Layout, fluid: np.ndarray, gravity: np.ndarray, domain, dx: float) -> float:
    """How far fluid can fall: along gravity, from the top of the highest fluid particle to
    the domain's bottom (a box of water dropped into a container falls the gap too; a column
    standing on the bottom gives its own height, as before)."""
    if not fluid.any() or not np.any(gravity):
        return 0.0
    axis = int(np.argmax(np.abs(gravity)))
    up = -np.sign(gravity[axis])  # +1: gravity points to smaller coordinates
    coord = layout.x[fluid, axis] * up
    bottom = min(min(domain.lo[axis] * up, domain.hi[axis] * up), float(np.min(coord)) - 0.5 * dx)
    return float(np.max(coord) + 0.5 * dx - bottom)


def _extent(x: np.ndarray, dx: float, axisymmetric: bool) -> np.ndarray:
    """Size of the bounding box of particles x; an axisymmetric body spans -r_max..r_max."""
    extent = np.ptp(x, axis=0) + dx
    if axisymmetric:
        extent[0] = 2.0 * float(np.max(np.abs(x[:, 0]))) + dx
    return extent


def make_scene(case, layout: Layout) -> Scene:
    """Summarise what the case puts in the domain, for the plugins' needed() decisions."""
    fluid = layout.mobile == 1
    names = list(case.phases)
    speed = 0.0
    if "u" in layout.initial and fluid.any():
        u = np.nan_to_num(layout.initial["u"][fluid])
        speed = float(np.sqrt((u ** 2).sum(axis=1)).max())
    axi = case.axisymmetric
    extent = _extent(layout.x[fluid], case.dx, axi) if fluid.any() else np.zeros(case.ndim)
    sections = {f"physics.{k}" for k, v in case.physics if v is not None}
    sections |= {f"analysis.{k}" for k, v in case.analysis if v is not None}
    disabled = {f"{kind}.{k}" for kind in ("physics", "analysis") for k, v in getattr(case, kind)
                if v is not None and v.enabled is False}
    periodic = tuple(case.domain.periodic or [False] * case.ndim)
    gravity = np.array(case.gravity or [0.0] * case.ndim, float)
    return Scene(
        dim=case.ndim, dx=case.dx, h=case.h, kernel=case.resolution.kernel,
        phases={k: v.model_dump() for k, v in case.phases.items()},
        fluid_phases=sorted({names[i] for i in np.unique(layout.phase[fluid])}),
        n_fluid=int(fluid.sum()), n_wall=int((~fluid).sum()), periodic=periodic,
        gravity=gravity, fall_height=fall_height(layout, fluid, gravity, case.domain, case.dx),
        max_speed=speed, fluid_extent=extent, initial=layout.initial, sections=sections,
        disabled=disabled,
        t_end=case.time.t_end, wall_temperatures=wall_temperatures(layout, fluid),
        axisymmetric=case.axisymmetric,
        phase_extent={names[k]: _extent(layout.x[fluid & (layout.phase == k)], case.dx, axi)
                      for k in np.unique(layout.phase[fluid])},
    )
