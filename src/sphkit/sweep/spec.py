"""The sweep file: a base case and the points to run, validated before anything runs.

A sweep file names a `base` case (relative to the sweep file), common overrides `set`, and the
points: `points` (a list of override mappings, e.g. keys that vary together) and/or `grid`
(override key -> values, their cartesian product). With both, every point is combined with
every grid combination. Overrides use `sphkit run --set` keys (`bodies.1.velocity.1`).

Each point gets a stable id from its overrides (a readable slug and a hash of the base path and
every override it runs with), so a restarted sweep maps its points to the same directories.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ..case import CaseError, format_errors, read_mapping


class SweepError(Exception):
    """A sweep file or one of its points that cannot be run; the message names the field."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class MapPlot(_Strict):
    x: str = Field(description="map's x axis: a swept key or a metric column (metric.weber)")
    y: str = Field(description="map's y axis: a swept key or a metric column")
    marker: str = Field("outcome", description="table column that picks the marker (default: the "
                                               "`outcome` metric, else the run status)")


class Plots(_Strict):
    map: MapPlot | None = Field(None, description="the regime map: a marker per outcome on two swept keys")
    metrics: list[str] | None = Field(None, description="metrics to plot against `against` (default: all numeric)")
    against: str | None = Field(None, description="swept key on the x axis of the metric plots (default: the first)")


class SweepFile(_Strict):
    name: str | None = Field(None, description="sweep name (default: the file's stem)")
    base: str = Field(description="base case file, relative to the sweep file")
    set: dict[str, Any] = Field(default_factory=dict, description="overrides common to every point")
    grid: dict[str, list[Any]] | None = Field(None, description="override key -> values: their cartesian product")
    points: list[dict[str, Any]] | None = Field(None, description="explicit points: override mappings")
    plots: Plots = Field(default_factory=Plots, description="what `sphkit sweep` plots from the table")

    @model_validator(mode="after")
    def _check(self):
        if not self.grid and not self.points:
            raise ValueError("give `grid` (key: [values]) or `points` ([{key: value}]), or both")
        for key, values in (self.grid or {}).items():
            if not values:
                raise ValueError(f"grid.{key}: empty list of values")
        for i, p in enumerate(self.points or []):
            if not p:
                raise ValueError(f"points.{i}: empty point (no overrides)")
        return self


@dataclass(frozen=True)
class Point:
    """One run of the sweep: its index, id and the overrides that vary (`swept`) plus the common ones."""

    index: int
    id: str
    swept: dict[str, Any]
    overrides: dict[str, Any]

    def label(self) -> str:
        return ", ".join(f"{k}={_text(v)}" for k, v in self.swept.items())


@dataclass
class Sweep:
    """A loaded sweep file: where it is, its validated content and its points."""

    path: Path
    spec: SweepFile
    base: Path
    points: list[Point] = field(default_factory=list)

    @property
    def name(self) -> str:
        return self.spec.name or self.path.stem

    @property
    def keys(self) -> list[str]:
        """The swept keys in order of appearance (the table's override columns)."""
        seen: dict[str, None] = {}
        for p in self.points:
            seen.update(dict.fromkeys(p.swept))
        return list(seen)


def _text(value: Any) -> str:
    """A value as `--set` would take it (JSON is YAML)."""
    return value if isinstance(value, str) else json.dumps(value)


def _slug(swept: dict[str, Any], limit: int = 60) -> str:
    """A readable part of a point id: the last name of each key and its value."""
    parts = []
    for key, value in swept.items():
        names = [k for k in key.split(".") if not k.isdigit()]
        tail = key.split(".")[-1]
        short = (names[-1] if names else "k") + (tail if tail.isdigit() else "")
        parts.append(f"{short}{_text(value)}")
    slug = re.sub(r"[^A-Za-z0-9.+-]+", "_", "-".join(parts)).strip("_")
    return slug[:limit].rstrip("_-.") or "point"


def point_id(base: str, overrides: dict[str, Any], swept: dict[str, Any]) -> str:
    """Stable id: slug of the swept values + 10 hex digits of a hash of the base and all overrides."""
    text = json.dumps({"base": base, "overrides": overrides}, sort_keys=True, default=str)
    return f"{_slug(swept)}-{hashlib.sha1(text.encode()).hexdigest()[:10]}"


def expand(spec: SweepFile) -> list[Point]:
    """Every point: each explicit point combined with each grid combination, in file order."""
    explicit = spec.points or [{}]
    keys = list(spec.grid or {})
    combos = [dict(zip(keys, vals)) for vals in itertools.product(*(spec.grid or {}).values())] or [{}]
    points, ids = [], set()
    for p in explicit:
        for combo in combos:
            swept = {**p, **combo}
            overrides = {**spec.set, **swept}
            pid = point_id(spec.base, overrides, swept)
            if pid in ids:
                raise SweepError(f"point {len(points)} ({', '.join(f'{k}={_text(v)}' for k, v in swept.items())}) "
                                 "repeats an earlier point")
            ids.add(pid)
            points.append(Point(len(points), pid, swept, overrides))
    return points


def load_sweep(path: str | Path) -> Sweep:
    """Read and validate a sweep file (not its cases: see `check_points`)."""
    path = Path(path)
    raw = read_mapping(path, "sweep", "(base, set, grid/points, ...)", SweepError)
    try:
        spec = SweepFile.model_validate(raw)
    except ValidationError as exc:
        text = format_errors(exc, SweepFile).replace("invalid case:", f"invalid sweep {path}:", 1)
        raise SweepError(text.replace("  : Value error, ", "  ")) from None  # the whole-file checks
    base = (path.parent / spec.base).resolve()
    if not base.exists():
        raise SweepError(f"base: case file {str(base)!r} does not exist (relative to {path.parent}/)")
    sweep = Sweep(path, spec, base, expand(spec))
    for where, key in _plot_keys(spec):
        if key not in sweep.keys and not key.startswith("metric."):
            raise SweepError(f"{where}: {key!r} is neither a swept key nor a metric column (metric.<name>); "
                             f"swept: {', '.join(sweep.keys)}")
    return sweep


def _plot_keys(spec: SweepFile) -> list[tuple[str, str]]:
    out = []
    if spec.plots.map:
        out += [("plots.map.x", spec.plots.map.x), ("plots.map.y", spec.plots.map.y)]
    if spec.plots.against:
        out.append(("plots.against", spec.plots.against))
    return out


def check_points(sweep: Sweep, limit: int = 10) -> list:
    """Validate every point's case (as `sphkit check` would) before anything runs; raises
    SweepError naming each bad point, its overrides and the field. Returns the loaded cases."""
    from ..runs import load_case
    cases, bad = [], []
    for p in sweep.points:
        try:
            cases.append(load_case(sweep.base, p.overrides))
        except (CaseError, ValueError) as exc:
            lines = str(exc).splitlines()
            head = lines[0] if lines and not lines[0].startswith("invalid case") else "invalid case:"
            text = f"point {p.index} ({p.label()}): {head}" + "".join(f"\n  {l}" for l in lines[1:])
            bad.append(text)
    if bad:
        shown = bad[:limit] + ([f"... and {len(bad) - limit} more points"] if len(bad) > limit else [])
        raise SweepError(f"{len(bad)} of {len(sweep.points)} points of {sweep.path} are invalid "
                         "(nothing was run):\n" + "\n".join(shown))
    return cases
