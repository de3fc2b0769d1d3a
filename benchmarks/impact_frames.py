"""Frames of an impact run side by side, zoomed on the drop: particles coloured by phase, an
axisymmetric run mirrored about its axis, a 3D run as the slab |y| < dx/2 through the drop's
centre (the rest of its liquid shown faintly behind). Axes in µm, time in D/U.

    python3 benchmarks/impact_frames.py RUN_DIR --out docs/x.png [--frames 1 3 4 10]
        [--half-width 60] [--height 60]

The run's summary.json gives the dimension, dx and the drop's D and U (impact_spreading's
metrics); the snapshots come from its result.h5.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = {"liquid": "tab:blue", "gas": "tab:orange", "wall": "0.55"}


def frame(ax, snap, names: list[str], drop: str, dim, dx: float, D: float, U: float, size: float) -> None:
    """One snapshot on one axis (size: a marker's area in points², about a particle's; drop: the
    drop's phase, drawn faintly behind a 3D slab)."""
    x = snap["x"][:] * 1e6
    phase, mobile = snap["phase"][:], snap["mobile"][:] == 1
    if dim == "axisymmetric":
        x = np.vstack([x, x * np.array([-1.0, 1.0])])
        phase, mobile = np.concatenate([phase, phase]), np.concatenate([mobile, mobile])
        vertical = 1
        shown = np.ones(len(x), bool)
    else:
        vertical = 2
        shown = np.abs(x[:, 1]) < 0.5 * dx * 1e6
        if drop in names:
            behind = mobile & (phase == names.index(drop))
            ax.scatter(x[behind, 0], x[behind, vertical], s=0.4 * size, c=COLOURS.get(drop, "C0"), alpha=0.12,
                       linewidths=0)
    ax.scatter(x[shown & ~mobile, 0], x[shown & ~mobile, vertical], s=size, c=COLOURS["wall"], linewidths=0)
    for k, name in enumerate(names):
        sel = shown & mobile & (phase == k)
        ax.scatter(x[sel, 0], x[sel, vertical], s=size, c=COLOURS.get(name, f"C{k}"), linewidths=0,
                   label=name)
    ax.set_title(f"t = {float(snap.attrs['time']) * U / D:.2f} D/U")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--frames", type=int, nargs="+", default=[1, 3, 4, 10], help="snapshot numbers")
    ap.add_argument("--half-width", type=float, default=60.0, help="µm either side of the axis")
    ap.add_argument("--height", type=float, default=60.0, help="µm above the wall")
    ap.add_argument("--phase", default="liquid", help="the drop's phase")
    args = ap.parse_args()
    summary = json.loads((args.run / "summary.json").read_text())
    metrics = summary["metrics"]
    D, U = metrics["drop_diameter"]["value"], metrics["impact_speed"]["value"]
    dim, dx, names = summary["dimension"], summary["dx"], summary["phase_names"]
    with h5py.File(args.run / "result.h5", "r") as f:
        snaps = f["snapshots"]
        keys = list(snaps.keys())
        fig, axes = plt.subplots(1, len(args.frames), figsize=(3.3 * len(args.frames), 2.6), sharey=True,
                                 constrained_layout=True)
        width_pt = 3.0 * 72.0  # each panel's width in points, about
        size = (0.75 * dx * 1e6 / (2.0 * args.half_width) * width_pt) ** 2
        for ax, k in zip(np.atleast_1d(axes), args.frames):
            frame(ax, snaps[keys[min(k, len(keys) - 1)]], names, args.phase, dim, dx, D, U, size)
            ax.set_xlim(-args.half_width, args.half_width)
            ax.set_ylim(-5.0, args.height)
            ax.set_aspect("equal")
            ax.set_xlabel("r [µm] (mirrored)" if dim == "axisymmetric" else "x [µm] (slab |y| < dx/2)")
        np.atleast_1d(axes)[0].set_ylabel("z [µm]")
        handles, labels = np.atleast_1d(axes)[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside right upper", markerscale=2.0, fontsize=8)
        fig.suptitle(f"{summary['case']}, {round(D / dx)} per D", fontsize=10)
        fig.savefig(args.out, dpi=90)
    print(args.out)


if __name__ == "__main__":
    main()
