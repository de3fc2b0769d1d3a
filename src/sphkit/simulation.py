"""One simulation: particles, neighbours, the active physics on their own plugin manager."""
from __future__ import annotations

import time
import types
from contextlib import contextmanager

import numpy as np
import pluggy

from . import hookspecs, threads
from .axisymmetric import ALIASES, Axis, ring_masses
from .integrator import Midpoint, speed_check
from .kernels import SUPPORT_RADIUS, kernel_id
from .loops import Loops, build_loops
from .neighbors import Grid, NeighborList
from .particles import Particles
from .plan import Plan, bound_terms, field_widths
from .terms import Namespace

STAGE_HOOKS = ("setup", "prepare", "rates", "dt_limit", "after_step", "diagnostics")


class PhaseTable:
    """Per-phase constants as arrays indexed by the particle field `phase`."""

    def __init__(self, phases: dict[str, dict]):
        self.names = list(phases)
        keys = sorted({k for props in phases.values() for k in props})
        self.arrays: dict[str, np.ndarray] = {}
        for k in keys:
            vals = [phases[p].get(k) for p in self.names]
            self.arrays[k] = np.array([np.nan if v is None else float(v) for v in vals])

    def __getitem__(self, key: str) -> np.ndarray:
        return self.arrays[key]

    def __setitem__(self, key: str, value) -> None:
        self.arrays[key] = np.asarray(value, dtype=float)

    def __contains__(self, key: str) -> bool:
        return key in self.arrays


def _adapter(phys, timers: dict[str, float]):
    """A pluggy plugin object exposing the physics' stage methods, timed per physics."""
    ns = types.SimpleNamespace()
    name = phys.name
    for hook in STAGE_HOOKS:
        method = getattr(phys, hook, None)
        if method is None:
            continue

        def impl(sim, _m=method):
            t0 = time.perf_counter()
            try:
                return _m(sim)
            finally:
                timers[name] += time.perf_counter() - t0

        setattr(ns, f"sphkit_{hook}", hookspecs.hookimpl(impl))
    return ns


class Simulation:
    """State and stage calls of one run; the driver (runner) owns output and the loop."""

    def __init__(self, plan: Plan):
        case, scene, layout = plan.case, plan.scene, plan.layout
        self.plan, self.case, self.scene = plan, case, scene
        self.dim, self.dx, self.h = case.ndim, case.dx, case.h
        self.kernel = kernel_id(case.resolution.kernel)
        self.gravity = np.ascontiguousarray(scene.gravity, dtype=float)
        self.phases = PhaseTable(scene.phases)
        n = plan.n_particles
        P = self.particles = Particles(self.dim, n, plan.fields)
        P["x"][:] = layout.x
        P["phase"][:] = layout.phase
        P["mobile"][:] = layout.mobile
        P["id"][:] = np.arange(n)
        P["rho"][:] = self.phases["rho0"][layout.phase]
        P["m"][:] = P["rho"] * self.dx ** self.dim
        if case.axisymmetric:
            P["m"][:] = ring_masses(P["x"], P["rho"], self.dx, P["mobile"])
        for name, values in layout.initial.items():
            if name in P:
                target = P[name]
                given = ~np.isnan(values) if values.ndim == 1 else ~np.isnan(values).any(axis=1)
                target[given] = values[given]
        skin = case.resolution.neighbor_skin * self.h
        self.grid = self._grid(SUPPORT_RADIUS * self.h + skin)
        self.nbrs = NeighborList(self.dim, self.kernel, self.h, self.grid, skin=skin)
        self.axis = Axis(SUPPORT_RADIUS * self.h, skin) if case.axisymmetric else None
        self.next_id = n
        self.tuner = threads.Tuner()
        self.integrator = Midpoint(P)
        self.timers = {"neighbors": 0.0, **{p.name: 0.0 for p in plan.physics}}
        # each simulation has its own instances: state on a physics belongs to one run
        self.physics = {p.name: p.make() for p in plan.physics}
        self.shared: dict = {}
        self.loops = Loops()
        self.pm = pluggy.PluginManager("sphkit")
        self.pm.add_hookspecs(hookspecs)
        # pluggy calls implementations last-registered-first: register in reverse plan order
        # (STAGES, then name within a stage) so every hook runs the physics in that order.
        for phys in reversed(list(self.physics.values())):
            self.pm.register(_adapter(phys, self.timers), name=phys.name)
        self.t = 0.0
        self.step = 0
        self.dt = 0.0
        self.dt_stable = 0.0
        self.max_speed = scene.max_speed
        self.dt_limits: dict[str, float] = {}
        self.reorder_every = 20  # steps between reorders, at the next rebuild
        self.after_reorder = None  # called right after a reorder (the driver's checkpoints)
        self._last_reorder = 0

    def _grid(self, radius: float) -> Grid:
        c = self.case
        lo = np.array(c.domain.lo, float)
        hi = np.array(c.domain.hi, float)
        per = list(c.domain.periodic or [False] * self.dim)
        x = self.particles["x"]
        for a in range(self.dim):
            if not per[a]:  # include walls outside the domain
                lo[a] = min(lo[a], x[:, a].min()) - radius
                hi[a] = max(hi[a], x[:, a].max()) + radius
        return Grid.for_domain(lo, hi, per, radius)

    @property
    def hook(self):
        return self.pm.hook

    def setup(self) -> None:
        """The pair list at the initial positions (so that a plugin's setup may read it), the
        plugins' setup (in stage order), then the generated loops of their pair terms."""
        if self.axis is not None:
            self.axis.planar_masses(self.particles)
        self.nbrs.mobile = self.particles["mobile"]
        self.nbrs.update(self.particles["x"])
        self.hook.sphkit_setup(sim=self)
        if self.axis is not None:  # the mirrors copy the values the plugins' setup gave
            self.axis.add(self)
            self.axis.refresh(self.particles)
        for phys in self.physics.values():
            for name in phys.provides:
                if name not in self.phases and name not in self.shared:
                    raise RuntimeError(f"{phys.section}.{phys.name} declares that it provides {name!r} "
                                       "but did not set it in setup (sim.phases or sim.shared)")
        P = self.particles
        ns = Namespace(P.fields, set(P.rates), set(self.phases.arrays),
                       aliases=ALIASES if self.axis is not None else None)
        t0 = time.perf_counter()
        bound = bound_terms(list(self.physics.values()), self.scene)
        self._term_plugins = sorted({b.plugin for b in bound})
        self.loops, _ = build_loops(bound, ns,
                                    field_widths(P.fields, self.dim), self.dim, self.kernel,
                                    tuple(self.case.domain.periodic or [False] * self.dim))
        self.timers["loops (load)"] = time.perf_counter() - t0

    def _pair_args(self) -> dict:
        return {name: self.physics[name].pair_args(self) for name in self._term_plugins}

    def _run_loops(self, hook: str) -> None:
        if self.loops.has(hook):
            before = None
            if self.axis is not None:
                P, axis = self.particles, self.axis
                before = lambda p: axis.refresh(P, p.field_names)  # noqa: E731
            self.loops.run(hook, self, self._pair_args(), before)

    def evaluate(self) -> None:
        """Neighbours, derived quantities and all rates at the current state."""
        P = self.particles
        t0 = time.perf_counter()
        if self.axis is not None:  # mirror particles at the (predicted) positions
            self.axis.refresh(P, ("x", "u"))
        # no relation pairs two walls: the list leaves wall-wall pairs out (hand-written
        # loops see fluid-fluid, fluid-wall and wall-fluid pairs)
        self.nbrs.mobile = P["mobile"]  # a reference: resize may have replaced the array
        self.nbrs.update(P["x"])
        self.timers["neighbors"] += time.perf_counter() - t0
        P.zero_rates()
        self._run_loops("prepare")
        self.hook.sphkit_prepare(sim=self)
        P.rate("x")[:] = P["u"]
        self._run_loops("rates")
        self.hook.sphkit_rates(sim=self)

    def after_step(self) -> None:
        """The after_step passes (on the pair list updated to the new positions), then hooks."""
        if self.axis is not None:  # no particle crosses the axis; mirrors follow their originals
            self.axis.reflect(self.particles)
            self.axis.refresh(self.particles)
        if self.loops.has("after_step"):
            t0 = time.perf_counter()
            self.nbrs.update(self.particles["x"])
            self.timers["neighbors"] += time.perf_counter() - t0
            self._run_loops("after_step")
        self.hook.sphkit_after_step(sim=self)

    def loop_timers(self) -> dict[str, float]:
        """Seconds spent in each generated pass, keyed 'hook#i: terms'."""
        return {f"{p.label}: {', '.join(p.terms)}": p.seconds
                for ps in self.loops.passes.values() for p in ps}

    def reorder(self) -> None:
        """Sort particles by cell for memory locality (every declared field moves along)."""
        if self.axis is not None:  # mirror particles are made again after the sort
            self.axis.remove(self)
        perm = self.nbrs.sort_order(self.particles["x"]).copy()
        self.particles.reorder(perm)
        self.nbrs.invalidate()
        if self.axis is not None:
            self.axis.add(self)
            self.axis.refresh(self.particles)

    @contextmanager
    def real_particles(self):
        """The store without mirror particles for the duration (a topology change on the real
        particles: splitting, merging); the mirrors are made again from them afterwards."""
        if self.axis is None:
            yield self.particles
            return
        self.axis.remove(self)
        try:
            yield self.particles
        finally:
            self.axis.add(self)
            self.axis.refresh(self.particles)

    def resize(self, keep: np.ndarray, new: dict[str, np.ndarray] | None = None) -> np.ndarray:
        """Remove the particles where `keep` is False and append `new` rows (field -> values).

        Every allocated field, core and plugin-declared, and every rate array is shrunk and
        grown together; new particles get fresh ids (returned) and the fields they are not
        given take their declared defaults. The pair list is rebuilt at once, so that the
        plugins of later stages in the same step (probes) see pairs of the resized store (a
        probe that read the old list after a split failed on mismatched lengths).
        """
        P = self.particles
        new = dict(new or {})
        add = len(next(iter(new.values()))) if new else 0
        ids = np.arange(self.next_id, self.next_id + add, dtype=np.int64)
        if add:
            new["id"] = ids
            self.next_id += add
        P.resize(np.asarray(keep, dtype=bool), new if add else None)
        self.nbrs.invalidate()
        t0 = time.perf_counter()
        self.nbrs.mobile = P["mobile"]
        self.nbrs.update(P["x"])
        self.timers["neighbors"] += time.perf_counter() - t0
        return ids

    def time_step(self) -> float:
        """The smallest limit reported by the active physics, times the case's cfl factor."""
        tc = self.case.time
        if tc.dt != "auto":
            return tc.dt
        limits = {}
        for impl in self.pm.hook.sphkit_dt_limit.get_hookimpls():
            value = impl.function(sim=self)
            if value is not None:
                limits[impl.plugin_name] = float(value)
        self.dt_limits = limits
        dt = min(limits.values()) * tc.cfl if limits else tc.t_end / 1000
        if tc.dt_max:
            dt = min(dt, tc.dt_max)
        return dt

    def advance(self, t_stop: float) -> bool:
        """One step, not past t_stop; False if the state became non-finite."""
        t_start = time.perf_counter()
        # reorder for locality only when the pair list must be rebuilt anyway (a reorder
        # forces a rebuild: every 20 steps that was a quarter of the dam break's rebuilds)
        if self.step - self._last_reorder >= self.reorder_every or self.step == 0:
            t0 = time.perf_counter()
            stale = self.step == 0 or self.nbrs.needs_rebuild(self.particles["x"])
            self.timers["neighbors"] += time.perf_counter() - t0
            if stale:
                self.reorder()
                self._last_reorder = self.step
                if self.after_reorder is not None:  # a driver's hook: a checkpoint waits for this
                    self.after_reorder()
        if self.axis is not None:
            self.axis.maintain(self)
        self.integrator.begin_step(self)
        self.dt_stable = self.time_step()
        dt = min(self.dt_stable, t_stop - self.t)
        if t_stop - self.t - dt < 1e-6 * dt:
            dt = t_stop - self.t
        self.dt = dt
        self.integrator.step(self, dt)
        self.after_step()
        self.step += 1
        P = self.particles
        self.max_speed, finite = speed_check(P["u"], P["rho"], P["mobile"])
        self.tuner.step_done(time.perf_counter() - t_start)
        return bool(finite)

    @property
    def threads(self) -> int:
        return self.tuner.current

    def diagnostics(self) -> dict:
        out: dict = {}
        for part in self.hook.sphkit_diagnostics(sim=self):
            out.update(part or {})
        return out
