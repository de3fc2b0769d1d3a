"""This checkout against a baseline sphkit on the same machine: throughput and compile time.

    python3 benchmarks/compare_versions.py --baseline-python /path/to/venv/bin/python

The baseline is another sphkit installed in its own virtual environment (for the pair-terms
change: commit 5afae0d, `git worktree add /tmp/old 5afae0d && python3 -m venv /tmp/oldvenv &&
/tmp/oldvenv/bin/pip install -e /tmp/old`). Each case runs in a fresh process per version,
twice: first with empty numba and loop caches (cold: compile time), then warm; the warm run's
loop time and particle-steps/s are compared. Writes docs/bench/versions.json.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = {
    "dam_break a/33, T <= 2.2": ("dam_break.yaml", ["resolution.dx=0.00438", "time.t_end=0.1907"]),
    "taylor_green nx=100, 400 steps": ("taylor_green.yaml", ["resolution.nx=100", "time.max_steps=400"]),
    "square_drop nx=71, 1500 steps": ("square_drop.yaml", ["resolution.nx=71", "time.max_steps=1500"]),
    "drop_impact (main job), 3000 steps": ("drop_impact.yaml", ["time.max_steps=3000"]),
}


def run(python: str, case: str, sets: list[str], env: dict) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [python, "-m", "sphkit.cli", "run", str(ROOT / "cases" / case), "--out", tmp + "/r",
               "--quiet", "--set", "output.pictures=0", "--set", "output.snapshots=1"]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, env=env, check=True, capture_output=True, cwd=tmp)
        s = json.loads(Path(tmp, "r", "summary.json").read_text())
    return {k: s.get(k) for k in ("particles", "steps", "wall_s", "setup_s", "compile_s", "loop_s",
                                  "particle_steps_per_s", "threads")}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--baseline-python", required=True)
    p.add_argument("--baseline-name", default="5afae0d (before pair terms)")
    args = p.parse_args()
    versions = {"this checkout": sys.executable, args.baseline_name: args.baseline_python}
    out = {}
    for label, (case, sets) in CASES.items():
        out[label] = {}
        for vname, python in versions.items():
            with tempfile.TemporaryDirectory() as cache:
                env = dict(os.environ, NUMBA_CACHE_DIR=cache + "/numba", SPHKIT_CACHE_DIR=cache + "/loops")
                cold = run(python, case, sets, env)
                warm = run(python, case, sets, env)
            out[label][vname] = {"cold": cold, "warm": warm}
            print(label, vname, json.dumps(out[label][vname]), flush=True)
    path = ROOT / "docs" / "bench" / "versions.json"
    path.write_text(json.dumps(out, indent=2) + "\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
