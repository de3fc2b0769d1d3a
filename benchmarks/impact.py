"""The seed's six drop impacts: outcome, spreading, liquid compression, cost; and their pictures.

    python3 benchmarks/impact.py [--cases cold_2ms hot_1ms ...] [--per-d 16 32] [--reuse]
                                 [--set KEY=VALUE ...] [--threads N]

Runs cases/drop_impact/<case>.yaml at each resolution (particles per diameter; 16 is the
cases' own) into benchmarks/work/impact/<case>_<per-d>/ (--reuse keeps finished runs), then
writes docs/impact_results.md (one row per run: the classifier's outcome against the seed's,
the numbers it was decided from, beta_max, the liquid's compression and tension over the
snapshots, wall time, particle-steps per second, where the time went) and the gallery
(benchmarks/impact_gallery.py) into docs/impact/.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

import sphkit

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases" / "drop_impact"
WORK = ROOT / "benchmarks" / "work" / "impact"
DOCS = ROOT / "docs"
#: the seed's outcomes (Yang, Kong & Liu 2017; PHYSICS.md section 7)
SEED = {"cold_2ms": "deposition", "cold_5ms": "contact-splash", "cold_50ms": "contact-breakup",
        "hot_1ms": "rebound", "hot_5ms": "film-splash", "hot_50ms": "film-breakup"}
D = 5.0e-5


def run(case: str, per_d: int, sets: list[str], reuse: bool, threads: int, out: Path | None = None) -> Path:
    out = out or WORK / f"{case}_{per_d}"
    summary = out / "summary.json"
    if reuse and summary.exists() and json.loads(summary.read_text())["status"] == "completed":
        return out
    cmd = [sys.executable, "-m", "sphkit.cli", "run", str(CASES / f"{case}.yaml"), "--out", str(out),
           "--overwrite", "--quiet", "--set", f"resolution.dx={D / per_d!r}", *sum((["--set", s] for s in sets), [])]
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
    print(" ".join(cmd), flush=True)
    subprocess.run(cmd, env=env, check=False)
    return out


def liquid_state(r) -> dict:
    """The main piece's compression and tension: the impact_outcome probe's, sampled every
    `every` steps, where the run has them (marked *), else over the snapshots (Run.compression)."""
    m = r.summary.get("metrics", {})
    if "liquid_rho_p99" in m:
        return {"rho_p99": m["liquid_rho_p99"]["value"], "rho_max": m["liquid_rho_max"]["value"],
                "below_zero": m["liquid_below_zero"]["value"], "sampled": True}
    return r.compression(r.case["analysis"]["impact_outcome"]["phase"])


def row(case: str, per_d: int, out: Path) -> dict:
    r = sphkit.open_run(out)
    s = r.summary
    m = {k: v["value"] for k, v in s.get("metrics", {}).items()}
    timers = sorted(s.get("time_per_plugin_s", {}).items(), key=lambda kv: -kv[1])[:3]
    return {"case": case, "per_d": per_d, "status": s["status"], "outcome": m.get("outcome", "-"),
            "seed": SEED.get(case, "-"), "m": m, "liquid": liquid_state(r) if s["status"] == "completed" else {},
            "t_end": s.get("t_end", 0.0) * m.get("impact_speed", float("nan")) / D,
            "wall_s": s.get("wall_s"), "steps": s.get("steps"), "particles": s.get("particles"),
            "pss": s.get("particle_steps_per_s"), "timers": timers, "dir": out}


def fmt(v, spec=".3g") -> str:
    return "-" if v is None else format(v, spec) if isinstance(v, (int, float)) else str(v)


def table(rows: list[dict]) -> str:
    head = ("| case | per D | run to t U/D | outcome (seed) | main piece | fragments | wall contact (max) | gap min [dx] | "
            "β_max (t U/D) | liquid ρ/ρ₀−1 p99 / max | liquid p<0 | wall s | steps | p-steps/s | most time (plugins) |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        m, q = r["m"], r["liquid"]
        match = "✓" if r["outcome"] == r["seed"] else "✗"
        lines.append(
            f"| {r['case']} | {r['per_d']} | {fmt(r['t_end'], '.2g')} ({r['status']}) | {r['outcome']} {match} ({r['seed']}) | {fmt(m.get('outcome_main_fraction'))} | "
            f"{fmt(m.get('outcome_fragments'))} ({fmt(m.get('outcome_fragment_fraction'))}) | "
            f"{fmt(m.get('outcome_contact_max'))} {m.get('outcome_family', '')} | {fmt(m.get('outcome_gap_min'))} | "
            f"{fmt(m.get('beta_max'))} ({fmt(m.get('t_beta_max'))}) | {fmt(q.get('rho_p99'))} / {fmt(q.get('rho_max'))}{'*' if q.get('sampled') else ''} | "
            f"{fmt(q.get('below_zero'))} | {fmt(r['wall_s'], '.0f')} | {fmt(r['steps'])} | {fmt(r['pss'])} | "
            + ", ".join(f"{k} {v:.0f} s" for k, v in r["timers"]) + " |")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", default=list(SEED))
    ap.add_argument("--per-d", nargs="+", type=int, default=[16])
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--no-gallery", action="store_true")
    ap.add_argument("--collect-only", action="store_true", help="run nothing: tables and pictures of the "
                                                                "runs already in benchmarks/work/impact")
    args = ap.parse_args()
    rows = []
    for case in args.cases:
        for per_d in args.per_d:
            out = (WORK / f"{case}_{per_d}" if args.collect_only
                   else run(case, per_d, args.set, args.reuse, args.threads))
            if (out / "summary.json").exists():
                rows.append(row(case, per_d, out))
    text = ("# Drop impact results (generated by benchmarks/impact.py)\n\n"
            "Outcome from the impact_outcome probe against the seed's; the liquid's density deviation is "
            "the main piece's (detached particles left out: a lone particle's density is not the liquid's "
            "compression), p99: the 99th percentile over its particles at the worst sample, max: its single "
            "worst particle; liquid p<0: the largest share of it below zero absolute pressure. Marked *: "
            "sampled by the probe every 20 steps; otherwise over the run's 21 snapshots, which can miss "
            "the impact's peak (it lasts about D/c_l).\n\n" + table(rows) + "\n")
    (DOCS / "impact_results.md").write_text(text)
    print(text)
    if not args.no_gallery:
        gallery = ROOT / "benchmarks" / "impact_gallery.py"
        done = [str(r["dir"]) for r in rows if r["status"] == "completed"]
        if done:
            subprocess.run([sys.executable, str(gallery), *done, "--out", str(DOCS / "impact")], check=False)


if __name__ == "__main__":
    main()
