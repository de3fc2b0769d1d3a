"""The benchmark sections: each runs its cases, returns raw numbers and a markdown section."""
from __future__ import annotations

import json
import platform
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

KO = np.array([(0.381, 1.111), (0.769, 1.252), (1.153, 1.505), (1.537, 1.892),
               (1.935, 2.241), (2.323, 2.615), (2.719, 3.003)])  # Koshizuka & Oka, T <= 3


@dataclass
class Context:
    sphkit: Callable
    pysph: Callable | None
    work: Path
    docs: Path


def _fresh(path: Path) -> Path:
    if path.exists():
        shutil.rmtree(path)
    return path


def _machine() -> str:
    import os
    return f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"


def _finish_error_plot(fig, ax, ylabel: str, title: str, path: Path) -> None:
    """Axes, grid and legend of an error-against-wall-time plot, then save it."""
    ax.set_xlabel("wall time without compilation [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


# --- Taylor-Green ---------------------------------------------------------------------------

def taylor_green(ctx: Context) -> dict:
    """sphkit and PySPH (EDAC, WCSPH) at nx = 25, 50, 100 to t = 0.5, Re = 100."""
    ctx.sphkit("taylor_green.yaml", _fresh(ctx.work / "tg_warm"), "resolution.nx=10", "time.t_end=0.01")
    rows = []
    for nx in (25, 50, 100):
        s = ctx.sphkit("taylor_green.yaml", _fresh(ctx.work / f"tg{nx}"), f"resolution.nx={nx}",
                       "time.t_end=0.5", "output.pictures=0", "output.snapshots=1")
        m = s["metrics"]
        rows.append({"code": "sphkit", "scheme": "sphkit (cubic spline, h=1.3dx, delta-SPH + shifting)",
                     "nx": nx, "particles": s["particles"], "steps": s["steps"],
                     "run_s": s["wall_s"] - s["compile_s"], "compile_s": s["compile_s"],
                     "l1": m["l1_speed"]["error"], "linf": m["max_speed_decay"]["error"],
                     "ke_rate_err": m["ke_decay_rate"]["error"]})
        print(rows[-1], flush=True)
    if ctx.pysph:
        for scheme in ("edac", "wcsph"):
            ctx.pysph("taylor_green", _fresh(ctx.work / f"pysph_tg_warm_{scheme}"), "--scheme", scheme,
                      "--re", "100", "--tf", "0.01", "--nx", "10", "--openmp")
            for nx in (25, 50, 100):
                out = _fresh(ctx.work / f"pysph_tg_{scheme}_{nx}")
                r = ctx.pysph("taylor_green", out, "--scheme", scheme, "--re", "100", "--tf", "0.5",
                              "--nx", str(nx), "--openmp")
                res = np.load(out / "results.npz")
                last = r["files"][-1]
                rows.append({"code": "pysph", "scheme": f"PySPH 1.0b2 {scheme} (quintic, h=dx)",
                             "nx": nx, "particles": nx * nx, "steps": last["count"],
                             "run_s": r["run_s"], "compile_s": None,
                             "l1": float(res["l1"][-1]), "linf": float(res["linf"][-1]),
                             "ke_rate_err": None})
                print(rows[-1], flush=True)
    for r in rows:
        r["particle_steps_per_s"] = r["particles"] * r["steps"] / r["run_s"]
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=110)
    for scheme in dict.fromkeys(r["scheme"] for r in rows):
        sel = [r for r in rows if r["scheme"] == scheme]
        ax.loglog([r["run_s"] for r in sel], [r["l1"] for r in sel], "o-", label=scheme)
        for r in sel:
            ax.annotate(str(r["nx"]), (r["run_s"], r["l1"]), fontsize=7, xytext=(3, 3),
                        textcoords="offset points")
    _finish_error_plot(fig, ax, "L1 error of |u| at t = 0.5", "Taylor-Green, Re = 100 (labels: nx)",
                       ctx.docs / "benchmarks_taylor_green.png")
    lines = ["## Taylor–Green vortex, Re = 100, t = 0.5", "",
             "Error as PySPH's example defines it: L1 = mean|‖u‖ − ‖u_exact‖| / mean ‖u_exact‖, "
             "and the max-speed decay error |max‖u‖ − U e^{bt}| / (U e^{bt}). Wall time excludes "
             "compilation (sphkit: `wall_s − compile_s` of summary.json; PySPH: its own `Run took`). "
             "PySPH runs with `--openmp` on the same cores.", "",
             "| code / scheme | nx | particles | steps | run s | particle-steps/s | L1 | max-speed err | KE-rate err |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ke = f"{r['ke_rate_err']:.4f}" if r["ke_rate_err"] is not None else "–"
        lines.append(f"| {r['scheme']} | {r['nx']} | {r['particles']} | {r['steps']} | {r['run_s']:.1f} | "
                     f"{r['particle_steps_per_s']:.3g} | {r['l1']:.4f} | {r['linf']:.4f} | {ke} |")
    ratio_lines = []
    for nx in (25, 50, 100):
        ours = next(r for r in rows if r["code"] == "sphkit" and r["nx"] == nx)
        for r in rows:
            if r["code"] == "pysph" and r["nx"] == nx:
                ratio_lines.append(f"| {nx} | {r['scheme']} | {r['run_s'] / ours['run_s']:.2f} | "
                                   f"{r['l1'] / ours['l1']:.1f} |")
    if ratio_lines:
        lines += ["", "Ratios (PySPH / sphkit; above 1 means sphkit is faster or more accurate):", "",
                  "| nx | peer | wall-time ratio | L1 ratio |", "|---|---|---|---|"] + ratio_lines
    comp = [r["compile_s"] for r in rows if r["code"] == "sphkit"]
    lines += ["", f"sphkit compile time after the warm-up run (numba cache load): "
                  f"{', '.join(f'{c:.2f} s' for c in comp)}.", "",
              "![error against wall time](benchmarks_taylor_green.png)", ""]
    return {"rows": rows, "markdown": "\n".join(lines)}


# --- Dam break ------------------------------------------------------------------------------

def _front_error(T: np.ndarray, Z: np.ndarray) -> tuple[float, float]:
    z = np.interp(KO[:, 0], T, Z)
    err = np.abs(z - KO[:, 1]) / KO[:, 1]
    return float(err.mean()), float(err.max())


def dam_break(ctx: Context) -> dict:
    """sphkit's Koshizuka & Oka case and PySPH's dam_break_2d at the same dx/a = 0.03."""
    rows, curves = [], {}
    a = 0.146
    t_scale = np.sqrt(2 * 9.81 / a)
    t_end = 2.5 * np.sqrt(2 * 9.81 / 1.0) / t_scale  # PySPH's tf = 2.5 s at a = 1 m, same T
    ctx.sphkit("dam_break.yaml", _fresh(ctx.work / "db_warm"), "time.t_end=0.005", "output.pictures=0")
    s = ctx.sphkit("dam_break.yaml", _fresh(ctx.work / "db"), f"resolution.dx={0.03 * a}",
                   f"time.t_end={t_end}", "output.pictures=4")
    import h5py
    with h5py.File(ctx.work / "db" / "result.h5") as f:
        T, Z = f["series/dam_break_front/T"][()], f["series/dam_break_front/Z_over_a"][()]
    curves["sphkit"] = (T, Z)
    mean, mx = _front_error(T, Z)
    rows.append({"code": "sphkit", "particles": s["particles"], "steps": s["steps"],
                 "t_reached_T": float(T[-1]), "status": s["status"], "run_s": s["wall_s"] - s["compile_s"],
                 "front_mean_err": mean, "front_max_err": mx})
    for src in (ctx.work / "db" / "pictures").glob("t*.png"):
        shutil.copy(src, ctx.docs / f"dam_break_{src.name}")
    if ctx.pysph:
        ctx.pysph("dam_break_2d", _fresh(ctx.work / "pysph_db_warm"), "--tf", "0.002", "--openmp")
        out = _fresh(ctx.work / "pysph_db")
        r = ctx.pysph("dam_break_2d", out, "--openmp")
        files = r["files"]
        status = "completed" if r["completed"] else f"stopped early at t = {files[-1]['t']:.3f} s"
        dx = 0.03
        T = np.array([f["t"] for f in files]) * np.sqrt(2 * 9.81 / 1.0)
        Z = np.array([f["arrays"]["fluid"]["x"].max() + dx / 2 for f in files])
        curves["PySPH dam_break_2d"] = (T, Z)
        mean, mx = _front_error(T, Z)
        n = sum(len(v["x"]) for v in files[-1]["arrays"].values())
        run_s = r["run_s"]
        rows.append({"code": "pysph", "particles": n, "steps": files[-1]["count"],
                     "t_reached_T": float(T[-1]), "status": status, "run_s": run_s,
                     "front_mean_err": mean, "front_max_err": mx})
    # the first span, T = 2.2: PySPH --tf 0.5 (a = 1 m), sphkit t_end = 0.1907 s (a = 0.146 m)
    # (best of three runs each: on this shared 2-core machine single runs of 5 s scatter by 20 %)
    t_short = 0.5 * np.sqrt(2 * 9.81 / 1.0) / t_scale
    for label, extra in (("sphkit", []), ("sphkit, cfl 0.3", ["time.cfl=1.2"])):
        # cfl 0.3: PySPH's acoustic CFL (0.3 h/c); sphkit's default is 0.25
        runs = [ctx.sphkit("dam_break.yaml", _fresh(ctx.work / "db_short"), f"resolution.dx={0.03 * a}",
                           f"time.t_end={t_short}", "output.pictures=0", "output.snapshots=1", *extra)
                for _ in range(3)]
        s = min(runs, key=lambda x: x["loop_s"])
        rows.append({"code": label, "span": "T <= 2.2", "particles": s["particles"], "steps": s["steps"],
                     "t_reached_T": s["t_end"] * t_scale, "status": s["status"], "run_s": s["loop_s"],
                     "all_run_s": [x["loop_s"] for x in runs],
                     "front_mean_err": s["metrics"]["front_mean_error"]["value"],
                     "front_max_err": s["metrics"]["front_max_error"]["value"]})
    if ctx.pysph:
        runs = [ctx.pysph("dam_break_2d", _fresh(ctx.work / "pysph_db_short"), "--openmp", "--tf", "0.5")
                for _ in range(3)]
        r = min(runs, key=lambda x: x["run_s"])
        files = r["files"]
        n = sum(len(v["x"]) for v in files[-1]["arrays"].values())
        rows.append({"code": "pysph", "span": "T <= 2.2", "particles": n, "steps": files[-1]["count"],
                     "t_reached_T": files[-1]["t"] * np.sqrt(2 * 9.81 / 1.0),
                     "status": "completed" if r["completed"] else "stopped early", "run_s": r["run_s"],
                     "all_run_s": [x["run_s"] for x in runs], "front_mean_err": None, "front_max_err": None})
    for r in rows:
        r.setdefault("span", "whole run")
        r["particle_steps_per_s"] = r["particles"] * r["steps"] / r["run_s"] if r["run_s"] else None
        r["T_per_wall_s"] = r["t_reached_T"] / r["run_s"] if r["run_s"] else None
        print(r, flush=True)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=110)
    for name, (T, Z) in curves.items():
        ax.plot(T, Z, label=name)
    ax.plot(KO[:, 0], KO[:, 1], "ko", label="Koshizuka & Oka (1996)")
    ax.set_xlim(0, 4)
    ax.set_ylim(0.9, 4.2)
    ax.set_xlabel("T = t sqrt(2g/a)")
    ax.set_ylabel("Z / a")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(ctx.docs / "benchmarks_dam_break.png")
    plt.close(fig)
    lines = ["## Dam break (Koshizuka & Oka), dx = 0.03 a", "",
             "sphkit: `cases/dam_break.yaml` (a = 0.146 m) run to the same T = t√(2g/a) = 11.1 as "
             "PySPH's `dam_break_2d` (a = 1 m, tf = 2.5 s, WCSPH, `--openmp`). Front Z = max x of the "
             "fluid + dx/2 for both; errors against the seven measured points with T ≤ 3. Run "
             "times exclude compilation (sphkit: the loop time of summary.json for the short span). "
             "The second span stops both at T = 2.2 (PySPH `--tf 0.5`, sphkit `time.t_end=0.1907`), best "
             "of three runs each (all three in docs/bench/dam_break.json); its front errors cover T ≤ 2.2.", "",
             "| code | span | particles | steps | reached T | status | run s | particle-steps/s | T per wall s | front mean err | front max err |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        pss = f"{r['particle_steps_per_s']:.3g}" if r["particle_steps_per_s"] else "–"
        rs = f"{r['run_s']:.1f}" if r["run_s"] else "–"
        fm = f"{r['front_mean_err']:.3f}" if r["front_mean_err"] is not None else "–"
        fx = f"{r['front_max_err']:.3f}" if r["front_max_err"] is not None else "–"
        lines.append(f"| {r['code']} | {r['span']} | {r['particles']} | {r['steps']} | {r['t_reached_T']:.2f} | "
                     f"{r['status']} | {rs} | {pss} | {r['T_per_wall_s']:.3f} | {fm} | {fx} |")
    spans = {}
    for r in rows:
        spans.setdefault(r["span"], {})[r["code"]] = r["T_per_wall_s"]
    ratios = [f"{span}: {v['sphkit'] / v['pysph']:.2f}" for span, v in spans.items()
              if "sphkit" in v and "pysph" in v]
    if ratios:
        lines += ["", "Simulated T per wall second, sphkit / PySPH (above 1: sphkit faster): "
                  + "; ".join(ratios) + "."]
    lines += ["", "![front position](benchmarks_dam_break.png)", ""]
    return {"rows": rows, "markdown": "\n".join(lines)}


# --- Diffusion: heat and species ------------------------------------------------------------

def diffusion(ctx: Context) -> dict:
    """Convergence of the heat and species cases across three resolutions."""
    studies = [
        ("heat_conduction_1d.yaml", "T_l2_error", "resolution.nx", [25, 50, 100], "nx"),
        ("species_diffusion_1d.yaml", "Y_l2_error", "resolution.nx", [25, 50, 100], "nx"),
        ("heat_interface_1d.yaml", "T_l2_error", "resolution.nx", [25, 50, 100], "nx"),
        ("heated_wall_2d.yaml", "T_l2_error", "resolution.dx", [1e-4, 5e-5, 2.5e-5], "dx"),
    ]
    for case, *_ in studies:  # compile or load every kernel first
        ctx.sphkit(case, _fresh(ctx.work / "diff_warm"), "output.pictures=0")
    rows = []
    for case, metric, key, values, label in studies:
        for v in values:
            s = ctx.sphkit(case, _fresh(ctx.work / f"diff_{case}_{v}"), f"{key}={v}", "output.pictures=0")
            rows.append({"case": case.removesuffix(".yaml"), "resolution": f"{label} = {v:g}",
                         "dx": s["dx"], "particles": s["particles"], "steps": s["steps"],
                         "run_s": s["wall_s"] - s["compile_s"], "error": s["metrics"][metric]["error"],
                         "max_error": s["metrics"][metric.replace("l2", "max")]["error"]})
            print(rows[-1], flush=True)
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=110)
    lines = ["## Heat conduction and species diffusion", "",
             "L2 error of the profile against the erf / erfc / two-media solutions, in units of the "
             "initial jump; order = log2 of the error ratio per halving of dx.", "",
             "| case | resolution | particles | steps | run s | L2 error | max error | order |",
             "|---|---|---|---|---|---|---|---|"]
    for case in dict.fromkeys(r["case"] for r in rows):
        sel = [r for r in rows if r["case"] == case]
        ax.loglog([r["run_s"] for r in sel], [r["error"] for r in sel], "o-", label=case)
        for i, r in enumerate(sel):
            order = "" if i == 0 else f"{np.log(sel[i - 1]['error'] / r['error']) / np.log(sel[i - 1]['dx'] / r['dx']):.2f}"
            lines.append(f"| {case} | {r['resolution']} | {r['particles']} | {r['steps']} | {r['run_s']:.2f} | "
                         f"{r['error']:.2e} | {r['max_error']:.2e} | {order} |")
    _finish_error_plot(fig, ax, "L2 error / jump", "Diffusion cases at three resolutions",
                       ctx.docs / "benchmarks_diffusion.png")
    lines += ["", "![error against wall time](benchmarks_diffusion.png)", ""]
    return {"rows": rows, "markdown": "\n".join(lines)}


ALL: dict[str, Callable[[Context], dict]] = {"taylor_green": taylor_green, "dam_break": dam_break,
                                             "diffusion": diffusion}


def _pair_loops_markdown(d: dict) -> str:
    t = d["taylor_green_nx200"]
    lines = ["## Generated pair loops against a hand-written loop", "",
             "`python3 benchmarks/pair_loops.py`: the rates pass that sphkit generates from the pair "
             "terms of continuity (mass form, δ-SPH) and momentum (seed form, gravity), against the "
             "same arithmetic written by hand as one numba loop (geometry on the fly), on the same "
             f"particles and pair list, {d['threads']} threads, median of 20 calls.", "",
             "| case | particles | listed pairs | generated | hand-written | ratio |", "|---|---|---|---|---|---|",
             f"| Taylor–Green nx = 200 | {t['particles']} | {t['listed_pairs']} | "
             f"{t['generated_ns_per_pair']:.2f} ns/pair | {t['hand_written_ns_per_pair']:.2f} ns/pair | "
             f"{t['ratio']:.2f} |", "",
             f"The two agree to {t['max_rel_difference']:.1e} (relative). Other rates passes, per listed pair:", "",
             "| case | particles | listed pairs | ns per pair | terms |", "|---|---|---|---|---|"]
    for name in ("square_drop_nx100", "dam_break_a33"):
        r = d[name]
        terms = " / ".join(", ".join(p) for p in r["terms"])
        lines.append(f"| {name} | {r['particles']} | {r['listed_pairs']} | {r['ns_per_pair']:.2f} | {terms} |")
    return "\n".join(lines + [""])


def _threads_markdown(d: dict) -> str:
    lines = ["## Threads beside a competing process", "",
             f"`python3 benchmarks/threads.py`: the dam break for {d['steps']} steps in a fresh process, "
             "alone and beside one CPU-bound Python busy loop, steps per second over the loop. "
             "`auto` is sphkit's default (`sphkit.threads.Tuner`: it times the steps and, after its "
             "first window and then every 2 s (doubling while the choice holds), runs a window of at "
             "least 12 steps and 0.15 s with the other thread count, keeping the one with the shorter "
             "mean step by 10 %). `2 threads` is numba's OpenMP layer as it comes; `passive` sets "
             "OMP_WAIT_POLICY=PASSIVE. Single runs scatter by 20-30 % on this machine.", "",
             "| size | particles | setting | alone steps/s | beside a competitor | slowdown |",
             "|---|---|---|---|---|---|"]
    for r in d["rows"]:
        lines.append(f"| {r['size']} | {r['particles']} | {r['setting']} | {r['alone_steps_per_s']:.0f} | "
                     f"{r['busy_steps_per_s']:.0f} | {r['slowdown']:.2f} |")
    return "\n".join(lines + [""])


def _versions_markdown(d: dict) -> str:
    lines = ["## Before and after the pair-term loops", "",
             "`python3 benchmarks/compare_versions.py --baseline-python ...`: each case in a fresh process "
             "per version, first with empty numba and loop caches (cold), then warm. `start-up` is "
             "wall time minus loop time (setup, compilation or cache loading, output).", "",
             "| case | version | particles | steps | loop s (warm) | particle-steps/s (warm) | start-up cold s | start-up warm s |",
             "|---|---|---|---|---|---|---|---|"]
    for case, versions in d.items():
        for v, r in versions.items():
            c, w = r["cold"], r["warm"]
            lines.append(f"| {case} | {v} | {w['particles']} | {w['steps']} | {w['loop_s']:.2f} | "
                         f"{w['particle_steps_per_s']:.3g} | {c['wall_s'] - c['loop_s']:.1f} | "
                         f"{w['wall_s'] - w['loop_s']:.1f} |")
    return "\n".join(lines + [""])


EXTRA = {"pair_loops": _pair_loops_markdown, "threads": _threads_markdown, "versions": _versions_markdown}


def write_markdown(store: Path, path: Path) -> None:
    parts = ["# Benchmarks", "",
             "Produced by `python3 benchmarks/run_benchmarks.py [SECTION ...]` and the scripts named "
             "in each section; raw numbers in `docs/bench/*.json`. Machine of the last run: "
             f"{_machine()}.", ""]
    for name in ALL:
        f = store / f"{name}.json"
        if f.exists():
            parts.append(json.loads(f.read_text())["markdown"])
    for name, render in EXTRA.items():
        f = store / f"{name}.json"
        if f.exists():
            parts.append(render(json.loads(f.read_text())))
    path.write_text("\n".join(parts) + "\n")
