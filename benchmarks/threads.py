"""Throughput alone and beside one competing CPU-bound process, across sizes and thread settings.

    python3 benchmarks/threads.py [--steps 300]      # writes docs/bench/threads.json

Each point is `sphkit run cases/dam_break.yaml` for a fixed number of steps in a fresh
process (numba cache warm), read from summary.json as particle-steps per second over the
loop (first step, which loads the kernels, excluded). The competitor is a Python busy loop
started before the run and killed after it. Settings:

* `2 threads` — numba's OpenMP layer as it comes;
* `2 threads, passive` — OMP_WAIT_POLICY=PASSIVE (threads sleep at once after a region);
* `1 thread` — NUMBA_NUM_THREADS=1;
* `auto` — what sphkit chooses by itself: sphkit.threads.Tuner, which times the steps and
  tries the other thread count every 2 s, keeping the one with the shorter mean step.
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
SIZES = {"a/20": 0.0073, "a/33": 0.00438, "a/66": 0.00219, "a/120": 0.0012167}
SETTINGS = {
    "2 threads": {"SPHKIT_THREADS": "2"},
    "2 threads, passive": {"SPHKIT_THREADS": "2", "OMP_WAIT_POLICY": "PASSIVE"},
    "1 thread": {"SPHKIT_THREADS": "1"},
    "auto": {},
}


def one(dx: float, steps: int, env_extra: dict, competitor: bool) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("SPHKIT_THREADS", "OMP_WAIT_POLICY",
                                                               "NUMBA_NUM_THREADS")}
    env.update(env_extra)
    busy = None
    if competitor:
        busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        with tempfile.TemporaryDirectory() as tmp:
            cmd = [sys.executable, "-m", "sphkit.cli", "run", str(ROOT / "cases" / "dam_break.yaml"),
                   "--out", tmp + "/run", "--quiet", "--set", f"resolution.dx={dx}",
                   "--set", f"time.max_steps={steps}", "--set", "output.pictures=0",
                   "--set", "output.snapshots=1"]
            subprocess.run(cmd, env=env, check=True, capture_output=True)
            s = json.loads(Path(tmp, "run", "summary.json").read_text())
    finally:
        if busy is not None:
            busy.kill()
            busy.wait()
    return {"particles": s["particles"], "steps_per_s": (s["steps"] - 1) / s["loop_s"],
            "particle_steps_per_s": s["particle_steps_per_s"], "threads": s.get("threads")}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--settings", nargs="+", choices=list(SETTINGS), default=list(SETTINGS),
                   help="rerun only these; the other rows of docs/bench/threads.json are kept")
    args = p.parse_args()
    path = ROOT / "docs" / "bench" / "threads.json"
    kept = []
    if path.exists() and set(args.settings) != set(SETTINGS):
        kept = [r for r in json.loads(path.read_text())["rows"] if r["setting"] not in args.settings]
    one(SIZES["a/20"], 5, {}, False)  # warm the numba cache
    rows = []
    for size, dx in SIZES.items():
        for name, env in SETTINGS.items():
            if name not in args.settings:
                continue
            alone = one(dx, args.steps, env, False)
            busy = one(dx, args.steps, env, True)
            row = {"size": size, "dx": dx, "setting": name, "particles": alone["particles"],
                   "threads_used": alone["threads"],
                   "alone_steps_per_s": alone["steps_per_s"], "busy_steps_per_s": busy["steps_per_s"],
                   "slowdown": alone["steps_per_s"] / busy["steps_per_s"]}
            rows.append(row)
            print(json.dumps(row), flush=True)
    order = {(s, n): i for i, (s, n) in enumerate((s, n) for s in SIZES for n in SETTINGS)}
    rows = sorted(kept + rows, key=lambda r: order[(r["size"], r["setting"])])
    path.write_text(json.dumps({"steps": args.steps, "rows": rows}, indent=2) + "\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
