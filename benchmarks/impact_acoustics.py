"""Sound speeds and background pressure of a drop impact: what each does to the spreading,
the liquid's compression and tension, and the cost.

    python3 benchmarks/impact_acoustics.py [--case cold_2ms] [--per-d 12 16] [--variants base pb30 ...]
                                           [--reuse] [--jobs 2] [--collect-only]

Runs cases/drop_impact/<case>.yaml once per variant (sound speeds of liquid and gas, one
background pressure in both phases; the drop's initial pressure follows, p_b + sigma/R) and
resolution into benchmarks/work/impact_acoustics/<case>_<variant>_<per-d>/, one thread per
run, `--jobs` at a time, and writes docs/impact_acoustics_<case>.md: outcome, beta_max and beta at
1 and 2 D/U, main piece and strays, the liquid's |rho/rho_0 - 1| (99th percentile at the worst
snapshot), the largest share of liquid below zero absolute pressure, the most liquid
particles below the floor's surface in a snapshot, steps and wall time.
"""
from __future__ import annotations

import argparse
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Callable

import numpy as np
import yaml

import sphkit

sys.path.insert(0, str(Path(__file__).resolve().parent))
from impact import D, DOCS, ROOT, fmt, liquid_state, run  # noqa: E402

WORK = ROOT / "benchmarks" / "work" / "impact_acoustics"
#: name -> (U, f) -> (liquid c [m/s], gas c [m/s], background pressure in both phases [Pa]), None
#: for the case's own; U the impact speed, f the case's continuity sound_speed_factor. "former" is
#: the scenes' setting before stop 20 (c_l = f U, the gas at the common stiffness, 1 kPa); the
#: others vary it as run at U = 2 m/s (sound speeds in units of U, pressures of U^2: pb30 and
#: cl40_pb60 are 1.08 rho_l c_l U, just above the water hammer); "base" is the case as shipped
#: (since stop 20: c_l = 20 U, p_b = 1.5e4 U^2 Pa, the gas at the common stiffness).
VARIANTS: dict[str, Callable[[float, float], tuple]] = {
    "base": lambda U, f: (None, None, None),
    "former": lambda U, f: (f * U, None, 1000.0),
    "cg100": lambda U, f: (10 * U, 50 * U, 1000.0),
    "cg250": lambda U, f: (10 * U, 125 * U, 1000.0),
    "cg980": lambda U, f: (10 * U, 490 * U, 1000.0),
    "cs20": lambda U, f: (10 * U, 10 * U, 1000.0),     # one sound speed in both phases
    "pb30": lambda U, f: (10 * U, None, 7500 * U * U),
    "cl40": lambda U, f: (20 * U, 245 * U, 1000.0),
    "cl40_pb60": lambda U, f: (20 * U, 245 * U, 1.5e4 * U * U),
    "cl80_pb120": lambda U, f: (40 * U, 245 * U, 3.0e4 * U * U),
}


def case_raw(case: str) -> dict:
    return yaml.safe_load((ROOT / "cases" / "drop_impact" / f"{case}.yaml").read_text())


def scaled(raw: dict, variant: str, shown: bool = False) -> tuple[float | None, float | None, float | None]:
    """The variant's (c_l, c_g, p_b) for this case; shown: the case's own values in place of None
    where the case file sets them."""
    f = ((raw.get("physics") or {}).get("continuity") or {}).get("sound_speed_factor", 10.0)
    c_l, c_g, p_b = VARIANTS[variant](raw["parameters"]["U"], f)
    if shown:
        liquid = raw["phases"]["liquid"]
        c_l = c_l if c_l is not None else liquid.get("sound_speed")
        p_b = p_b if p_b is not None else liquid.get("p_background")
    return c_l, c_g, p_b


def overrides(case: str, variant: str) -> list[str]:
    raw = case_raw(case)
    c_l, c_g, p_b = scaled(raw, variant)
    sets = []
    if c_l is not None:
        sets.append(f"phases.liquid.sound_speed={c_l}")
    if c_g is not None:
        sets.append(f"phases.gas.sound_speed={c_g}")
    if p_b is not None:
        drop = next(i for i, b in enumerate(raw["bodies"]) if b.get("phase") == "liquid")
        laplace = raw["bodies"][drop]["pressure"] - raw["phases"]["liquid"]["p_background"]
        sets += [f"phases.liquid.p_background={p_b}", f"phases.gas.p_background={p_b}",
                 f"bodies.{drop}.pressure={p_b + laplace}"]
    return sets


def below_floor(r) -> int:
    """Most liquid particles below the floor's surface (y < 0) in one snapshot."""
    k = r.phase_names.index("liquid")
    worst = 0
    for i in range(len(r.snapshots)):
        s = r.snapshot(i)
        worst = max(worst, int(np.sum((s["phase"] == k) & (s["mobile"] == 1) & (s["x"][:, 1] < 0.0))))
    return worst


def row(case: str, variant: str, per_d: int, out: Path) -> str:
    r = sphkit.open_run(out)
    s = r.summary
    m = {k: v["value"] for k, v in s.get("metrics", {}).items()}
    ser = r.series("impact_spreading")
    tt = np.asarray(ser["t"]) * m["impact_speed"] / D
    beta = np.asarray(ser["spreading_factor"])
    at = [float(np.interp(x, tt, beta)) if tt[-1] >= x else None for x in (1.0, 2.0)]
    q = liquid_state(r) if s["status"] == "completed" else {}
    c_l, c_g, p_b = scaled(case_raw(case), variant, shown=True)
    return (f"| {variant} | {fmt(c_l) if c_l else 'case'} | {fmt(c_g) if c_g else 'common B'} | "
            f"{fmt(p_b) if p_b else 'case'} | {per_d} | {s['status']} | {m.get('outcome', '-')} | "
            f"{fmt(m.get('beta_max'))} ({fmt(m.get('t_beta_max'), '.2f')}) | {fmt(at[0])} | {fmt(at[1])} | "
            f"{fmt(m.get('outcome_main_fraction'))} | {fmt(m.get('outcome_stray_fraction'))} | "
            f"{fmt(q.get('rho_p99'))} | {fmt(q.get('below_zero'))} | {below_floor(r)} | {s.get('steps')} | "
            f"{fmt(s.get('wall_s'), '.0f')} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="cold_2ms")
    ap.add_argument("--per-d", nargs="+", type=int, default=[12])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--collect-only", action="store_true")
    args = ap.parse_args()
    todo = [(v, n, WORK / f"{args.case}_{v}_{n}") for n in args.per_d for v in args.variants]
    if not args.collect_only:
        with ThreadPoolExecutor(args.jobs) as pool:
            list(pool.map(lambda t: run(args.case, t[1], overrides(args.case, t[0]), args.reuse, 1, t[2]), todo))
    head = ("| variant | c liquid [m/s] | c gas [m/s] | p_b [Pa] | per D | status | outcome | β_max (t U/D) | "
            "β(1 D/U) | β(2 D/U) | main piece | strays | liquid ρ/ρ₀−1 p99 | liquid p<0 | liquid below floor | "
            "steps | wall s |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    lines += [row(args.case, v, n, out) for v, n, out in todo if (out / "summary.json").exists()]
    text = (f"# Sound speeds and background pressure: {args.case} (generated by benchmarks/impact_acoustics.py)\n\n"
            "One thread per run, two runs at a time on this 2-core machine. c gas 'common B': the case's "
            "rule, one stiffness rho c^2 in both phases (c_gas = 24 c_liquid).\n\n" + "\n".join(lines) + "\n")
    (DOCS / f"impact_acoustics_{args.case}.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
