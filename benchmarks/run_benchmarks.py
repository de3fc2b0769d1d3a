"""Speed-versus-error benchmarks of sphkit, side by side with PySPH 1.0b2 on the same machine.

    python3 benchmarks/run_benchmarks.py                 # every section
    python3 benchmarks/run_benchmarks.py taylor_green    # one section; the others are kept

Each section stores its raw numbers in docs/bench/<section>.json and a figure in docs/;
docs/benchmarks.md is rebuilt from all stored sections. PySPH is installed from PyPI into
benchmarks/.pysph-venv on first use (`pip install pysph==1.0b2 matplotlib`, a few minutes).
sphkit's numba kernels are compiled (or loaded from cache) by a warm-up run first, and
PySPH's generated code by a short warm-up run per scheme, so wall times exclude compilation;
sphkit's compile time is reported apart.
"""
from __future__ import annotations

import argparse
import glob
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
STORE = DOCS / "bench"
WORK = ROOT / "benchmarks" / "work"
VENV = ROOT / "benchmarks" / ".pysph-venv"
PYSPH_PY = VENV / "bin" / "python"

sys.path.insert(0, str(ROOT / "benchmarks"))
import sections  # noqa: E402  (the per-section writers, registered by name)


def run(cmd: list[str], cwd: Path | None = None, env: dict | None = None,
        check: bool = True) -> tuple[float, str]:
    """Run a command, return (wall seconds, combined output); raise with the tail on failure."""
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    out = proc.stdout + proc.stderr
    if proc.returncode != 0 and check:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({proc.returncode}):\n{out[-3000:]}")
    return wall, out


def sphkit(case: str, out: Path, *sets: str) -> dict:
    """Run a case with the installed CLI; return its summary.json plus the process wall time."""
    args = [sys.executable, "-m", "sphkit.cli", "run", str(ROOT / "cases" / case), "--out", str(out),
            "--overwrite", "--quiet"]
    for s in sets:
        args += ["--set", s]
    wall, _ = run(args)
    summary = json.loads((out / "summary.json").read_text())
    summary["process_wall_s"] = wall
    return summary


def ensure_pysph() -> Path:
    if not PYSPH_PY.exists():
        print("installing PySPH 1.0b2 into", VENV, "(a few minutes)", flush=True)
        run([sys.executable, "-m", "venv", str(VENV)])
        run([str(PYSPH_PY), "-m", "pip", "install", "-q", "pysph==1.0b2", "matplotlib"])
    return PYSPH_PY


def pysph(example: str, out: Path, *args: str) -> dict:
    """Run a PySPH example into `out`: process wall time, its own solver time, output files."""
    py = ensure_pysph()
    env = dict(os.environ, OMP_NUM_THREADS=str(os.cpu_count() or 2))
    cmd = [str(py), "-m", f"pysph.examples.{example}", "-d", str(out), *args]
    wall, log = run(cmd, env=env, check=False)
    info_file = next(out.glob("*.info"), None)
    info = json.loads(info_file.read_text()) if info_file else {}
    completed = bool(info.get("completed"))
    run_s = info.get("cpu_time") if completed else None
    if not run_s:  # a run that stopped early: its wall time less PySPH's own setup time
        m = re.search(r"Setup took: ([0-9.]+) secs", log)
        run_s = wall - (float(m.group(1)) if m else 0.0)
    error = "" if completed else log.strip().splitlines()[-1][:160] if log.strip() else "no output"
    return {"process_wall_s": wall, "run_s": run_s, "completed": completed, "error": error,
            "files": pysph_files(out)}


def pysph_files(out: Path) -> list[dict]:
    """Every PySPH output file (npz) in `out`: time, step count and particle arrays."""
    res = []
    for f in sorted(glob.glob(str(out / "*_[0-9]*.npz"))):
        d = np.load(f, allow_pickle=True)
        sd = d["solver_data"].item()
        arrays = {k: v["arrays"] for k, v in d["particles"].item().items()}
        res.append({"t": float(sd["t"]), "count": int(sd["count"]), "arrays": arrays})
    return res


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sections", nargs="*", help=f"sections to run (default all): {', '.join(sections.ALL)}")
    p.add_argument("--no-pysph", action="store_true", help="skip the PySPH runs")
    args = p.parse_args()
    STORE.mkdir(parents=True, exist_ok=True)
    WORK.mkdir(parents=True, exist_ok=True)
    ctx = sections.Context(sphkit=sphkit, pysph=None if args.no_pysph else pysph,
                           work=WORK, docs=DOCS)
    for name in args.sections or list(sections.ALL):
        print(f"== {name}", flush=True)
        result = sections.ALL[name](ctx)
        (STORE / f"{name}.json").write_text(json.dumps(result, indent=2, default=float) + "\n")
    sections.write_markdown(STORE, DOCS / "benchmarks.md")
    print("wrote", DOCS / "benchmarks.md")


if __name__ == "__main__":
    main()
