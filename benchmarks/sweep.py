"""Throughput of `sphkit sweep` on 1 and 2 LocalCluster workers against the same points run one
after another with `sphkit run`, and the scheduling overhead per point.

    python3 benchmarks/sweep.py [--points 8] [--t-end 0.5]   # writes docs/sweep.md, docs/bench/sweep.json

The sweep: coarse Taylor-Green runs (cases/sweeps/tiny.yaml's set-up) over resolution.nx x
phases.fluid.mu, `points` in all. The numba cache is warmed first (one run, not counted), then:

* `sphkit run` x N: each point in its own process, one after another (the way a shell loop
  runs a sweep), NUMBA_NUM_THREADS=1;
* `sphkit sweep --workers 1` and `--workers 2` into fresh directories.

Wall times are of the whole command (process start, cluster start, table and plots included).
Overhead per point = (W x wall - sum of the points' own wall_s) / N, with W the processes
working in parallel (1 for the sequential runs): the worker-seconds per point spent outside
a run's own timed part (process or cluster start, imports, case validation and plan, Dask,
the table). Numbers are from one pass on a machine shared with other users' jobs (the load
average before and after is recorded): read them as indicative.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WORK = ROOT / "benchmarks" / "work" / "sweep"
DOC = ROOT / "docs" / "sweep.md"
BIN = Path(sys.executable).parent
ENV = {**os.environ, "NUMBA_NUM_THREADS": "1", "SPHKIT_THREADS": "1"}
START, END = "<!-- benchmarks/sweep.py: start -->", "<!-- benchmarks/sweep.py: end -->"


def sweep_file(points: int, t_end: float) -> Path:
    """The benchmark's sweep: tiny.yaml's set-up with `points` points (2 resolutions x mu values)."""
    mus = [round(0.01 + 0.005 * k, 4) for k in range(max(1, points // 2))]
    text = (f"name: bench\nbase: {ROOT / 'cases' / 'taylor_green.yaml'}\n"
            f"set: {{time.t_end: {t_end}, output.pictures: 0, output.snapshots: 2, output.checkpoint_every: 20}}\n"
            f"grid: {{resolution.nx: [24, 32], phases.fluid.mu: {mus}}}\n")
    WORK.mkdir(parents=True, exist_ok=True)
    path = WORK / "bench.yaml"
    path.write_text(text)
    return path


def timed(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, env=ENV, check=True, capture_output=True, text=True)
    return time.perf_counter() - t0


def run_walls(dirs: list[Path]) -> list[float]:
    return [json.loads((d / "summary.json").read_text())["wall_s"] for d in dirs]


def sequential(sweep) -> dict:
    out = WORK / "sequential"
    shutil.rmtree(out, ignore_errors=True)
    t0 = time.perf_counter()
    dirs = []
    for p in sweep.points:
        sets = [a for k, v in p.overrides.items() for a in ("--set", f"{k}={json.dumps(v)}")]
        d = out / p.id
        subprocess.run([str(BIN / "sphkit"), "run", str(sweep.base), "--out", str(d), "--quiet", *sets],
                       env=ENV, check=True, capture_output=True)
        dirs.append(d)
    wall = time.perf_counter() - t0
    return {"how": "`sphkit run` x N, one after another", "parallel": 1, "wall_s": wall,
            "run_wall_s": run_walls(dirs)}


def swept(path: Path, sweep, workers: int) -> dict:
    out = WORK / f"workers{workers}"
    shutil.rmtree(out, ignore_errors=True)
    wall = timed([str(BIN / "sphkit"), "sweep", str(path), "--out", str(out), "--workers", str(workers),
                  "--quiet", "--dashboard-address", ":0"])
    events = [json.loads(l) for l in (out / "log.jsonl").read_text().splitlines()]
    submits = [e["time"] for e in events if e["event"] == "submit"]
    finishes = [e["time"] for e in events if e["event"] == "finish"]
    return {"how": f"`sphkit sweep --workers {workers}` (LocalCluster)", "parallel": workers, "wall_s": wall,
            "tasks_s": max(finishes) - min(submits),
            "run_wall_s": run_walls([out / "points" / p.id for p in sweep.points])}


def table(rows: list[dict], n: int) -> str:
    lines = ["| how | wall [s] | points per hour | sum of the runs' wall_s [s] | overhead per point [s] "
             "| of which per task [s] |", "|---|---|---|---|---|---|"]
    for r in rows:
        runs = sum(r["run_wall_s"])
        over = (r["parallel"] * r["wall_s"] - runs) / n
        task = f"{(r['parallel'] * r['tasks_s'] - runs) / n:.2f}" if "tasks_s" in r else "-"
        lines.append(f"| {r['how']} | {r['wall_s']:.1f} | {3600 * n / r['wall_s']:.0f} | {runs:.1f} | {over:.2f} "
                     f"| {task} |")
    return "\n".join(lines) + (
        "\n\n*of which per task*: the same from the first task submitted to the last one finished "
        "(OUT/log.jsonl), i.e. without the cluster's start and the table and plots: what each further "
        "point costs.")


def write_doc(text: str) -> None:
    old = DOC.read_text() if DOC.exists() else ""
    block = f"{START}\n{text}\n{END}"
    if START in old and END in old:
        new = old[:old.index(START)] + block + old[old.index(END) + len(END):]
    else:
        new = old.rstrip() + ("\n\n" if old else "") + block + "\n"
    DOC.write_text(new)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--points", type=int, default=8)
    ap.add_argument("--t-end", type=float, default=0.5)
    args = ap.parse_args()
    from sphkit.sweep import load_sweep
    path = sweep_file(args.points, args.t_end)
    sweep = load_sweep(path)
    n = len(sweep.points)
    load0 = os.getloadavg()
    p0 = sweep.points[0]  # warm the numba cache (not counted)
    subprocess.run([str(BIN / "sphkit"), "run", str(sweep.base), "--out", str(WORK / "warm"), "--quiet", "--overwrite",
                    *[a for k, v in p0.overrides.items() for a in ("--set", f"{k}={json.dumps(v)}")]],
                   env=ENV, check=True, capture_output=True)
    rows = [sequential(sweep), swept(path, sweep, 1), swept(path, sweep, 2)]
    load1 = os.getloadavg()
    meta = {"points": n, "t_end": args.t_end, "cpus": os.cpu_count(), "loadavg_before": load0,
            "loadavg_after": load1, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    (ROOT / "docs" / "bench").mkdir(parents=True, exist_ok=True)
    (ROOT / "docs" / "bench" / "sweep.json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=2) + "\n")
    particles = sorted({json.loads((WORK / "workers1" / "points" / p.id / "summary.json").read_text())["particles"]
                        for p in sweep.points})
    text = (f"Measured {meta['date']} by `python3 benchmarks/sweep.py`: {n} Taylor-Green points "
            f"({'/'.join(map(str, particles))} particles, t_end = {args.t_end}, a run's own wall_s "
            f"{min(rows[0]['run_wall_s']):.1f}-{max(rows[0]['run_wall_s']):.1f} s), numba cache warm, "
            f"{os.cpu_count()} CPUs shared with other users' jobs (load average "
            f"{load0[0]:.1f} before, {load1[0]:.1f} after): one pass, indicative.\n\n" + table(rows, n))
    write_doc(text)
    print(text)


if __name__ == "__main__":
    main()
