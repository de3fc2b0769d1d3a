"""The impact regime map of a finished (or partly finished) sweep, for the docs.

    python3 benchmarks/regime_map.py [OUT] [--png docs/impact_regime_map.png]

Reads OUT/results.csv of `sphkit sweep cases/sweeps/impact_regimes.yaml` (default OUT:
benchmarks/work/sweep_impact) and draws the classifier's outcome of every finished point on
impact speed U against wall temperature T_w, with the seed's six outcomes written beside
their points, Mundo's splash threshold K = We^1/2 Re^1/4 = 57.7 (cold dry wall) as a speed,
and the Leidenfrost temperature the scenes state. Points not finished are drawn as such.
"""
from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SEED = {(2.0, 50.0): "deposition", (5.0, 50.0): "contact-splash", (50.0, 50.0): "contact-breakup",
        (1.0, 250.0): "rebound", (5.0, 250.0): "film-splash", (50.0, 250.0): "film-breakup"}
MARKERS = {"deposition": ("o", "tab:blue"), "contact-splash": ("^", "tab:orange"),
           "contact-breakup": ("*", "tab:red"), "rebound": ("s", "tab:green"),
           "film-splash": ("v", "tab:purple"), "film-breakup": ("P", "tab:brown"),
           "not-impacted": ("x", "0.5")}
RHO, SIGMA, MU, D = 692.0, 0.0188, 4.0e-4, 5.0e-5  # iso-octane, seed table; the scenes' drop
T_LEIDENFROST_C = 200.0


def mundo_speed(K: float = 57.7) -> float:
    """U at which K = We^1/2 Re^1/4 reaches K (We = rho U^2 D/sigma, Re = rho U D/mu)."""
    # K = (rho D/sigma)^1/2 (rho D/mu)^1/4 U^(5/4)
    return (K / (math.sqrt(RHO * D / SIGMA) * (RHO * D / MU) ** 0.25)) ** 0.8


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", type=Path, default=ROOT / "benchmarks" / "work" / "sweep_impact")
    ap.add_argument("--png", type=Path, default=ROOT / "docs" / "impact_regime_map.png")
    args = ap.parse_args()
    rows = list(csv.DictReader((args.out / "results.csv").open()))
    fig, ax = plt.subplots(figsize=(8.0, 4.8), dpi=110, constrained_layout=True)
    seen = set()
    for r in rows:
        U = abs(float(r["bodies.1.velocity.1"]))
        T = float(r["bodies.2.temperature"]) - 273.15
        outcome = r.get("outcome") or ""
        if r["status"] != "completed" or not outcome:
            ax.scatter([U], [T], marker="o", facecolors="none", edgecolors="0.6", s=60,
                       label=None if "not run" in seen else "not finished")
            seen.add("not run")
            continue
        marker, colour = MARKERS.get(outcome, ("D", "k"))
        ax.scatter([U], [T], marker=marker, color=colour, s=90, label=None if outcome in seen else outcome)
        seen.add(outcome)
    for (U, T), label in SEED.items():
        ax.annotate(f"seed: {label}", (U, T), textcoords="offset points", xytext=(-20, 9), fontsize=7, color="0.25")
    u_m = mundo_speed()
    ax.axvline(u_m, color="tab:red", ls="--", lw=1)
    ax.text(u_m * 1.05, 105, f"Mundo K = 57.7\n(U = {u_m:.1f} m/s)", fontsize=7, color="tab:red")
    ax.axhline(T_LEIDENFROST_C, color="tab:green", ls=":", lw=1)
    ax.text(1.02, T_LEIDENFROST_C + 4, "stated Leidenfrost temperature 200 °C", fontsize=7, color="tab:green")
    ax.set_xscale("log")
    ax.set_xlabel("impact speed U [m/s]")
    ax.set_ylabel("wall temperature T_w [°C]")
    ax.set_ylim(20, 290)
    ax.set_title("iso-octane drop, D = 50 µm, 2D, 8 particles per D: classifier outcome", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    ax.grid(alpha=0.3, which="both")
    fig.savefig(args.png)
    print(args.png)


if __name__ == "__main__":
    main()
