"""Pictures of drop-impact runs: snapshots by phase and temperature, a GIF, the time series.

    python3 benchmarks/impact_gallery.py RUN_DIR [RUN_DIR ...] [--out docs/impact]

For each finished run directory (sphkit run's output) writes, into OUT:
  <name>_final.png     phase | temperature side by side at the last snapshot, axes in D
  <name>_beta_max.png  the same at the snapshot nearest the largest spreading
  <name>.gif           every snapshot, the same two panels (matplotlib + pillow)
  <name>_series.png    spreading factor, wetted width, film gap, evaporated fraction against t U/D
The frame is the region the liquid ever occupies (plus a margin), the same in every frame.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402

import sphkit  # noqa: E402


def scales(run) -> tuple[float, float, int, list[str]]:
    """(D, U, liquid phase index, phase names) of an impact run."""
    m = run.metrics
    case = run.case
    names = run.phase_names
    probe = case["analysis"].get("impact_outcome") or case["analysis"].get("impact_spreading")
    return float(m["drop_diameter"]["value"]), float(m["impact_speed"]["value"]), names.index(probe["phase"]), names


def frame_box(run, k: int, D: float) -> tuple[float, float, float, float]:
    """x0, x1, y0, y1 (in D) that hold the liquid of every snapshot, with a margin."""
    lo, hi = np.full(2, np.inf), np.full(2, -np.inf)
    for i in range(len(run.snapshots)):
        s = run.snapshot(i)
        liq = (s["phase"] == k) & (s["mobile"] == 1)
        if liq.any():
            lo = np.minimum(lo, s["x"][liq].min(axis=0))
            hi = np.maximum(hi, s["x"][liq].max(axis=0))
    pad = 0.25 * D
    dlo, dhi = run.case["domain"]["lo"], run.case["domain"]["hi"]  # strays past the lid: off the frame
    return (max(lo[0] - pad, dlo[0]) / D, min(hi[0] + pad, dhi[0]) / D, -0.3,
            min(hi[1] + pad, dhi[1] + 0.3 * D) / D)


def draw(axes, s: dict, k: int, names: list[str], D: float, box, T_range, size: float):
    """Phase on the left panel, temperature on the right; walls grey."""
    x = s["x"] / D
    fluid = s["mobile"] == 1
    inside = (x[:, 0] > box[0]) & (x[:, 0] < box[1]) & (x[:, 1] > box[2]) & (x[:, 1] < box[3])
    wall, fl = ~fluid & inside, fluid & inside
    out = None
    for ax in axes:
        ax.clear()
        ax.scatter(x[wall, 0], x[wall, 1], s=size, c="0.6", marker="s", linewidths=0)
        ax.set_xlim(box[0], box[1])
        ax.set_ylim(box[2], box[3])
        ax.set_aspect("equal")
        ax.set_xlabel("x / D")
    liquid = fl & (s["phase"] == k)
    gas = fl & (s["phase"] != k)
    axes[0].scatter(x[gas, 0], x[gas, 1], s=size, c="#9ecae1", linewidths=0, label=names[1 - k] if len(names) == 2 else "gas")
    axes[0].scatter(x[liquid, 0], x[liquid, 1], s=size, c="#08519c", linewidths=0, label=names[k])
    axes[0].set_ylabel("y / D")
    if "T" in s:
        out = axes[1].scatter(x[fl, 0], x[fl, 1], s=size, c=s["T"][fl] - 273.15, cmap="inferno",
                              vmin=T_range[0], vmax=T_range[1], linewidths=0)
    return out


def pictures(run_dir: Path, out: Path) -> list[Path]:
    run = sphkit.open_run(run_dir)
    D, U, k, names = scales(run)
    name = run.summary["case"]
    box = frame_box(run, k, D)
    first, last = run.snapshot(0), run.snapshot(-1)
    temps = (np.concatenate([first["T"][first["mobile"] == 1], last["T"][last["mobile"] == 1]]) - 273.15
             if "T" in first else np.array([0.0, 1.0]))
    T_range = (float(temps.min()), float(temps.max()))
    width = (box[1] - box[0])
    size = max(0.3, (72 * 4.0 * run.summary["dx"] / D / width) ** 2)
    written = []

    def figure():
        fig, axes = plt.subplots(1, 2, figsize=(11, 3.2 + 6.0 * (box[3] - box[2]) / width), dpi=90,
                                 sharey=True, constrained_layout=True)
        return fig, axes

    def finish(fig, axes, sc, t):
        axes[0].legend(loc="upper left", bbox_to_anchor=(0.0, -0.25), ncol=2, fontsize=8,
                       markerscale=6.0 / np.sqrt(size), frameon=False)
        if sc is not None and not getattr(fig, "_has_bar", False):
            fig.colorbar(sc, ax=axes[1], label="T [°C]", shrink=0.9)
            fig._has_bar = True
        fig.suptitle(f"{name}   t = {t * U / D:.2f} D/U ({t * 1e6:.1f} µs)", fontsize=10)

    series = run.series("impact_spreading")
    times = [t for t, _ in run.snapshots]
    i_beta = int(np.argmin(np.abs(np.array(times) - series["t"][int(np.argmax(series["spreading_factor"]))])))
    for label, i in (("final", len(times) - 1), ("beta_max", i_beta)):
        fig, axes = figure()
        sc = draw(axes, run.snapshot(i), k, names, D, box, T_range, size)
        finish(fig, axes, sc, times[i])
        path = out / f"{name}_{label}.png"
        fig.savefig(path)
        plt.close(fig)
        written.append(path)

    fig, axes = figure()

    def update(i):
        sc = draw(axes, run.snapshot(i), k, names, D, box, T_range, size)
        finish(fig, axes, sc, times[i])
        return []
    anim = FuncAnimation(fig, update, frames=len(times), blit=False)
    gif = out / f"{name}.gif"
    anim.save(gif, writer=PillowWriter(fps=4), dpi=50)
    plt.close(fig)
    written.append(gif)

    outcome = run.series("impact_outcome") if "impact_outcome" in run.case["analysis"] else {}
    fig, ax = plt.subplots(2, 2, figsize=(10, 6), dpi=110, sharex=True, constrained_layout=True)
    tau = series["t"] * U / D
    ax[0, 0].plot(tau, series["spreading_factor"])
    ax[0, 0].set_ylabel("spreading factor β = D_foot / D [-]")
    if outcome:
        to = outcome["t"] * U / D
        ax[0, 1].plot(to, outcome["wetted_width"], label="wetted width / D")
        ax[0, 1].plot(to, outcome["main_fraction"], label="main piece mass fraction")
        ax[0, 1].legend(fontsize=8)
        ax[1, 0].plot(to, outcome["gap"])
        ax[1, 0].set_ylabel("film gap under the main piece [dx]")
        ax[1, 1].plot(to, 100 * outcome["evaporated"])
        ax[1, 1].set_ylabel("liquid evaporated [%]")
    for a in ax[1]:
        a.set_xlabel("t U / D [-]")
    for a in ax.ravel():
        a.grid(alpha=0.3)
    fig.suptitle(name, fontsize=10)
    path = out / f"{name}_series.png"
    fig.savefig(path)
    plt.close(fig)
    written.append(path)
    return written


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, default=Path("docs/impact"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for r in args.runs:
        for p in pictures(r, args.out):
            print(p)


if __name__ == "__main__":
    main()
