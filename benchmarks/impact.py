"""The seed's six drop impacts: outcome, spreading, liquid compression, cost; and their pictures.

    python3 benchmarks/impact.py [--cases cold_2ms hot_1ms ...] [--per-d 16 32] [--reuse]
                                 [--set KEY=VALUE ...] [--threads N]

Runs cases/drop_impact/<case>.yaml at each resolution (particles per diameter; 16 is the
cases' own) into benchmarks/work/impact/<case>_<per-d>/ (--reuse keeps finished runs), then
writes docs/impact_results.md (one row per run: the classifier's outcome against the seed's,
the numbers it was decided from, beta_max, the liquid's compression and tension over the
snapshots, wall time, particle-steps per second, where the time went) and the gallery
(benchmarks/impact_gallery.py) into docs/impact/. A case run at two or more resolutions also
gets a resolution study: beta_max at each against the finest, the observed order and the
extrapolated limit from the three finest, and docs/impact/<case>_convergence.png (beta against
t U/D at each resolution; beta_max against 1/N).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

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


def observed_order(per_d: list[int], values: list[float]) -> tuple[float, float]:
    """(order p, limit) of v(N) = v_inf + C N^-p through the three finest resolutions; nan, nan
    where the two differences change sign or the order falls outside 0.05-8 (no monotone
    convergence to fit)."""
    (n1, v1), (n2, v2), (n3, v3) = sorted(zip(per_d, values))[-3:]
    if (v1 - v2) * (v2 - v3) <= 0.0:
        return float("nan"), float("nan")
    ratio = (v1 - v2) / (v2 - v3)

    def gap(p: float) -> float:
        return (n1 ** -p - n2 ** -p) / (n2 ** -p - n3 ** -p) - ratio

    if gap(0.05) * gap(8.0) > 0.0:
        return float("nan"), float("nan")
    p = brentq(gap, 0.05, 8.0)
    c = (v2 - v3) / (n2 ** -p - n3 ** -p)
    return p, v3 - c * n3 ** -p


def convergence(rows: list[dict]) -> str:
    """beta_max of each case run at two or more resolutions, against the finest, and the
    observed order from the three finest (docs/impact_results.md's second table)."""
    out = []
    by_case: dict[str, list[dict]] = {}
    for r in rows:
        if r["m"].get("beta_max") is not None:
            by_case.setdefault(r["case"], []).append(r)
    for case, rs in by_case.items():
        if len(rs) < 2:
            continue
        rs = sorted(rs, key=lambda r: r["per_d"])
        finest = rs[-1]["m"]["beta_max"]
        out += [f"### {case}: β_max against resolution\n",
                "| per D | run to t U/D | outcome | β_max (t U/D) | against the finest | wall s |", "|---|---|---|---|---|---|"]
        for r in rs:
            b = r["m"]["beta_max"]
            out.append(f"| {r['per_d']} | {fmt(r['t_end'], '.2g')} ({r['status']}) | {r['outcome']} | "
                       f"{b:.3f} ({fmt(r['m'].get('t_beta_max'))}) | {100 * (b / finest - 1):+.1f} % | {fmt(r['wall_s'], '.0f')} |")
        if len(rs) >= 3:
            p, lim = observed_order([r["per_d"] for r in rs], [r["m"]["beta_max"] for r in rs])
            out.append(f"\nObserved order from the three finest: {p:.2f}, extrapolated β_max {lim:.3f} "
                       f"({100 * (finest / lim - 1):+.1f} % of the finest from it)\n" if np.isfinite(p) else
                       "\nThe three finest do not converge monotonically: no order.\n")
        else:
            out.append("")
        convergence_plot(case, rs)
    return "\n".join(out)


def convergence_plot(case: str, rs: list[dict]) -> None:
    """beta against t U/D at each resolution, beta_max against 1/N: docs/impact/<case>_convergence.png."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    for r in rs:
        run = sphkit.open_run(r["dir"])
        s = run.series("impact_spreading")
        tu = np.asarray(s["t"]) * r["m"]["impact_speed"] / D
        a.plot(tu, s["spreading_factor"], label=f"{r['per_d']} per D")
    a.set_xlabel("t U/D"); a.set_ylabel("spreading factor β"); a.legend(frameon=False); a.grid(alpha=0.3)
    n = np.array([r["per_d"] for r in rs], float)
    bm = np.array([r["m"]["beta_max"] for r in rs])
    b.plot(1.0 / n, bm, "o-")
    for ni, bi in zip(n, bm):
        b.annotate(f"{int(ni)}", (1.0 / ni, bi), textcoords="offset points", xytext=(4, 4))
    b.set_xlim(0.0, 1.1 / n.min()); b.set_xlabel("dx / D (1 / particles per D)"); b.set_ylabel("β_max")
    b.grid(alpha=0.3)
    fig.suptitle(f"{case}: resolution study")
    fig.tight_layout()
    (DOCS / "impact").mkdir(exist_ok=True)
    fig.savefig(DOCS / "impact" / f"{case}_convergence.png", dpi=110)
    plt.close(fig)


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
            "the impact's peak (it lasts about D/c_l).\n\n" + table(rows) + "\n\n" + convergence(rows) + "\n")
    (DOCS / "impact_results.md").write_text(text)
    print(text)
    if not args.no_gallery:
        gallery = ROOT / "benchmarks" / "impact_gallery.py"
        done = [str(r["dir"]) for r in rows if r["status"] == "completed"]
        if done:
            subprocess.run([sys.executable, str(gallery), *done, "--out", str(DOCS / "impact")], check=False)


if __name__ == "__main__":
    main()
