"""Run a sweep's points on Dask: a LocalCluster by default, or a running scheduler by address.

One task per point (Client.submit of `task.run_point`), collected with `distributed.wait`;
nothing is scheduled here beyond what Dask does. Before submitting, each point's directory is
classified (state.py): finished points are skipped, interrupted ones resumed from their
checkpoint, failed ones kept unless `retry_failed`. The workers write the run directories, so
OUT must be a path every worker sees (the same machine, or a shared filesystem).
"""
from __future__ import annotations

import json
import logging
import os
import sys
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from .spec import Sweep
from .state import EventLog, classify, run_case_json, run_dir, sweep_lock
from .task import TOPIC, run_point


@dataclass
class Options:
    scheduler: str | None = None      #: address of a running scheduler; None: a LocalCluster
    workers: int = 1                  #: LocalCluster worker processes (one thread each)
    threads: int = 1                  #: numba threads per point (SPHKIT_THREADS in the task)
    retry_failed: bool = False        #: rerun points whose run failed or went unstable
    progress_s: float = 5.0           #: seconds between progress lines
    dashboard_address: str = ":8787"  #: LocalCluster dashboard (Dask picks another port if taken)
    quiet: bool = False


@dataclass
class Outcome:
    """What a sweep session did: counts by action and status, and its wall time."""

    total: int
    skipped: int = 0
    kept_failed: int = 0
    submitted: int = 0
    finished: int = 0
    failed: int = 0
    wall_s: float = 0.0
    records: list[dict] = field(default_factory=list)


def write_manifest(sweep: Sweep, out: Path) -> None:
    """OUT/sweep.json: the sweep's points (index, id, swept and all overrides) for people and tools."""
    data = {"name": sweep.name, "sweep_file": str(sweep.path.resolve()), "base": str(sweep.base),
            "keys": sweep.keys,
            "points": [{"index": p.index, "id": p.id, "swept": p.swept, "overrides": p.overrides}
                       for p in sweep.points]}
    tmp = out / ".sweep.json.tmp"
    tmp.write_text(json.dumps(data, indent=2, default=str) + "\n")
    os.replace(tmp, out / "sweep.json")


@contextmanager
def dask_client(opts: Options):
    """A Client on the scheduler given, or on a LocalCluster of `workers` single-threaded
    processes whose numba runs `threads` threads."""
    from distributed import Client, LocalCluster
    if opts.scheduler:
        with Client(opts.scheduler, timeout="30s") as client:
            yield client
        return
    import dask
    env = {"NUMBA_NUM_THREADS": str(opts.threads), "SPHKIT_THREADS": str(opts.threads)}
    # set in each worker process before it starts (numba reads its thread count on import);
    # the nannies write them into this process's environment to spawn: put it back after
    spawn_env = {**dask.config.get("distributed.nanny.pre-spawn-environ", {}), **env}
    saved = {k: os.environ.get(k) for k in spawn_env}
    try:
        with dask.config.set({"distributed.nanny.pre-spawn-environ": spawn_env}), \
                LocalCluster(n_workers=opts.workers, threads_per_worker=1, processes=True, env=env,
                             dashboard_address=opts.dashboard_address, silence_logs=logging.ERROR) as cluster, \
                Client(cluster) as client:
            yield client
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


class Monitor:
    """Live state from the workers' events: which points run and how far they are."""

    def __init__(self):
        self.lock = threading.Lock()
        self.running: dict[str, float] = {}
        self.finished: set[str] = set()  # events arrive through the scheduler, possibly late

    def on_event(self, event) -> None:
        _, msg = event
        if not isinstance(msg, dict) or "point" not in msg:
            return
        with self.lock:
            if msg["point"] in self.finished:
                return
            if msg.get("event") == "start":
                self.running[msg["point"]] = 0.0
            elif msg.get("event") == "progress":
                self.running[msg["point"]] = float(msg.get("fraction", 0.0))

    def done(self, point: str) -> None:
        with self.lock:
            self.finished.add(point)
            self.running.pop(point, None)

    def snapshot(self) -> dict[str, float]:
        with self.lock:
            return dict(self.running)


def _eta(elapsed: float, done: int, running: dict[str, float], todo: int) -> float | None:
    """Seconds left at this session's pace: work done = finished points + fractions of running ones."""
    work = done + sum(running.values())
    if work <= 0:
        return None
    return (todo - work) * elapsed / work


def _fmt_eta(s: float | None) -> str:
    if s is None:
        return "ETA -"
    return f"ETA {s:.0f} s" if s < 120 else f"ETA {s / 60:.1f} min" if s < 7200 else f"ETA {s / 3600:.1f} h"


def stale_points(sweep: Sweep, out: Path, cases: list) -> list[str]:
    """Finished points whose run was made for another case than the one the sweep now gives
    (the base case file changed since): their results would be silently wrong in the table."""
    from ..case import case_json
    stale = []
    for p, case in zip(sweep.points, cases, strict=True):
        d = run_dir(out, p.id)
        if classify(d).action == "skip":
            have = run_case_json(d)
            if have is not None and have != case_json(case.plan.case):
                stale.append(f"point {p.index} ({p.label()}): {d}")
    return stale


def run_sweep(sweep: Sweep, out: Path, opts: Options, stream=None) -> Outcome:
    """Run every point that is not finished (holding OUT's lock); returns what happened (the
    table is written by the caller from OUT)."""
    out = Path(out)
    (out / "points").mkdir(parents=True, exist_ok=True)
    with sweep_lock(out):
        return _run_sweep(sweep, out, opts, stream)


def _run_sweep(sweep: Sweep, out: Path, opts: Options, stream=None) -> Outcome:
    from distributed import wait
    write_manifest(sweep, out)
    log = EventLog(out)
    stream = stream or sys.stderr
    say = (lambda *a: None) if opts.quiet else (lambda text: print(text, file=stream, flush=True))
    states = {p.id: classify(run_dir(out, p.id), opts.retry_failed) for p in sweep.points}
    todo = [p for p in sweep.points if states[p.id].action in ("fresh", "resume", "retry")]
    res = Outcome(total=len(sweep.points))
    res.skipped = sum(s.action == "skip" for s in states.values())
    res.kept_failed = sum(s.action == "failed" for s in states.values())
    n_resume = sum(states[p.id].action == "resume" for p in todo)
    log.write("session", points=len(sweep.points), todo=len(todo), scheduler=opts.scheduler or "local",
              workers=opts.workers)
    for p in sweep.points:
        if states[p.id].action in ("skip", "failed"):
            log.write("skip", point=p.id, status=states[p.id].status)
    say(f"sweep {sweep.name}: {len(sweep.points)} points; {res.skipped} finished (skipped), "
        f"{res.kept_failed} failed before (kept{'; --retry-failed reruns them' if res.kept_failed else ''}), "
        f"{n_resume} to resume from a checkpoint, {len(todo) - n_resume} to run -> {out}/")
    if not todo:
        return res
    t0 = time.perf_counter()
    with dask_client(opts) as client:
        workers = client.scheduler_info(n_workers=-1)["workers"] if opts.scheduler else None
        where = (f"scheduler {opts.scheduler} ({len(workers)} workers)" if opts.scheduler
                 else f"LocalCluster, {opts.workers} worker process(es) x 1 thread")
        say(f"dask: {where}; dashboard {client.dashboard_link}")
        if workers is not None and not workers:
            say("dask: the scheduler has no workers yet; the points wait until workers join")
        monitor = Monitor()
        client.subscribe_topic(TOPIC, monitor.on_event)
        futures = {}
        for p in todo:
            action = states[p.id].action
            fut = client.submit(run_point, str(sweep.base), p.overrides, str(run_dir(out, p.id).resolve()),
                                "resume" if action == "resume" else "fresh", p.id, opts.threads,
                                key=f"sphkit-point-{p.id}-{log.session}", pure=False, retries=0)
            futures[fut] = p
            log.write("submit", point=p.id, action=action)
        res.submitted = len(futures)
        pending = set(futures)
        last_line = 0.0
        while pending:
            try:
                done, pending = wait(pending, timeout=opts.progress_s, return_when="FIRST_COMPLETED")
            except TimeoutError:
                done = set()
            for fut in done:
                p = futures[fut]
                monitor.done(p.id)
                record = _result(fut, p, out)
                res.records.append(record)
                ok = record["status"] in ("completed", "stopped")
                res.finished += ok
                res.failed += not ok
                log.write("finish", point=p.id, status=record["status"], mode=record.get("mode"),
                          wall_s=record.get("wall_s"), message=record.get("message"),
                          threads=record.get("threads"), numba_threads=record.get("numba_threads"))
                say(f"  point {p.index} [{p.id}] {record['status']}"
                    + (f" ({record['mode']})" if record.get("mode") == "resume" else "")
                    + (f" in {record['wall_s']:.1f} s" if record.get("wall_s") is not None else "")
                    + (f": {record['message']}" if not ok and record.get("message") else ""))
            now = time.perf_counter()
            if pending and (done or now - last_line >= opts.progress_s):
                last_line = now
                running = monitor.snapshot()
                n_done = res.finished + res.failed
                say(f"sweep: {res.skipped + res.finished}/{res.total} done, {len(running)} running, "
                    f"{res.failed + res.kept_failed} failed, {max(len(pending) - len(running), 0)} waiting; "
                    f"{_fmt_eta(_eta(now - t0, n_done, running, len(todo)))}")
    res.wall_s = time.perf_counter() - t0
    say(f"sweep {sweep.name}: {res.skipped + res.finished}/{res.total} finished, "
        f"{res.failed + res.kept_failed} failed or unstable, this session {res.wall_s:.1f} s")
    return res


def _result(fut, point, out: Path) -> dict:
    """The task's record; a task that Dask itself lost (its worker died too often: KilledWorker)
    is recorded failed in the point's directory, so that a restart does not loop on it; one
    lost otherwise (cancelled, scheduler gone) is left for a restart to run again."""
    from distributed.scheduler import KilledWorker
    try:
        return fut.result()
    except KilledWorker as exc:
        from ..runner import mark_failed
        d = run_dir(out, point.id)
        d.mkdir(parents=True, exist_ok=True)
        if not (d / "summary.json").exists():
            mark_failed(d, "sweep point", exc)
        return {"point": point.id, "status": "failed", "mode": "lost", "message": f"KilledWorker: {exc}"}
    except Exception as exc:  # noqa: BLE001  (cancelled, scheduler gone: a restart runs it again)
        return {"point": point.id, "status": "lost", "mode": "lost", "message": f"{type(exc).__name__}: {exc}"}
