"""The sweep's results table, read from the points' summary.json files (so it can be rebuilt
from OUT alone): one row per point, one column per swept key, status, outcome, cost and every
metric's value (`metric.<name>`).

CSV always (the csv module); Parquet too when pandas and pyarrow are installed. Metrics may be
strings (an `outcome` probe writes e.g. "deposition"): a column that holds any string is written
as text throughout, so Parquet never sees a column of mixed types.
"""
from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Any

from .spec import Sweep
from .state import read_summary, run_dir

FIXED = ["point", "index"]
COST = ["status", "outcome", "wall_s", "compile_s", "particles", "steps", "particle_steps", "message"]


def _cell(value: Any) -> Any:
    """Lists and mappings (a swept velocity vector) as JSON text; everything else as is."""
    return json.dumps(value) if isinstance(value, (list, dict)) else value


def _metric_value(entry: Any) -> Any:
    return entry.get("value") if isinstance(entry, dict) else entry


def collect(sweep: Sweep, out: Path) -> tuple[list[str], list[dict]]:
    """(columns, rows) of every point of the sweep, run or not."""
    rows, metric_names = [], {}
    for p in sweep.points:
        s = read_summary(run_dir(out, p.id)) or {}
        metrics = s.get("metrics") or {}
        outcome = s.get("outcome", _metric_value(metrics.get("outcome")))
        particles, steps = s.get("particles"), s.get("steps")
        row = {"point": p.id, "index": p.index, **{k: _cell(p.swept.get(k)) for k in sweep.keys},
               "status": s.get("status", "not run"), "outcome": outcome, "wall_s": s.get("wall_s"),
               "compile_s": s.get("compile_s"), "particles": particles, "steps": steps,
               "particle_steps": particles * steps if particles is not None and steps is not None else None,
               "message": s.get("message") or None}
        for name, entry in metrics.items():
            if name == "outcome":
                continue
            metric_names[name] = None
            row[f"metric.{name}"] = _cell(_metric_value(entry))
        rows.append(row)
    columns = FIXED + sweep.keys + COST + [f"metric.{n}" for n in metric_names]
    for row in rows:
        for c in columns:
            row.setdefault(c, None)
    return columns, _uniform(columns, rows)


def _uniform(columns: list[str], rows: list[dict]) -> list[dict]:
    """A column with any string value becomes text throughout (None stays missing)."""
    for c in columns:
        values = [r[c] for r in rows if r[c] is not None]
        if any(isinstance(v, str) for v in values) and not all(isinstance(v, str) for v in values):
            for r in rows:
                if r[c] is not None:
                    r[c] = str(r[c])
    return rows


def _replace(path: Path, write) -> None:
    """Write through a temporary file and rename: a kill never leaves half a table."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    write(tmp)
    os.replace(tmp, path)


def write_table(columns: list[str], rows: list[dict], out: Path) -> list[Path]:
    """OUT/results.csv, and OUT/results.parquet when pandas + pyarrow are there."""
    out = Path(out)
    csv_path = out / "results.csv"

    def write_csv(tmp: Path) -> None:
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=columns)
            w.writeheader()
            for r in rows:
                w.writerow({c: ("" if r[c] is None else r[c]) for c in columns})
    _replace(csv_path, write_csv)
    written = [csv_path]
    try:
        import pandas as pd
        import pyarrow  # noqa: F401
    except ImportError:
        return written
    frame = pd.DataFrame(rows, columns=columns)
    _replace(out / "results.parquet", lambda tmp: frame.to_parquet(tmp, index=False))
    written.append(out / "results.parquet")
    return written


def read_csv(path: Path) -> list[dict]:
    """The table back as dicts of text (for tests and reports without pandas)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
