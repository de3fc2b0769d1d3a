"""Evaporation benchmarks: the Stefan tube at three resolutions (water on the table and CoolProp
backends, ethanol on CoolProp), the static drop at two, and the cost of evaporation per
particle-step against the same case without it.

    python3 benchmarks/evaporation.py            # about 6 minutes on 2 cores
    python3 benchmarks/evaporation.py --reuse    # rebuild tables and plots from finished runs

Writes docs/evaporation_results.md (embedded in docs/evaporation.md), docs/evaporation_stefan.png
and docs/evaporation_cost.png. Runs go one at a time (timings are per run, 2 threads).
"""
from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
WORK = ROOT / "benchmarks" / "work" / "evaporation"
ETHANOL = ("CASE=stefan_ethanol", "phases.gas.D_vapour=1.2e-5", "parameters.Y_s0=0.0892", "time.t_end=0.33")

#: (label, case, particles per reference length, overrides)
STEFAN = {
    "water, table": [(n, n * 2.0 / 3.5, ()) for n in (35, 70, 140)],
    "water, CoolProp": [(n, n * 2.0 / 3.5, ("materials.backend=coolprop", "parameters.Y_s0=0.01449"))
                        for n in (35, 70, 140)],
    "ethanol, CoolProp (no data file)": [(n, n * 2.0 / 3.5, ETHANOL) for n in (35, 70, 140)],
}
STATIC = [(36, 6.0), (48, 8.0)]
#: the static drop at 6 per r_0 with each backend that has n-heptane (Y_s and C = B/ln(r_L/r_0)
#: of the initial quasi-steady profile from that backend's saturation at 360 K)
BACKENDS = {"table": ("resolution.nx=36",),  # the 6-per-r_0 run of the resolution study
            "coolprop": ("materials.backend=coolprop", "parameters.Ys=0.89456", "parameters.C=2.455"),
            "cantera": ("materials.backend=cantera", "materials.fallback=table",
                        "parameters.Ys=0.89440", "parameters.C=2.454")}
#: the cost comparison: the evaporating drop with and without its evaporation physics
COST = {"with evaporation": (), "without (heat only)": ("physics.phase_change.enabled=false",
                                                        "physics.species.enabled=false",
                                                        "physics.split_merge.enabled=false")}


def ethanol_case() -> Path:
    """The Stefan tube with ethanol from CoolProp (no data file): materials per phase."""
    import yaml
    raw = yaml.safe_load((ROOT / "cases" / "stefan.yaml").read_text())
    raw["name"] = "stefan_ethanol"
    raw["materials"] = {"liquid": {"fluid": "ethanol", "backend": "coolprop"},
                        "gas": {"fluid": "air", "backend": "coolprop"}}
    path = WORK / "stefan_ethanol.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


def run(case: str, out: Path, sets: tuple[str, ...], reuse: bool) -> dict:
    """One run (or, with reuse, its earlier summary; a run never made reads as missing)."""
    summary = out / "summary.json"
    if "CASE=stefan_ethanol" in sets:
        path, sets = ethanol_case(), tuple(s for s in sets if not s.startswith("CASE="))
    else:
        path = ROOT / "cases" / case
    if not reuse:
        cmd = [sys.executable, "-m", "sphkit.cli", "run", str(path), "--out", str(out),
               "--overwrite", "--quiet", "--set", "output.pictures=0"]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=False, capture_output=True, text=True)
    return json.loads(summary.read_text()) if summary.exists() else {"status": "missing", "metrics": {}}


def order(e1: float, e2: float, r1: float, r2: float) -> float:
    return math.log(e1 / e2) / math.log(r2 / r1) if e1 > 0 and e2 > 0 else float("nan")


def stefan_section(reuse: bool) -> tuple[list[str], dict]:
    lines = ["## Stefan tube (`cases/stefan.yaml`, H = 2 mm, 1D, to t = H^2/D)", "",
             "| fluid, backend | per H | Y_s | flux [kg/m^2/s] | seed's formula | error | order | steps | wall [s] |",
             "|---|---|---|---|---|---|---|---|---|"]
    curves = {}
    for label, levels in STEFAN.items():
        prev = None
        for n, per, sets in levels:
            key = label.split(",")[0] + "_" + label.split(",")[1].strip().split()[0].lower() + f"_nx{n}"
            s = run("stefan.yaml", WORK / key, sets + (f"resolution.nx={n}",), reuse)
            m = s.get("metrics", {})
            if "stefan_flux" not in m:
                lines.append(f"| {label} | {per:.0f} | | {s['status']} {s.get('message', '')[:80]} | | | | | |")
                continue
            f = m["stefan_flux"]
            o = order(prev[0], f["error"], prev[1], per) if prev else float("nan")
            lines.append(f"| {label} | {per:.0f} | {m['Y_s']['value']:.5f} | {f['value']:.4e} | {f['reference']:.4e} | "
                         f"{100 * f['error']:.2f} % | {'' if math.isnan(o) else f'{o:.1f}'} | {s['steps']} | {s['wall_s']:.1f} |")
            prev = (f["error"], per)
            h5 = WORK / key / "result.h5"
            if h5.exists():
                with h5py.File(h5) as fh:
                    g = fh["series/stefan_flux"]
                    curves[(label, per)] = {k: g[k][()] for k in g}
    return lines, curves


def static_section(reuse: bool) -> tuple[list[str], dict]:
    lines = ["## Static drop (`cases/static_drop.yaml`, n-heptane in nitrogen, 2D, isothermal 360 K)", "",
             "| per r_0 | status | within 3 % of the law at rho_0 until | (r_s/r_0)^2 error while > 0.5: against the law at rho_0 / at the simulated rho_g | gas rho/rho_0 | time to 0.5: error | steps | wall [s] |",
             "|---|---|---|---|---|---|---|---|"]
    curves = {}
    for n, per in STATIC:
        s = run("static_drop.yaml", WORK / f"static_nx{n}", (f"resolution.nx={n}",), reuse)
        m = s.get("metrics", {})
        r2 = m.get("r2_error", {})
        tu = m.get("t_until_error", {})
        r0 = m.get("r2_error_rho0", {})
        lines.append(f"| {per:.0f} | {s['status']} | {within_law(WORK / f'static_nx{n}')} | "
                     f"{100 * r0.get('error', float('nan')):.1f} / {100 * r2.get('error', float('nan')):.1f} % | "
                     f"{m.get('gas_density_ratio', {}).get('value', float('nan')):.3f} | "
                     f"{100 * tu.get('error', float('nan')):.1f} % | {s.get('steps', '')} | {s.get('wall_s', float('nan')):.0f} |")
        h5 = WORK / f"static_nx{n}" / "result.h5"
        if h5.exists():
            with h5py.File(h5) as fh:
                if "series/static_drop" in fh:
                    g = fh["series/static_drop"]
                    curves[per] = {k: g[k][()] for k in g}
    lines += ["", "Each backend that has n-heptane, 6 per r_0 (its own Y_s, rho_g and reference K):", "",
              "| backend | Y_s | K [m^2/s] | within 3 % of the law at rho_0 until | (r_s/r_0)^2 error: at rho_0 / at the simulated rho_g | time to 0.5 | wall [s] |",
              "|---|---|---|---|---|---|---|"]
    times = {}
    for name, sets in BACKENDS.items():
        out = WORK / ("static_nx36" if name == "table" else f"static_{name}")
        s = run("static_drop.yaml", out, sets, reuse or name == "table")
        m = s.get("metrics", {})
        if "r2_error" not in m:
            early = within_law(out)
            lines.append(f"| {name} | {s.get('status')} | | {early} | | | |")
            continue
        tu = m.get("t_until_error", {})
        times[name] = tu.get("value")
        lines.append(f"| {name} | {m.get('Y_s', {}).get('value', float('nan')):.4f} | "
                     f"{m['evaporation_constant_K']['value']:.4g} | {within_law(out)} | "
                     f"{100 * m.get('r2_error_rho0', {}).get('error', float('nan')):.1f} / {100 * m['r2_error']['error']:.1f} % | "
                     f"{tu.get('value', float('nan')) * 1e3:.2f} ms ({100 * tu.get('error', float('nan')):.1f} %) | {s['wall_s']:.0f} |")
    vals = [v for v in times.values() if v]
    if len(vals) > 1:
        lines += ["", f"Spread of the time to (r_s/r_0)^2 = 0.5 over the backends: "
                      f"{100 * (max(vals) - min(vals)) / np.mean(vals):.1f} % (max - min over mean)."]
    return lines, curves


def within_law(out: Path) -> str:
    """Until when a run that did not finish stayed within 3 % of the law (rho_g = rho_0)."""
    sys.path.insert(0, str(ROOT / "plugins"))
    from probes.static_drop import law_s
    try:
        with h5py.File(out / "result.h5") as f:
            t, r2 = f["series/static_drop/t"][()], f["series/static_drop/r2_sim"][()]
            case = json.loads(f.attrs["case"])
            last = f["snapshots"][sorted(f["snapshots"])[-1]]
            liquid = (last["phase"][()] == 0) & (last["mobile"][()] == 1)
            Y_s = float(last["Y_s"][()][liquid].mean())
    except (OSError, KeyError):
        return "-"
    K = case["phases"]["gas"]["rho0"] * case["phases"]["gas"]["D_vapour"] / case["phases"]["liquid"]["rho0"] \
        * math.log(1.0 / (1.0 - Y_s))
    err = np.abs(r2 / law_s(4 * K * t / 5e-5 ** 2, 2.5) - 1.0)
    bad = t[err > 0.03]
    return f"{1e3 * (bad[0] if bad.size else t[-1]):.1f} ms (ran to {1e3 * t[-1]:.1f} ms)"


def cost_section(reuse: bool) -> tuple[list[str], dict]:
    lines = ["## Cost of evaporation (`cases/evaporating_drop.yaml`, 2D, 6 per r_0, 50 us)", "",
             "| physics | particles | steps | particle-steps/s | wall [s] | time per plugin [s] |", "|---|---|---|---|---|---|"]
    rates = {}
    for label, sets in COST.items():
        s = run("evaporating_drop.yaml", WORK / ("cost_" + label.split()[0]), sets + ("time.t_end=5e-5",), reuse)
        if s.get("status") != "completed":
            lines.append(f"| {label} | {s.get('status')} | | | | |")
            continue
        per = ", ".join(f"{k} {v:.1f}" for k, v in sorted(s["time_per_plugin_s"].items(), key=lambda kv: -kv[1])[:6])
        lines.append(f"| {label} | {s['particles']} | {s['steps']} | {s['particle_steps_per_s']:.3g} | "
                     f"{s['wall_s']:.1f} | {per} |")
        rates[label] = s["particle_steps_per_s"]
    if len(rates) == 2:
        a, b = rates["with evaporation"], rates["without (heat only)"]
        lines += ["", f"Evaporation costs {100 * (b / a - 1):.0f} % more time per particle-step "
                      f"({1e6 / a:.2f} against {1e6 / b:.2f} us)."]
    return lines, rates


def drop_section(reuse: bool) -> list[str]:
    """The evaporating drop in hot gas: its state at the end, pictures coloured by T, Y, phase."""
    from sphkit.output.pictures import snapshot
    out = WORK / "evaporating_drop"
    s = run("evaporating_drop.yaml", out, (), reuse)
    lines = ["## Evaporating drop in hot gas (`cases/evaporating_drop.yaml`, n-heptane at 300 K in nitrogen at 600 K, 2D)", ""]
    if s.get("status") != "completed":
        return lines + [f"status: {s.get('status')} {s.get('message', '')}", ""]
    m = s.get("metrics", {})
    lines += [f"{s['status']} in {s['wall_s']:.0f} s ({s['steps']} steps); evaporated "
              f"{100 * m['evaporated_fraction']['value']:.2f} % of the liquid; splits "
              f"{m['split_merge_splits']['value']:.0f}, merges {m['split_merge_merges']['value']:.0f}; "
              f"particles {m['split_merge_particles_min']['value']:.0f}..{m['split_merge_particles_max']['value']:.0f}; "
              f"gas m/m_r {m['mass_ratio_min_gas']['value']:.2f}..{m['mass_ratio_max_gas']['value']:.2f}, "
              f"liquid {m['mass_ratio_min_liquid']['value']:.3f}..{m['mass_ratio_max_liquid']['value']:.2f}; "
              f"transfer balance {m['mass_conservation']['value']:.1e}; largest density deviation "
              f"{100 * s['guards']['max_density_deviation']:.1f} %.", ""]
    with h5py.File(out / "result.h5") as fh:
        key = sorted(fh["snapshots"])[-1]
        g = fh["snapshots"][key]
        parts = {k: g[k][()] for k in g}
        t = float(g.attrs["time"])
        names = json.loads(fh.attrs["case"])["phases"]
    for field in ("T", "Y", "phase"):
        path = DOCS / f"evaporation_drop_{field}.png"
        snapshot(path, parts, list(names), t, field, 3e-4 / 36, title="evaporating drop")
        lines.append(f"![evaporating drop, {field}](evaporation_drop_{field}.png)")
    return lines + [""]


def plots(curves: dict, static: dict, rates: dict) -> None:
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    ax = axes[0]
    for (label, per), c in sorted(curves.items()):
        if label == "water, table":
            ax.plot(c["t"] * 2e-5 / 4e-6, c["flux"] / c["steady_flux"], label=f"SPH, {per:.0f} per H")
            ref = c
    if curves:
        ax.plot(ref["t"] * 2e-5 / 4e-6, ref["diffusion_transient"] / ref["steady_flux"], "k--", label="diffusion transient")
    ax.axhline(1.0, color="grey", lw=0.8)
    ax.set(xlabel="t D / H^2", ylabel="flux / seed's steady flux", ylim=(0.8, 2.1), title="Stefan tube: approach to steady state")
    ax.legend(fontsize=8)
    ax = axes[1]
    by = {}
    for (label, per), c in curves.items():
        by.setdefault(label, []).append(per)
    for label in STEFAN:
        errs = []
        for n, per, sets in STEFAN[label]:
            key = label.split(",")[0] + "_" + label.split(",")[1].strip().split()[0].lower() + f"_nx{n}"
            p = WORK / key / "summary.json"
            if p.exists():
                m = json.loads(p.read_text())["metrics"]
                if "stefan_flux" in m:
                    errs.append((per, m["stefan_flux"]["error"]))
        if errs:
            x, y = zip(*errs)
            ax.loglog(x, y, "o-", label=label)
    ax.axhline(0.02, color="r", lw=0.8, ls=":", label="goal 2 %")
    ax.set(xlabel="particles per H", ylabel="relative flux error", title="Stefan tube: resolution study")
    ax.legend(fontsize=8)
    ax = axes[2]
    for per, c in sorted(static.items()):
        ax.plot(c["t"] * 1e3, c["r2_sim"], label=f"SPH, {per:.0f} per r_0")
        if "r2_law" in c:
            ax.plot(c["t"] * 1e3, c["r2_law"], "k--", lw=0.8)
    ax.set(xlabel="t [ms]", ylabel="(r_s/r_0)^2", title="static drop (dashed: quasi-steady law)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(DOCS / "evaporation_results.png", dpi=110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reuse", action="store_true", help="only rebuild from finished runs")
    ap.add_argument("--skip", nargs="*", default=[], choices=["stefan", "static", "cost", "drop"],
                    help="sections to take from earlier runs only (as --reuse)")
    args = ap.parse_args()
    WORK.mkdir(parents=True, exist_ok=True)
    reuse = {k: args.reuse or k in args.skip for k in ("stefan", "static", "cost", "drop")}
    st, curves = stefan_section(reuse["stefan"])
    sd, static = static_section(reuse["static"])
    co, rates = cost_section(reuse["cost"])
    dr = drop_section(reuse["drop"])
    plots(curves, static, rates)
    text = ["<!-- written by benchmarks/evaporation.py: do not edit by hand -->",
            "", *st, "", *sd, "", *co, "", *dr, "![Stefan tube and static drop](evaporation_results.png)", ""]
    (DOCS / "evaporation_results.md").write_text("\n".join(text))
    page = DOCS / "evaporation.md"  # the hand-written part, then the generated one below its rule
    hand = page.read_text().split("\n---\n")[0] if page.exists() else "# Evaporation\n"
    page.write_text(hand.rstrip() + "\n\n---\n\n" + "\n".join(text[1:]))
    print("\n".join(text))


if __name__ == "__main__":
    main()
