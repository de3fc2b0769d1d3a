"""The task a Dask worker runs for one point: the Python API's load_case + Case.run.

It runs in a worker process (a LocalCluster's or a `dask worker`'s), writes the point's run
directory exactly as `sphkit run` would, and reports start and progress as Dask worker events
(topic TOPIC) that the sweep's client turns into its progress line. Numba runs single-threaded
(SPHKIT_THREADS) unless told otherwise, so that workers sharing a machine do not fight over
cores.
"""
from __future__ import annotations

import os
import socket
import time
from pathlib import Path
from typing import Any

TOPIC = "sphkit-sweep"


class _Reporter:
    """Progress callback: a worker event at most every `every_s` seconds."""

    def __init__(self, point_id: str, every_s: float = 1.0):
        self.point_id, self.every_s, self.last = point_id, every_s, 0.0
        try:
            from distributed import get_worker
            self.worker = get_worker()
        except (ImportError, ValueError):  # not inside a Dask worker: nothing to report to
            self.worker = None

    def send(self, **msg) -> None:
        if self.worker is not None:
            self.worker.log_event(TOPIC, {"point": self.point_id, **msg})

    def __call__(self, info) -> None:
        now = time.monotonic()
        if now - self.last >= self.every_s:
            self.last = now
            self.send(event="progress", fraction=info.fraction, step=info.step)


def run_point(base: str, overrides: dict[str, Any], directory: str, action: str, point_id: str,
              threads: int = 1) -> dict:
    """Run (action 'fresh'/'retry') or resume (action 'resume') one point into `directory`.

    Returns a small record; the full result is the directory's summary.json. An error in the
    run is caught and returned as status 'failed' (the runner has marked the directory so)."""
    os.environ["SPHKIT_THREADS"] = str(threads)
    from ..checkpoint import CheckpointError
    from ..runs import load_case
    from .state import read_summary

    report = _Reporter(point_id)
    report.send(event="start", action=action, host=socket.gethostname(), pid=os.getpid())
    t0 = time.perf_counter()
    mode, note = action, ""
    try:
        case = load_case(base, overrides)
        if action == "resume":
            try:
                case.run(directory, resume=True, progress=report)
            except CheckpointError as exc:  # unusable checkpoint: start again
                mode, note = "fresh", f"checkpoint not used ({exc})"
                case.run(directory, overwrite=True, progress=report)
        else:
            case.run(directory, overwrite=True, progress=report)
    except Exception as exc:  # noqa: BLE001  (the sweep goes on; the point is recorded failed)
        summary = read_summary(Path(directory)) or {}
        return {"point": point_id, "status": summary.get("status", "failed"), "mode": mode,
                "message": f"{type(exc).__name__}: {exc}", "task_s": time.perf_counter() - t0}
    import numba
    summary = read_summary(Path(directory)) or {}
    return {"point": point_id, "status": summary.get("status", "unknown"), "mode": mode,
            "message": note or summary.get("message", ""), "wall_s": summary.get("wall_s"),
            "task_s": time.perf_counter() - t0, "threads": summary.get("threads"),
            "numba_threads": numba.config.NUMBA_NUM_THREADS}
