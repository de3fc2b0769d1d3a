"""What a sweep's output directory says about each point, and the sweep's event log.

OUT/points/<id>/ is an ordinary run directory. Its summary.json status decides what a
(re)started sweep does with the point:

- `completed` or `stopped` (time.max_steps reached): finished, never rerun;
- `failed` or `unstable`: recorded as such, rerun only with `--retry-failed`;
- no summary.json but a checkpoint.pkl: interrupted, resumed from the checkpoint;
- nothing usable (absent, or killed before its first checkpoint): run from the start.

OUT/log.jsonl gets one line per event (session start, submit, finish, skip) so that a test or a
person can check that every point ran exactly once across restarts.
"""
from __future__ import annotations

import fcntl
import json
import os
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from .. import checkpoint

FINISHED = ("completed", "stopped")
FAILED = ("failed", "unstable")


@dataclass(frozen=True)
class PointState:
    """`action`: 'skip' (finished), 'failed' (kept), 'resume', 'fresh' or 'retry'."""

    action: str
    status: str | None


def run_dir(out: Path, point_id: str) -> Path:
    return Path(out) / "points" / point_id


def read_summary(directory: Path) -> dict | None:
    try:
        data = json.loads((Path(directory) / "summary.json").read_text())
        return data if isinstance(data, dict) else None
    except (OSError, ValueError):
        return None


def classify(directory: Path, retry_failed: bool = False) -> PointState:
    summary = read_summary(directory)
    status = summary.get("status") if summary else None
    if status in FINISHED:
        return PointState("skip", status)
    if status in FAILED:
        return PointState("retry" if retry_failed else "failed", status)
    if (Path(directory) / checkpoint.NAME).exists():
        return PointState("resume", status)
    return PointState("fresh", status)


class EventLog:
    """Appends JSON lines to OUT/log.jsonl (one open/append/close per event: a kill loses nothing
    already written)."""

    def __init__(self, out: Path):
        self.path = Path(out) / "log.jsonl"
        self.session = f"{os.getpid()}-{int(time.time())}"

    def write(self, event: str, **fields) -> None:
        line = json.dumps({"time": time.time(), "session": self.session, "event": event, **fields},
                          default=str)
        with open(self.path, "a") as f:
            f.write(line + "\n")


def read_log(out: Path) -> list[dict]:
    path = Path(out) / "log.jsonl"
    if not path.exists():
        return []
    return [json.loads(l) for l in path.read_text().splitlines() if l.strip()]


def run_case_json(directory: Path) -> str | None:
    """The resolved case a run directory's result.h5 was written for, or None."""
    import h5py
    try:
        with h5py.File(Path(directory) / "result.h5", "r") as f:
            value = f.attrs.get("case")
    except OSError:
        return None
    return value.decode() if isinstance(value, bytes) else value


class Busy(Exception):
    """Another sweep session writes into the same OUT."""


@contextmanager
def sweep_lock(out: Path):
    """Hold OUT/.sweep.lock (flock) for a session: two sweeps into one OUT would run points
    twice. The lock goes with the process, SIGKILL included."""
    path = Path(out) / ".sweep.lock"
    f = open(path, "a+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.seek(0)
        holder = f.read().strip() or "?"
        f.close()
        raise Busy(f"another sweep (pid {holder}) is running into {out}/; wait for it or choose another --out") from None
    try:
        f.seek(0)
        f.truncate()
        f.write(str(os.getpid()))
        f.flush()
        yield
    finally:
        f.close()
