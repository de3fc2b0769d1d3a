"""Multiphase validation runs (square drop, drop at rest at two density ratios with both
formulations, sessile drops) and docs/multiphase.md with their numbers and pictures.

    python3 benchmarks/multiphase.py            # runs everything (about 15 minutes on 2 cores)
    python3 benchmarks/multiphase.py --reuse    # only rebuild the page from finished runs
    python3 benchmarks/multiphase.py --only sessile60 sessile90   # rerun some, reuse the rest
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
WORK = ROOT / "benchmarks" / "work" / "multiphase"
WATER = ["--set", "materials.pair=water/air"]
SEED = ["--set", "physics.momentum.pressure_form=seed", "--set", "physics.continuity.form=mass"]
RUNS = {
    "rest_io": ("drop_in_gas_rest.yaml", []),
    "rest_wa": ("drop_in_gas_rest.yaml", WATER),
    "rest_io_seed": ("drop_in_gas_rest.yaml", SEED),
    "rest_wa_seed": ("drop_in_gas_rest.yaml", WATER + SEED),
    "square40": ("square_drop.yaml", ["--set", "resolution.nx=71", "--set", "time.t_end=4e-3"]),
    "square40_av": ("square_drop.yaml", ["--set", "resolution.nx=71", "--set", "time.t_end=4e-3",
                                         "--set", "physics.momentum.alpha=0.05", "--set", "output.pictures=0"]),
    **{f"sessile{t}": ("sessile_drop.yaml", ["--set", f"physics.surface_tension.contact_angle={t}"])
       for t in (60, 90, 120)},
    "cube16": ("cube_drop.yaml", []),
    "impact": ("drop_impact.yaml", []),
    "sessile120_extrapolated": ("sessile_drop.yaml", ["--set", "physics.surface_tension.contact_angle=120",
                                                      "--set", "physics.momentum.wall_pressure=extrapolated"]),
}
LABELS = {"rest_io": "iso-octane/air (577), Hu-Adams", "rest_wa": "water/air (833), Hu-Adams",
          "rest_io_seed": "iso-octane/air (577), seed form", "rest_wa_seed": "water/air (833), seed form"}


def run(name: str, case: str, extra: list[str]) -> None:
    out = WORK / name
    cmd = [sys.executable, "-m", "sphkit.cli", "run", str(ROOT / "cases" / case), "--out", str(out),
           "--overwrite", "--quiet", *extra]
    print(" ".join(cmd[2:]), flush=True)
    subprocess.run(cmd, check=False)


def summary(name: str) -> dict | None:
    f = WORK / name / "summary.json"
    return json.loads(f.read_text()) if f.exists() else None


DROP_METRICS = ("radius_error", "shape_deviation", "pressure_jump", "spurious_speed", "spurious_speed_drop",
                "escaped_particles")


def drop_table(metrics: dict) -> list[str]:
    """Markdown rows of drop_check's metrics (those the run has)."""
    rows = ["| metric | value | reference | error | goal |", "|---|---|---|---|---|"]
    for k in DROP_METRICS:
        if k in metrics:
            v = metrics[k]
            rows.append(f"| {k} | {v['value']:.4g} | {v['reference']:.4g} | {v['error']:.4g} | {v['tolerance']:.3g} |")
    return rows


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--reuse", action="store_true", help="do not run; use the finished runs in the work folder")
    p.add_argument("--only", nargs="+", choices=sorted(RUNS), help="run only these, reuse the others")
    args = p.parse_args()
    WORK.mkdir(parents=True, exist_ok=True)
    if not args.reuse:
        for name, (case, extra) in RUNS.items():
            if args.only is None or name in args.only:
                run(name, case, extra)
    lines = ["# Multiphase: density ratio 577-833, surface tension, wetting", "",
             "Produced by `python3 benchmarks/multiphase.py`; every run is `sphkit run` of a case in "
             "`cases/` with the overrides listed. Errors are those of `summary.json` (drop_check, "
             "contact_angle_check).", ""]
    lines += ["## Drop at rest for 10 capillary times (D = 50 µm, 40 particles across the box, 20 across the drop)", "",
              "| pair, formulation | status | steps | escaped particles | centroid drift / R | radius error | Laplace jump error | max speed × μ/σ | max KE [J/m] |",
              "|---|---|---|---|---|---|---|---|---|"]
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=110)
    for name in ("rest_io", "rest_wa", "rest_io_seed", "rest_wa_seed"):
        s = summary(name)
        if s is None:
            lines.append(f"| {LABELS[name]} | not run | | | | | | | |")
            continue
        m = s["metrics"]
        if m:
            lines.append(f"| {LABELS[name]} | {s['status']} | {s['steps']} | {m['escaped_particles']['value']} | "
                         f"{m['centroid_drift']['error']:.2e} | {m['radius_error']['error']:.3f} | "
                         f"{m['pressure_jump']['error']:.3f} | {m['spurious_speed']['value']:.2e} | "
                         f"{m['max_kinetic_energy']['value']:.2e} |")
        else:
            lines.append(f"| {LABELS[name]} | {s['status']}: {s['message'][:90]} | {s['steps']} | | | | | | |")
        with h5py.File(WORK / name / "result.h5") as f:
            if "series/drop_check" in f:
                g = f["series/drop_check"]
                ax.semilogy(g["t"][()] * 1e6, g["kinetic_energy"][()] + 1e-16, label=LABELS[name])
        for pic in ("t0000.png", "final.png"):
            src = WORK / name / "pictures" / pic
            if src.exists():
                shutil.copy(src, DOCS / f"multiphase_{name}_{pic}")
    ax.set_xlabel("t [µs]")
    ax.set_ylabel("kinetic energy [J/m]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(DOCS / "multiphase_drop_at_rest_ke.png")
    plt.close(fig)
    lines += ["", "Both drops start from a uniform pressure: the Laplace jump is found, not imposed. The "
              "Hu-Adams runs use the default interface repulsion, 0.05 sigma/R_L (on because the "
              "kernel-scale Ohnesorge number is below 1), and the automatic background pressure "
              "3 rho_l U_ref^2; measurements behind them in [interface.md](interface.md). The "
              "centroid drift is the momentum error of the surface force where it is not removed "
              "(physics.surface_tension.zero_net_force; on by default without walls since December 17: "
              "the water drop drifted 0.16 R before, 9e-5 R after). The seed's plain form (mass continuity, "
              "(p_a + p_b)/(rho_a rho_b)) fails within a few steps at both ratios.",
              "", "![kinetic energy of the drop at rest](multiphase_drop_at_rest_ke.png)", ""]
    for name in ("rest_io", "rest_wa", "rest_io_seed", "rest_wa_seed"):
        if (DOCS / f"multiphase_{name}_final.png").exists():
            lines.append(f"{LABELS[name]}: start ![start](multiphase_{name}_t0000.png) end ![end](multiphase_{name}_final.png)")
            lines.append("")
    s = summary("square40")
    lines += ["## Square drop relaxing to a circle (40 particles across the final diameter, t = 4 ms ≈ 2.5 capillary times)", ""]
    if s and s["metrics"]:
        m = s["metrics"]
        lines += drop_table(m)
        for pic in ("t0000.png", "final.png", "series_drop_check.png"):
            src = WORK / "square40" / "pictures" / pic
            if src.exists():
                shutil.copy(src, DOCS / f"multiphase_square_{pic}")
        lines += ["", "start ![start](multiphase_square_t0000.png) end ![end](multiphase_square_final.png)", ""]
        av = summary("square40_av")
        if av and av["metrics"]:
            m2 = av["metrics"]
            lines += ["With Monaghan artificial viscosity alpha = 0.05 (`physics.momentum.alpha=0.05`; it acts "
                      "mostly in the gas, whose sound speed is 29 times the liquid's): spurious speed "
                      f"{m2['spurious_speed']['value']:.3g} sigma/mu_l (against {m['spurious_speed']['value']:.3g}), "
                      f"Laplace jump error {m2['pressure_jump']['error']:.4f}, radius error "
                      f"{m2['radius_error']['error']:.4f}"
                      + (f", the drop's own largest speed {m2['spurious_speed_drop']['value']:.3g} sigma/mu_l"
                         if "spurious_speed_drop" in m2 else "")
                      + ". The largest speeds are in the gas; the liquid's (spurious_speed_drop) are "
                      "about ten times smaller and still falling at 4 ms.", ""]
    else:
        lines.append(f"not available ({s['status'] if s else 'not run'})")
    s = summary("cube16")
    lines += ["## Cube relaxing to a sphere (3D, 8 particles along the side, about 10 across the sphere, 3 ms)", ""]
    if s and s["metrics"]:
        m = s["metrics"]
        lines += drop_table(m)
        lines += ["", f"{s['steps']} steps, {s.get('wall_s', float('nan')):.0f} s on this machine. "
                  "The resolution is coarse (the sphere is 10 particles across); no convergence study in 3D yet.", ""]
        for pic in ("t0000.png", "final.png"):
            src = WORK / "cube16" / "pictures" / pic
            if src.exists():
                shutil.copy(src, DOCS / f"multiphase_cube_{pic}")
        lines += ["start ![start](multiphase_cube_t0000.png) end ![end](multiphase_cube_final.png)", ""]
    else:
        lines.append(f"not available ({s['status'] if s else 'not run'})")
    lines += ["", "## Sessile drop (free-slip wall, imposed static contact angle, 6 ms, 10 particles per radius)", "",
              "Angle from the cap's area and height (robust); in brackets the base-width estimate "
              "tan(theta/2) = 2H/w, which particles creeping along the wall pull down. The last row "
              "is the 120 deg drop with the wall's Adami pressure in the pair term "
              "(`physics.momentum.wall_pressure=extrapolated`) instead of each particle's own: the "
              "Adami pressure mixes the liquid's Laplace pressure with the gas's at the contact line, "
              "and its fall along the wall pushes the drop's bottom row outward.", "",
              "| imposed angle | measured angle | error [deg] | goal [deg] |", "|---|---|---|---|"]
    for t in (60, 90, 120, "120_extrapolated"):
        s = summary(f"sessile{t}")
        if s and s["metrics"]:
            v = s["metrics"]["contact_angle_deg"]
            w = s["metrics"].get("contact_angle_from_base_deg", {"value": float("nan")})
            label = str(t).replace("_extrapolated", ", Adami wall pressure")
            lines.append(f"| {label} | {v['value']:.1f} ({w['value']:.1f}) | {v['error']:.1f} | {v['tolerance']:.0f} |")
            src = WORK / f"sessile{t}" / "pictures" / "final.png"
            if src.exists():
                shutil.copy(src, DOCS / f"multiphase_sessile{t}_final.png")
        else:
            lines.append(f"| {t} | {s['status'] if s else 'not run'} | | |")
    lines += ["", " ".join(f"![{t}](multiphase_sessile{t}_final.png)" for t in (60, 90, 120)), ""]
    s = summary("impact")
    lines += ["", "## Drop impact, first look (iso-octane, D = 50 µm, U = 2 m/s, isothermal, 2D planar, 16 particles across)", ""]
    if s and s["metrics"]:
        m = s["metrics"]
        lines += [f"We = {m['weber']['value']:.1f}, Re = {m['reynolds']['value']:.0f}. Largest spreading factor "
                  f"beta_max = {m['beta_max']['value']:.2f} at t = {m['t_beta_max']['value']:.2f} D/U; apex height "
                  f"at the end (3 D/U) {m['final_height']['value']:.2f} D; {s['steps']} steps, {s['wall_s']:.0f} s. "
                  f"For orientation only, Pasandideh-Fard et al.'s axisymmetric correlation gives "
                  f"{m['beta_max']['reference']:.2f} at theta = 90 deg; for the same film thickness t a planar "
                  "drop covers a wider base (W t = pi D^2/4 against pi W^2 t/4 = pi D^3/6), so this is no validation. Heat, evaporation and the regime map "
                  "are not in this run.", ""]
        for pic in ("t0001.png", "t0002.png", "final.png", "series_impact_spreading.png"):
            src = WORK / "impact" / "pictures" / pic
            if src.exists():
                shutil.copy(src, DOCS / f"multiphase_impact_{pic}")
        lines += [" ".join(f"![{p}](multiphase_impact_{p})" for p in ("t0001.png", "t0002.png", "final.png",
                                                                    "series_impact_spreading.png")), ""]
    else:
        lines.append(f"not available ({s['status'] if s else 'not run'})")
    study = DOCS / "multiphase_convergence.md"
    if study.exists():  # written by benchmarks/convergence.py
        lines += ["", study.read_text()]
    (DOCS / "multiphase.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
