"""Table and plots of a sweep, rebuilt from OUT at any time (`sphkit sweep SWEEP --collect-only`).

- OUT/plots/regime_map.png: one marker per outcome value (the `outcome` metric; the run status
  where a point has none or did not finish) on two swept keys;
- OUT/plots/metric_<name>.png: each numeric metric against one swept key, one line per
  combination of the other swept keys.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from .spec import Sweep
from .table import collect, write_table

MARKERS = "osD^v<>pPhX*"


def _number(v: Any) -> float | None:
    if isinstance(v, bool) or v is None:
        return None
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def _axis(values: list[Any]) -> tuple[list[float], list[str] | None, bool]:
    """Positions on an axis: the numbers themselves (log scale when positive over >= 20x), or
    categories in order of appearance."""
    nums = [_number(v) for v in values]
    if all(n is not None for n in nums):
        pos = [n for n in nums if n > 0]
        log = len(pos) == len(nums) and max(pos) >= 20 * min(pos)
        return nums, None, log
    cats = list(dict.fromkeys(str(v) for v in values))
    return [float(cats.index(str(v))) for v in values], cats, False


def _marker_of(row: dict, marker: str) -> str:
    if row.get("status") not in ("completed", "stopped"):
        return str(row.get("status"))
    value = row.get(marker)
    return str(value) if value not in (None, "") else str(row.get("status"))


def regime_map(rows: list[dict], x: str, y: str, marker: str, path: Path, title: str) -> Path:
    """A marker per outcome value at each point's (x, y)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = [r for r in rows if r.get(x) not in (None, "") and r.get(y) not in (None, "")]
    xs, xcats, xlog = _axis([r[x] for r in rows])
    ys, ycats, ylog = _axis([r[y] for r in rows])
    kinds = list(dict.fromkeys(_marker_of(r, marker) for r in rows))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for i, kind in enumerate(kinds):
        sel = [j for j, r in enumerate(rows) if _marker_of(r, marker) == kind]
        failed = kind in ("failed", "unstable", "not run")
        ax.scatter([xs[j] for j in sel], [ys[j] for j in sel], s=70, label=kind,
                   marker="x" if failed else MARKERS[i % len(MARKERS)],
                   color="grey" if failed else None)
    for cats, log, setter, ticks in ((xcats, xlog, ax.set_xscale, ax.set_xticks),
                                     (ycats, ylog, ax.set_yscale, ax.set_yticks)):
        if log:
            setter("log")
        if cats:
            ticks(range(len(cats)), cats)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(f"{title}: {marker} per point")
    ax.legend(title=marker, fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def metric_plot(rows: list[dict], metric: str, against: str, others: list[str], path: Path,
                title: str) -> Path | None:
    """One numeric metric against one swept key; a line per combination of the other keys."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    col = f"metric.{metric}"
    pts = [r for r in rows if _number(r.get(col)) is not None]
    if not pts:
        return None
    xs, cats, log = _axis([r[against] for r in pts])
    groups: dict[str, list[int]] = {}
    for j, r in enumerate(pts):
        groups.setdefault(", ".join(f"{k}={r[k]}" for k in others), []).append(j)
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, idx in groups.items():
        idx.sort(key=lambda j: xs[j])
        ax.plot([xs[j] for j in idx], [_number(pts[j][col]) for j in idx], "o-", label=label or None)
    if log:
        ax.set_xscale("log")
    if cats:
        ax.set_xticks(range(len(cats)), cats)
    ax.set_xlabel(against)
    ax.set_ylabel(metric)
    ax.set_title(f"{title}: {metric}")
    if len(groups) > 1:
        ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def report(sweep: Sweep, out: Path, map_x: str | None = None, map_y: str | None = None,
           marker: str | None = None) -> list[Path]:
    """Write the table and every plot into OUT; returns the files written."""
    out = Path(out)
    columns, rows = collect(sweep, out)
    written = write_table(columns, rows, out)
    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    keys = sweep.keys
    cfg = sweep.spec.plots
    x = map_x or (cfg.map.x if cfg.map else None) or (keys[0] if len(keys) >= 2 else None)
    y = map_y or (cfg.map.y if cfg.map else None) or (keys[1] if len(keys) >= 2 else None)
    for flag, key in (("--map-x", x), ("--map-y", y)):
        if key is not None and key not in keys and not key.startswith("metric."):
            from .spec import SweepError
            raise SweepError(f"{flag}: {key!r} is neither a swept key nor a metric column (metric.<name>); "
                             f"swept: {', '.join(keys)}")
    mark = marker or (cfg.map.marker if cfg.map else "outcome")
    if x and y and all(any(_number(r.get(k)) is not None or r.get(k) not in (None, "") for r in rows)
                       for k in (x, y)):  # a metric axis needs at least one finished point
        written.append(regime_map(rows, x, y, mark, plots / "regime_map.png", sweep.name))
    against = cfg.against or keys[0]
    names = cfg.metrics or [c[len("metric."):] for c in columns if c.startswith("metric.")]
    others = [k for k in keys if k != against]
    for name in names:
        p = metric_plot(rows, name, against, others, plots / f"metric_{name}.png", sweep.name)
        if p is not None:
            written.append(p)
    return written
