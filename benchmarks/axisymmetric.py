"""Axisymmetric benchmarks: the drop at rest (Laplace jump 2 sigma / R) at three resolutions and
without the azimuthal curvature and with the ring pressure force, the mode-2 oscillation at 15 per D
and with the ring pressure force (15, 20 per D), the drop impact at 8 / 12 / 16 / 24 / 32 per D
(second realisations, time.cfl 0.95 / 0.9, at 16 / 24 / 32 per D; at 16 per D with the default
pressure form and without the carry of enclosed gas, the settings that fail), and the same
impact in 3D at 8 and 12 per D.

    python3 benchmarks/axisymmetric.py                  # about 2 hours on 2 cores (the 3D impact
                                                        # at 12 per D alone 75 min on one thread)
    python3 benchmarks/axisymmetric.py --only rest osc  # some sections; the others from earlier runs
    python3 benchmarks/axisymmetric.py --reuse          # rebuild the tables from finished runs

Writes the generated part of docs/axisymmetric.md (below its hand-written part and a rule).
Runs go two at a time (--jobs), one thread each (NUMBA_NUM_THREADS=1).
"""
from __future__ import annotations

import argparse
from concurrent.futures import ThreadPoolExecutor
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
WORK = ROOT / "benchmarks" / "work" / "axisymmetric"

#: particles per D and the dx that gives them (D = 50 um), as --set writes them
IMPACT_DX = [(8, "6.25e-6"), (12, "4.1666667e-6"), (16, "3.125e-6"), (24, "2.0833333e-6"), (32, "1.5625e-6")]

#: section -> [(label, case, per D, overrides)]
RUNS = {
    "rest": [(f"{n} per D", "drop_at_rest_axisymmetric.yaml", n, (f"resolution.nx={n}",)) for n in (10, 15, 20)]
    + [("10 per D, no azimuthal curvature", "drop_at_rest_axisymmetric.yaml", 10,
        ("resolution.nx=10", "physics.surface_tension.hoop_curvature=false"))]
    + [(f"{n} per D, ring pressure force, plain hoop divergence", "drop_at_rest_axisymmetric.yaml", n,
        (f"resolution.nx={n}", "physics.momentum.axisymmetric_pressure=ring", "physics.continuity.axis_blend=0"))
       for n in (10, 15, 20)],
    "osc": [("15 per D", "drop_oscillation_axisymmetric.yaml", 15, ("resolution.nx=15",))]
    + [(f"{n} per D, ring pressure force", "drop_oscillation_axisymmetric.yaml", n,
        (f"resolution.nx={n}", "physics.momentum.axisymmetric_pressure=ring")) for n in (15, 20)]
    + [("15 per D, ring pressure force, plain hoop divergence", "drop_oscillation_axisymmetric.yaml", 15,
        ("resolution.nx=15", "physics.momentum.axisymmetric_pressure=ring", "physics.continuity.axis_blend=0"))],
    "impact": [(f"{n} per D", "drop_impact_axisymmetric.yaml", n, (f"resolution.dx={dx}",)) for n, dx in IMPACT_DX]
    + [(f"{n} per D, time.cfl {cfl}", "drop_impact_axisymmetric.yaml", n, (f"resolution.dx={dx}", f"time.cfl={cfl}"))
       for n, dx, cfl in [(16, "3.125e-6", 0.95), (24, "2.0833333e-6", 0.95), (24, "2.0833333e-6", 0.9),
                          (32, "1.5625e-6", 0.95)]]
    + [("16 per D, planar pressure gradient and blended hoop divergence (the defaults)",
        "drop_impact_axisymmetric.yaml", 16,
        ("resolution.dx=3.125e-6", "physics.momentum.axisymmetric_pressure=planar", "physics.continuity.axis_blend=2")),
       ("16 per D, no carry of enclosed gas", "drop_impact_axisymmetric.yaml", 16,
        ("resolution.dx=3.125e-6", "physics.momentum.carry_inclusions=0"))],
    "impact3d": [(f"{n} per D, 3D", "drop_impact_3d.yaml", n, (f"resolution.dx={dx}",)) for n, dx in IMPACT_DX[:2]],
}


def run(name: str, case: str, sets: tuple[str, ...], reuse: bool) -> dict:
    """One run (or, with reuse, its earlier summary; a run never made reads as missing)."""
    out = WORK / name
    if not reuse:
        cmd = [sys.executable, "-m", "sphkit.cli", "run", str(ROOT / "cases" / case), "--out", str(out),
               "--overwrite", "--quiet"]
        for s in sets:
            cmd += ["--set", s]
        env = dict(os.environ, NUMBA_NUM_THREADS="1")
        subprocess.run(cmd, check=False, capture_output=True, text=True, env=env)
    summary = out / "summary.json"
    return json.loads(summary.read_text()) if summary.exists() else {"status": "missing", "metrics": {}}


def _m(s: dict, key: str, part: str = "value") -> float:
    return float(s["metrics"].get(key, {}).get(part, float("nan")))


def rest_table(runs: list[tuple[str, dict]]) -> list[str]:
    lines = ["### Drop at rest (`cases/drop_at_rest_axisymmetric.yaml`, iso-octane/air, 10 t_c)", "",
             "| resolution | status | Laplace jump [Pa] | 2 sigma/R [Pa] | error | spurious speed in the drop "
             "[sigma/mu] | largest anywhere | shape deviation | centroid drift [R] | escaped | axis "
             "reflections | particles (+ mirrors) | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, s in runs:
        lines.append(
            f"| {label} | {s['status']} | {_m(s, 'pressure_jump'):.0f} | {_m(s, 'pressure_jump', 'reference'):.0f} "
            f"| {100 * _m(s, 'pressure_jump', 'error'):.1f} % | {_m(s, 'spurious_speed_drop'):.2e} "
            f"| {_m(s, 'spurious_speed'):.2e} | {100 * _m(s, 'shape_deviation'):.1f} % "
            f"| {_m(s, 'centroid_drift'):.3f} | {_m(s, 'escaped_particles'):.0f} | {s.get('axis_reflections', '-')} "
            f"| {s.get('particles', '-')} (+{s.get('mirror_particles', '-')}) | {s.get('wall_s', float('nan')):.0f} |")
    return lines


def osc_table(runs: list[tuple[str, dict]]) -> list[str]:
    lines = ["### Mode-2 oscillation (`cases/drop_oscillation_axisymmetric.yaml`, water/air, Oh = 0.005, 7 ms)", "",
             "| resolution | status | period [ms] | Lamb [ms] | error | damping rate [1/s] | Lamb's "
             "(n-1)(2n+1) nu/R^2 [1/s] | zero crossings | escaped | centroid drift [R] | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, s in runs:
        lines.append(
            f"| {label} | {s['status']} | {1e3 * _m(s, 'period'):.3f} | {1e3 * _m(s, 'period', 'reference'):.3f} "
            f"| {100 * _m(s, 'period', 'error'):.1f} % | {_m(s, 'damping_rate'):.1f} "
            f"| {_m(s, 'damping_rate', 'reference'):.1f} | {_m(s, 'zero_crossings'):.0f} "
            f"| {_m(s, 'escaped_particles'):.0f} | {_m(s, 'centroid_drift'):.3f} "
            f"| {s.get('wall_s', float('nan')):.0f} |")
    return lines


def impact_table(runs: list[tuple[str, dict]], case: str = "drop_impact_axisymmetric.yaml",
                 where: str = "axisymmetric") -> list[str]:
    lines = [f"### Drop impact (`cases/{case}`, {where}, iso-octane/air, D = 50 um, 2 m/s)", "",
             "| resolution | status | beta_max = 2 r_max/D | Pasandideh-Fard | error | Clanet 0.9 We^1/4 | error "
             "| t(beta_max) [D/U] | We | Re | detached (max) | particles | steps | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, s in runs:
        lines.append(
            f"| {label} | {s['status']} | {_m(s, 'beta_max'):.3f} | {_m(s, 'beta_max', 'reference'):.3f} "
            f"| {100 * _m(s, 'beta_max', 'error'):.1f} % | {_m(s, 'beta_max_clanet', 'reference'):.3f} "
            f"| {100 * _m(s, 'beta_max_clanet', 'error'):.1f} % | {_m(s, 't_beta_max'):.2f} | {_m(s, 'weber'):.2f} "
            f"| {_m(s, 'reynolds'):.0f} | {_m(s, 'detached_particles_max'):.0f} | {s.get('particles', '-')} "
            f"| {s.get('steps', '-')} | {s.get('wall_s', float('nan')):.0f} |")
    return lines


def earlier_tables(generated: str) -> dict[str, list[str]]:
    """The page's generated tables by their heading line, so that a section whose runs are not
    on this machine keeps its measured table instead of a row of nan."""
    blocks: dict[str, list[str]] = {}
    current: list[str] | None = None
    for line in generated.splitlines():
        if line.startswith("### "):
            current = blocks.setdefault(line, [line])
        elif current is not None:
            current.append(line)
    return {k: "\n".join(v).rstrip().splitlines() for k, v in blocks.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reuse", action="store_true", help="only rebuild from finished runs")
    ap.add_argument("--only", nargs="*", choices=list(RUNS), help="run these sections; the rest from earlier runs")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (one thread each)")
    args = ap.parse_args()
    WORK.mkdir(parents=True, exist_ok=True)
    tables = {"rest": rest_table, "osc": osc_table, "impact": impact_table,
              "impact3d": lambda runs: impact_table(runs, "drop_impact_3d.yaml", "3D, periodic in x and y")}
    text = ["<!-- written by benchmarks/axisymmetric.py: do not edit by hand -->", "",
            "## Measured (benchmarks/axisymmetric.py; one thread, a machine shared with other runs)", ""]
    jobs = []
    for section, runs in RUNS.items():
        reuse = args.reuse or (args.only is not None and section not in args.only)
        for label, case, _, sets in runs:
            name = f"{section}_" + "_".join(s.split("=")[-1] for s in sets) if sets else section
            jobs.append((section, label, name, case, sets, reuse))
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:  # each run is its own process
        results = list(pool.map(lambda j: run(*j[2:]), jobs))
    page = DOCS / "axisymmetric.md"
    earlier = page.read_text().split("\n---\n", 1) if page.exists() else ["# Axisymmetric runs\n"]
    kept = earlier_tables(earlier[1] if len(earlier) > 1 else "")
    for section in RUNS:
        done = [(j[1], res) for j, res in zip(jobs, results) if j[0] == section]
        for label, res in done:
            print(f"{section} {label}: {res['status']}", flush=True)
        table = tables[section](done)
        if all(res["status"] == "missing" for _, res in done) and table[0] in kept:
            table = kept[table[0]]  # none of its runs here: the page's table stays
        text += table + [""]
    hand = earlier[0]
    page.write_text(hand.rstrip() + "\n\n---\n\n" + "\n".join(text[1:]) + "\n")
    print("\n".join(text))


if __name__ == "__main__":
    main()
