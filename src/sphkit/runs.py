"""The Python API for scripts and notebooks: load a case, run it, open a finished run.

    import sphkit
    case = sphkit.load_case("cases/stefan.yaml", {"resolution.nx": 35})
    run = case.run("runs/stefan_35", overwrite=True, progress=lambda p: None)
    run = sphkit.open_run("runs/stefan_35")
    run.metrics["stefan_flux"]["error"], run.series("stefan_flux")["flux"], run.snapshot(-1)["x"]

The command line uses the same pieces (`sphkit.case`, `sphkit.plan`, `sphkit.runner`).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import h5py
import numpy as np
import yaml

from .case import load_raw, validate_case
from .plan import Plan, format_plan, make_plan


@dataclass(frozen=True)
class ProgressInfo:
    """What a progress callback receives after every step."""

    step: int
    t: float
    t_end: float
    dt: float
    particles: int

    @property
    def fraction(self) -> float:
        return self.t / self.t_end if self.t_end > 0 else 1.0


def _override_text(key: str, value: Any) -> str:
    return f"{key}={value if isinstance(value, str) else yaml.safe_dump(value, default_flow_style=True).strip()}"


@dataclass
class Case:
    """A validated case and its plan (what `sphkit check` prints)."""

    path: Path
    overrides: tuple[str, ...]
    plan: Plan

    @property
    def plan_text(self) -> str:
        return format_plan(self.plan)

    def run(self, out: str | Path, overwrite: bool = False, resume: bool = False,
            progress: Callable[[ProgressInfo], None] | None = None, quiet: bool = True) -> "Run":
        """Run to the end time into `out` (as `sphkit run`); `progress` is called after each step."""
        from .runner import run_plan
        res = run_plan(self.plan, Path(out), overwrite=overwrite, quiet=quiet, resume=resume, callback=progress)
        return open_run(res.out_dir)


def load_case(path: str | Path, overrides: dict[str, Any] | list[str] | None = None) -> Case:
    """Read and validate a case file with `--set`-style overrides ({"resolution.nx": 50} or
    ["resolution.nx=50"]); errors are `sphkit.case.CaseError` naming the field."""
    if isinstance(overrides, dict):
        sets = [_override_text(k, v) for k, v in overrides.items()]
    else:
        sets = list(overrides or [])
    raw = load_raw(path, sets)
    case, offers, _ = validate_case(raw, base_dir=Path(path).parent)
    return Case(Path(path), tuple(sets), make_plan(case, offers))


@dataclass
class Run:
    """A run directory: summary, metrics, probe time series and snapshots as numpy arrays."""

    path: Path

    @property
    def summary(self) -> dict:
        return json.loads((self.path / "summary.json").read_text())

    @property
    def status(self) -> str:
        return self.summary.get("status", "unknown")

    @property
    def metrics(self) -> dict:
        return self.summary.get("metrics", {})

    @property
    def case(self) -> dict:
        """The resolved case this run used (defaults and overrides included)."""
        with h5py.File(self.path / "result.h5") as f:
            return json.loads(f.attrs["case"])

    @property
    def phase_names(self) -> list[str]:
        """Names of the phases in the order the particle field `phase` indexes them."""
        with h5py.File(self.path / "result.h5") as f:
            if "phase_names" in f.attrs:
                return json.loads(f.attrs["phase_names"])
        return list(self.summary.get("phase_names") or self.case["phases"])

    def series(self, probe: str) -> dict[str, np.ndarray]:
        """A probe's time series ({name: array})."""
        with h5py.File(self.path / "result.h5") as f:
            if "series" not in f or probe not in f["series"]:
                have = sorted(f["series"]) if "series" in f else []
                raise KeyError(f"no series {probe!r} in {self.path}/result.h5; it has {have}")
            g = f["series"][probe]
            return {k: g[k][()] for k in g}

    @property
    def snapshots(self) -> list[tuple[float, int]]:
        """(time, step) of every snapshot, in order."""
        with h5py.File(self.path / "result.h5") as f:
            g = f["snapshots"]
            return [(float(g[k].attrs["time"]), int(g[k].attrs["step"])) for k in sorted(g)]

    def snapshot(self, index: int = -1) -> dict[str, np.ndarray]:
        """Every field of one snapshot (particles sorted by id), plus 'time' and 'step'."""
        with h5py.File(self.path / "result.h5") as f:
            g = f["snapshots"]
            name = sorted(g)[index]
            s = g[name]
            return {"time": float(s.attrs["time"]), "step": int(s.attrs["step"]), **{k: s[k][()] for k in s}}

    def compression(self, phase: str, link: float = 1.5) -> dict[str, float]:
        """How far one phase's body strayed over the snapshots. The body is the phase's main piece
        (its mobile particles joined by pairs closer than `link` dx, as the impact classifier
        splits them): a detached particle's density says nothing about the liquid's compression,
        and at 16 per D the 99th percentile of all the liquid is decided by its two worst
        particles. Returned: `rho_p99`, the body's 99th percentile of |rho/rho_0 - 1| at the worst
        snapshot (rho_0 the phase's median density in the first snapshot that has it: its start
        at p0, not the reference density), `rho_max`, its single worst particle, `below_zero`,
        its largest share below zero absolute pressure, and `detached_rho_max`, the worst
        particle outside it (nan when nothing ever detached)."""
        k = self.phase_names.index(phase)
        dx = float(self.summary["dx"])
        rho0 = None
        out = {"rho_p99": 0.0, "rho_max": 0.0, "below_zero": 0.0, "detached_rho_max": float("nan")}
        for i in range(len(self.snapshots)):
            s = self.snapshot(i)
            sel = (s["phase"] == k) & (s["mobile"] == 1)
            if not sel.any():
                continue
            if rho0 is None:
                rho0 = float(np.median(s["rho"][sel]))
            body = main_piece(s["x"][sel], s["m"][sel], link * dx)
            dev = np.abs(s["rho"][sel] / rho0 - 1.0)
            out["rho_p99"] = max(out["rho_p99"], float(np.percentile(dev[body], 99)))
            out["rho_max"] = max(out["rho_max"], float(dev[body].max()))
            out["below_zero"] = max(out["below_zero"], float(np.mean(s["p"][sel][body] < 0.0)))
            if not body.all():
                out["detached_rho_max"] = float(np.nanmax([out["detached_rho_max"], dev[~body].max()]))
        return out


def main_piece(x: np.ndarray, m: np.ndarray, link: float) -> np.ndarray:
    """Mask of the heaviest connected set of points (chains of pairs closer than `link`; not
    across periodic edges), as the impact classifier's main piece."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree
    pairs = cKDTree(x).query_pairs(link, output_type="ndarray")
    n = len(x)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    return label == np.argmax(np.bincount(label, weights=m))


def open_run(path: str | Path) -> Run:
    """A finished (or failed, or checkpointed) run directory."""
    path = Path(path)
    if not (path / "summary.json").exists() and not (path / "result.h5").exists():
        raise FileNotFoundError(f"{path} holds no sphkit run (no summary.json or result.h5)")
    return Run(path)
