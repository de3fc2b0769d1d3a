"""Drive one run: output directory, snapshots, progress, stability guard, summary.json."""
from __future__ import annotations

import json
import math
import shutil
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import checkpoint
from .case import case_json
from .guards import Guards
from .output.hdf5 import ResultFile, versions
from .output.xdmf import write_xdmf
from .plan import Plan
from .settle import settled_plan
from .simulation import Simulation


class OutputExists(Exception):
    """The output directory holds files and the user did not allow replacing them."""


class Unstable(Exception):
    """The state became non-finite or dt collapsed; the message says when and where."""


@dataclass
class RunResult:
    summary: dict
    out_dir: Path
    sim: Simulation = field(repr=False)

    @property
    def metrics(self) -> dict:
        return self.summary["metrics"]


#: statuses of a run that a rerun into its directory may replace without --overwrite
REPLACEABLE = ("failed", "unstable")


def previous_status(out: Path) -> str | None:
    """The status in `out`/summary.json of an earlier sphkit run, or None."""
    try:
        return json.loads((out / "summary.json").read_text()).get("status")
    except (OSError, ValueError, AttributeError):
        return None


def prepare_out_dir(out: Path, overwrite: bool) -> None:
    """Create `out`; refuse to replace an existing non-empty directory unless told to, or
    unless it holds a sphkit run that failed or went unstable (a failed run never blocks its
    own rerun)."""
    if out.exists() and any(out.iterdir()):
        status = previous_status(out)
        if not overwrite and status not in REPLACEABLE:
            raise OutputExists(f"output directory {str(out)!r} already holds files; "
                               f"choose another --out or pass --overwrite to replace it")
        if status in REPLACEABLE and not overwrite:
            print(f"sphkit: replacing the {status} run in {out}/", file=sys.stderr)
        shutil.rmtree(out)
    out.mkdir(parents=True, exist_ok=True)


def mark_failed(out: Path, case_name: str, exc: BaseException) -> None:
    """Write a summary.json with status 'failed' so that the directory says what happened
    and a rerun may replace it."""
    summary = {"case": case_name, "status": "failed", "message": f"{type(exc).__name__}: {exc}"}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")


class Schedule:
    """`count` equally spaced output times up to t_end; steps are cut to land on them."""

    def __init__(self, t_end: float, count: int):
        self.times = [t_end * (k + 1) / count for k in range(count)]
        self.tol = 1e-9 * t_end
        self.done = 0

    @property
    def next(self) -> float:
        return self.times[self.done] if self.done < len(self.times) else float("inf")

    def reached(self, t: float) -> bool:
        """True once per output time, when t has arrived at it."""
        if self.done < len(self.times) and t >= self.times[self.done] - self.tol:
            self.done += 1
            return True
        return False


class Progress:
    """A line every few seconds: step, simulated time, dt, throughput and ETA.

    Rate and ETA come from a moving window of the last `window_s` seconds of wall time, which
    starts after the first step (compilation and cache loading), so neither the first line
    (it read an ETA of 693 186 s on the dam break) nor a change of pace later is averaged away.
    """

    def __init__(self, t_end: float, every_s: float, stream=sys.stderr, quiet: bool = False,
                 window_s: float = 30.0, clock=time.perf_counter):
        self.t_end, self.every, self.stream, self.quiet = t_end, every_s, stream, quiet
        self.window_s, self.clock = window_s, clock
        self.start = self.last = clock()
        self.samples: list[tuple[float, float, int]] = []  # (wall, simulated t, step)

    def rate_and_eta(self, t: float, step: int, now: float) -> tuple[float, float]:
        """(steps per wall second, seconds left) over the window; NaN until two samples."""
        self.samples.append((now, t, step))
        while len(self.samples) > 2 and now - self.samples[1][0] > self.window_s:
            self.samples.pop(0)
        if len(self.samples) < 2:
            return float("nan"), float("nan")
        (w0, t0, s0), (w1, t1, s1) = self.samples[0], self.samples[-1]
        if w1 <= w0 or t1 <= t0:
            return float("nan"), float("nan")
        return (s1 - s0) / (w1 - w0), (self.t_end - t1) * (w1 - w0) / (t1 - t0)

    def first_step_done(self, sim) -> None:
        """Start the window after the step that compiled the loops."""
        self.samples = [(self.clock(), sim.t, sim.step)]

    def update(self, sim: Simulation, guards=None, force: bool = False) -> None:
        now = self.clock()
        if self.quiet or (not force and now - self.last < self.every):
            return
        self.last = now
        frac = sim.t / self.t_end
        steps_per_s, eta = self.rate_and_eta(sim.t, sim.step, now)
        rate = steps_per_s * sim.particles.n
        extra = ""
        if guards is not None:
            extra = f"  |rho/rho0-1| {100 * guards.density_deviation:.2f}%"
            if guards.outside:
                extra += f"  {guards.outside} outside"
        print(f"step {sim.step:7d}  t = {sim.t:.4e} s ({100 * frac:5.1f}%)  dt = {sim.dt:.3e} s  "
              f"{rate:.3g} particle-steps/s  ETA {eta:6.1f} s{extra}", file=self.stream, flush=True)


def run_plan(plan: Plan, out: Path, overwrite: bool = False, quiet: bool = False,
             resume: bool = False, callback=None) -> RunResult:
    """Run a planned case to its end time, writing everything into `out`; an error on the
    way leaves summary.json with status 'failed' (and re-raises). With `resume`, continue the
    run in `out` from its last checkpoint. `callback(ProgressInfo)` is called after every step."""
    out = Path(out)
    state = None
    if resume:
        state = checkpoint.load(out / checkpoint.NAME, case_json(plan.case))
    else:
        prepare_out_dir(out, overwrite)
    try:
        return _run(plan, out, quiet, state, callback)
    except Exception as exc:
        mark_failed(out, plan.case.name, exc)
        raise


def _run(plan: Plan, out: Path, quiet: bool, state: dict | None = None, callback=None) -> RunResult:
    case = plan.case
    wall0 = time.perf_counter()
    if state is None and case.time.settle_steps:
        plan = settled_plan(plan, case.time.settle_steps, case.time.settle_damping)
        if not quiet:
            print(f"sphkit: settled {case.time.settle_steps} steps at rest ({time.perf_counter() - wall0:.1f} s)",
                  file=sys.stderr)
    sim = Simulation(plan)
    sim.setup()
    pics = out / "pictures"
    tc, oc = case.time, case.output
    snaps = Schedule(tc.t_end, oc.snapshots)
    pics_due = Schedule(tc.t_end, oc.pictures)
    progress = Progress(tc.t_end, tc.progress_s, quiet=quiet)
    guards = Guards.for_case(case, stream=None if quiet else sys.stderr)
    dt_first = None
    if state is None:
        result = ResultFile(out / "result.h5", case_json(case), case.output.fields, sim.phases.names)
    else:  # resume: the checkpointed state, and the file without what came after it
        checkpoint.restore(sim, state)
        d = state["driver"]
        snaps.done, pics_due.done, dt_first = d["snapshots_done"], d["pictures_done"], d["dt_first"]
        vars(guards).update(d["guards"])
        result = ResultFile.reopen(out / "result.h5", case.output.fields, sim.step)
        write_xdmf(out / "result.xdmf", "result.h5", result.snapshots, sim.dim)
        if not quiet:
            print(f"sphkit: resuming at step {sim.step}, t = {sim.t:.6g} s", file=sys.stderr)

    last_checkpoint = [time.perf_counter()]
    due = [0]  # the step at which a checkpoint fell due (0: none due)
    FORCE_AFTER = 2000  # steps a due checkpoint waits for a natural reorder before forcing one

    def save_checkpoint() -> None:
        """At a reorder (the pair list is then rebuilt from the positions, as on resume), so a
        checkpoint never changes the run: one that falls due waits for the core's next reorder
        (sim.after_reorder), or forces one after FORCE_AFTER steps (a flow at rest rebuilds never)."""
        driver = {"snapshots_done": snaps.done, "pictures_done": pics_due.done, "dt_first": dt_first,
                  "guards": {k: v for k, v in vars(guards).items() if k != "stream"}}
        checkpoint.save(out / checkpoint.NAME, sim, case_json(case), driver)
        last_checkpoint[0] = time.perf_counter()
        due[0] = 0

    sim.after_reorder = lambda: save_checkpoint() if due[0] else None

    def picture(tag: str) -> None:
        pics.mkdir(exist_ok=True)
        from .output.pictures import snapshot  # matplotlib: 1.3 s of a start, only when drawing
        snapshot(pics / f"{tag}.png", sim.particles, sim.phases.names, sim.t, oc.color_by,
                 sim.dx, title=case.name, axisymmetric=case.axisymmetric, view=oc.view)

    if state is None:
        result.write(sim.particles, sim.t, sim.step)
        write_xdmf(out / "result.xdmf", "result.h5", result.snapshots, sim.dim)
        if oc.pictures:
            picture("t0000")
    status, message = "completed", ""
    step_times: list[float] = []
    setup_s = time.perf_counter() - wall0
    try:
        while sim.t < tc.t_end * (1 - 1e-12):
            if tc.max_steps and sim.step >= tc.max_steps:
                status, message = "stopped", f"reached time.max_steps = {tc.max_steps}"
                break
            # outputs are written at the first step at or past their time and never shorten a
            # step: output.snapshots / pictures must not change the trajectory (the water drop's
            # damping rate moved by 2x between pictures 3 and 1 when they did, docs/interface.md)
            t_stop = tc.t_end
            ts = time.perf_counter()
            finite = sim.advance(t_stop)
            step_times.append(time.perf_counter() - ts)
            if finite:
                guards.check(sim)
            if not finite:
                raise Unstable(f"non-finite velocity or non-finite/non-positive density at step "
                               f"{sim.step}, t = {sim.t:.6g} s (dt = {sim.dt:.3g} s)")
            if dt_first is None:
                dt_first = sim.dt_stable
                progress.first_step_done(sim)
            elif sim.dt_stable < tc.min_dt_ratio * dt_first:
                raise Unstable(f"time step collapsed to {sim.dt_stable:.3e} s (first step {dt_first:.3e} s) "
                               f"at step {sim.step}, t = {sim.t:.6g} s; limits: {sim.dt_limits}")
            if snaps.reached(sim.t):
                result.write(sim.particles, sim.t, sim.step)
                write_xdmf(out / "result.xdmf", "result.h5", result.snapshots, sim.dim)
            if pics_due.reached(sim.t):
                picture(f"t{pics_due.done:04d}")
            if not due[0] and ((oc.checkpoint_every and sim.step % oc.checkpoint_every == 0) or
                               (oc.checkpoint_every_s and time.perf_counter() - last_checkpoint[0] >= oc.checkpoint_every_s)):
                due[0] = sim.step
            if due[0] and sim.step - due[0] >= FORCE_AFTER:
                sim.reorder()
                sim._last_reorder = sim.step
                save_checkpoint()
            progress.update(sim, guards)
            if callback is not None:
                from .runs import ProgressInfo
                callback(ProgressInfo(sim.step, sim.t, tc.t_end, sim.dt, sim.particles.n))
    except Unstable as exc:
        status, message = "unstable", str(exc) + "; the snapshots written before it are kept in result.h5"
        print(f"sphkit: {message}", file=sys.stderr)
    progress.update(sim, guards, force=True)
    wall_s = time.perf_counter() - wall0
    metrics = sim.diagnostics() if status != "unstable" else {}
    metrics = {k: v for k, v in metrics.items() if v is not None}
    for phys in sim.physics.values():
        series = getattr(phys, "series", None)
        if series is not None:
            data = series()
            result.write_series(phys.name, data)
            if oc.pictures:
                pics.mkdir(exist_ok=True)
                from .output.pictures import series_plot
                series_plot(pics / f"series_{phys.name}.png", phys.name, data, phys.series_axes(sim))
    first = step_times[0] if step_times else 0.0
    rest = step_times[1:]
    loop_s = float(sum(rest))
    mean_step = loop_s / len(rest) if rest else 0.0
    summary = {
        "case": case.name,
        "status": status,
        "message": message,
        "dimension": case.dimension,
        "dx": sim.dx,
        "h": sim.h,
        "kernel": case.resolution.kernel,
        "phase_names": list(sim.phases.names),
        "particles": int(sim.particles.n),
        "threads": int(sim.threads),
        "thread_switches": int(sim.tuner.switches),
        "fluid_particles": int(plan.scene.n_fluid),
        "steps": int(sim.step),
        "t_end": float(sim.t),
        "wall_s": wall_s,
        "setup_s": setup_s,
        "compile_s": max(first - mean_step, 0.0),
        "loop_s": loop_s,
        "particle_steps_per_s": (sim.particles.n * len(rest) / loop_s) if loop_s > 0 else None,
        "time_per_plugin_s": {k: round(v, 6) for k, v in sim.timers.items()},
        "time_per_loop_s": {k: round(v, 6) for k, v in sim.loop_timers().items()},
        "active_physics": [p.name for p in plan.physics],
        "fields": sorted(sim.particles.arrays),
        "metrics": metrics,
        "guards": guards.summary(),
        "versions": versions(),
    }
    if sim.axis is not None:  # real particles that crossed the axis and were put back
        summary["axis_reflections"] = sim.axis.reflections
        summary["particles"] = int(np.sum(sim.particles["mobile"] != 2))
        summary["mirror_particles"] = int(np.sum(sim.particles["mobile"] == 2))
    (out / "summary.json").write_text(json.dumps(_finite(summary), indent=2) + "\n")
    result.write_attrs(status=status, summary=json.dumps(_finite(summary)))
    if oc.pictures and status == "completed":
        picture("final")
    return RunResult(summary, out, sim)


def _finite(obj):
    """JSON has no NaN: store them as null."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    if isinstance(obj, np.generic):
        return _finite(obj.item())
    return obj
