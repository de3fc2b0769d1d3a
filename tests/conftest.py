"""Shared helpers: build cases in memory, run them into tmp directories."""
from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.spatial import cKDTree

from sphkit.case import load_raw, validate_case
from sphkit.plan import make_plan
from sphkit.runner import run_plan

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


def case_from(raw: dict, base_dir: Path | None = None):
    case, offers, _ = validate_case(copy.deepcopy(raw), base_dir=base_dir)
    return make_plan(case, offers)


def run_raw(raw: dict, out: Path, base_dir: Path | None = None):
    return run_plan(case_from(raw, base_dir), out, quiet=True)


def run_case_file(name: str, out: Path, *sets: str):
    """Run cases/<name> with --set style overrides, without pictures."""
    return run_raw(load_raw(CASES / name, ["output.pictures=0", *sets]), out)


@pytest.fixture
def case_raw():
    """Load a case file from cases/ as a raw mapping, with optional dotted overrides."""
    def load(name: str, **overrides):
        sets = [f"{k.replace('__', '.')}={yaml.safe_dump(v, default_flow_style=True).strip()}"
                for k, v in overrides.items()]
        return load_raw(CASES / name, sets)
    return load


def still_water(n: int = 12, **physics) -> dict:
    """A small isothermal single-phase box of water at rest in a closed tank, with gravity."""
    L = 0.1
    return {
        "name": "still_water", "dimension": 2,
        "domain": {"lo": [0, 0], "hi": [L, L]},
        "resolution": {"nx": n, "kernel": "cubic_spline"},
        "gravity": [0, -9.81],
        "phases": {"water": {"rho0": 1000.0, "mu": 1e-3}},
        "bodies": [
            {"shape": "box", "lo": [0, 0], "hi": [L, L / 2], "phase": "water",
             "pressure": f"1000*9.81*({L / 2} - y)", "temperature": 300.0},
            {"shape": "container", "role": "wall", "lo": [0, 0], "hi": [L, L], "open_sides": ["top"]},
        ],
        "physics": physics,
        "time": {"t_end": 0.01},
        "output": {"snapshots": 2, "pictures": 0},
    }


def periodic_box(n: int = 10) -> dict:
    """A uniform periodic box of fluid at rest with the user plugin push_plugin.py named."""
    return {
        "name": "push_box", "dimension": 2,
        "domain": {"lo": [0, 0], "hi": [1, 1], "periodic": [True, True]},
        "resolution": {"nx": n, "kernel": "cubic_spline"},
        "phases": {"fluid": {"rho0": 1.0, "sound_speed": 10.0}},
        "bodies": [{"shape": "box", "lo": [0, 0], "hi": [1, 1], "phase": "fluid"}],
        "plugins": ["push_plugin.py"],
        "physics": {"push": {"acceleration": 3.0}},
        "time": {"t_end": 0.05},
        "output": {"snapshots": 1, "pictures": 0},
    }


def pair_list(x: np.ndarray, radius: float):
    """CSR pair list (offsets, idx, r) of every pair closer than radius, both directions."""
    tree = cKDTree(x)
    rows: list[list[int]] = [[] for _ in range(len(x))]
    for a, b in tree.query_pairs(radius):
        rows[a].append(b)
        rows[b].append(a)
    offsets = np.zeros(len(x) + 1, np.int64)
    offsets[1:] = np.cumsum([len(r) for r in rows])
    idx = np.array([b for r in rows for b in sorted(r)], np.int64)
    a_of = np.repeat(np.arange(len(x)), np.diff(offsets))
    r = np.linalg.norm(x[a_of] - x[idx], axis=1) if idx.size else np.zeros(0)
    return offsets, idx, r
