"""PNG pictures: particle snapshots coloured by phase or a field, and time-series plots."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.axes_grid1 import make_axes_locatable  # noqa: E402

#: units of the fields people colour by (a field not listed is shown by its name)
FIELD_UNITS = {"T": "K", "Y": "-", "rho": "kg/m³", "p": "Pa", "m": "kg", "Y_s": "-", "q_wall": "W/m",
               "st_kappa": "1/m"}


def field_label(name: str) -> str:
    """A colour bar's label: the field and its unit where known ('T [K]')."""
    unit = FIELD_UNITS.get(name)
    return f"{name} [{unit}]" if unit else name


class _Mirrored:
    """The particles and their mirror images about the axis r = 0 (axisymmetric pictures look
    like a cross-section of the drop through its axis); the code's own mirror particles are
    left out, so each particle appears once on either side."""

    def __init__(self, particles):
        keep = np.nonzero(particles["mobile"] != 2)[0]
        both = np.concatenate([keep, keep])
        self.arrays = {}
        for name in ("x", "u", "mobile", "phase"):
            self.arrays[name] = particles[name][both].copy()
        self.arrays["x"][keep.size:, 0] *= -1.0
        self.arrays["u"][keep.size:, 0] *= -1.0
        self.source, self.both, self.n_keep = particles, both, keep.size

    def __getitem__(self, name):
        if name not in self.arrays:
            v = self.source[name][self.both].copy()
            if v.ndim == 2 and name in ("st_unit", "st_grad", "u_bc"):
                v[self.n_keep:, 0] *= -1.0
            self.arrays[name] = v
        return self.arrays[name]


class _Selected:
    """The particles at `rows` only (the ones a picture's view frames)."""

    def __init__(self, particles, rows: np.ndarray):
        self.source, self.rows = particles, rows

    def __getitem__(self, name):
        return self.source[name][self.rows]


#: (smallest span, scale, label): a length is shown in the first unit whose span it reaches
_LENGTHS = ((0.5, 1.0, "m"), (5e-4, 1e3, "mm"), (0.0, 1e6, "µm"))
_TIMES = ((0.1, 1.0, "s"), (1e-4, 1e3, "ms"), (0.0, 1e6, "µs"))


def unit_for(value: float, table=_LENGTHS) -> tuple[float, str]:
    """(scale, label) that shows `value` (a span or a time) without a power of ten: a 300 µm
    scene in µm (its ticks in metres, -0.00015 to 0.00015, ran into each other)."""
    for smallest, scale, label in table:
        if abs(value) >= smallest:
            return scale, label
    return table[-1][1], table[-1][2]


def snapshot(path: Path, particles, phase_names: list[str], t: float, color_by: str,
             dx: float, title: str = "", axisymmetric: bool = False,
             view: list[list[float]] | None = None) -> None:
    """Scatter of the particles (2D; the x-y plane of a 3D run, 1D as a line; an axisymmetric
    run mirrored about its axis, r from -r_max to r_max), framing `view` ([[x_lo, y_lo],
    [x_hi, y_hi]] in m) where given; the colour scale then spans the particles in view."""
    if axisymmetric:
        particles = _Mirrored(particles)
    x = particles["x"]
    fluid = particles["mobile"] == 1
    xy = x if x.shape[1] >= 2 else np.column_stack([x[:, 0], np.zeros(len(x))])
    if view is not None:
        inside = ((xy[:, 0] >= view[0][0]) & (xy[:, 0] <= view[1][0])
                  & (xy[:, 1] >= view[0][1]) & (xy[:, 1] <= view[1][1]))
        particles = _Selected(particles, np.nonzero(inside)[0])
        x, xy, fluid = particles["x"], xy[inside], fluid[inside]
        wide, tall = view[1][0] - view[0][0], view[1][1] - view[0][1]
    else:
        wide, tall = np.ptp(xy[:, 0]), np.ptp(xy[:, 1])
    span = max(wide, tall, dx)
    # the figure's height follows the frame's shape (a wide impact scene had blank bands above
    # and below it)
    height = float(np.clip(1.6 + 4.6 * max(tall, dx) / max(wide, dx), 2.6, 5.2))
    fig, ax = plt.subplots(figsize=(6.4, height), dpi=110)
    ax.set_aspect("equal")
    scale, unit = unit_for(span)
    xy = xy * scale
    span *= scale
    dx = dx * scale
    size = max(0.5, (72 * 5.0 * dx / span) ** 2)
    ax.scatter(xy[~fluid, 0], xy[~fluid, 1], s=size, c="0.55", marker="s", linewidths=0)
    if color_by == "phase":
        ph = particles["phase"][fluid]
        for k in np.unique(ph):
            sel = ph == k
            ax.scatter(xy[fluid][sel, 0], xy[fluid][sel, 1], s=size, linewidths=0,
                       label=phase_names[k])
        legend = ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
                           borderaxespad=0.0)  # beside the frame, off the particles
        for handle in getattr(legend, "legend_handles", getattr(legend, "legendHandles", [])):
            handle.set_sizes([30.0])  # the same marker whatever the particles' size
    else:
        if color_by == "speed":
            values, label = np.linalg.norm(particles["u"][fluid], axis=1), "speed [m/s]"
        else:
            arr = particles[color_by][fluid]
            values, label = (np.linalg.norm(arr, axis=1) if arr.ndim > 1 else arr), color_by
        sc = ax.scatter(xy[fluid, 0], xy[fluid, 1], s=size, c=values, cmap="viridis", linewidths=0)
        bar_axes = make_axes_locatable(ax).append_axes("right", size="4%", pad=0.08)  # the frame's height
        fig.colorbar(sc, cax=bar_axes, label=label if color_by == "speed" else field_label(color_by))
    if view is not None:
        ax.set_xlim(view[0][0] * scale, view[1][0] * scale)
        ax.set_ylim(view[0][1] * scale, view[1][1] * scale)
    ax.autoscale_view()
    ax.apply_aspect()  # at the frame's final scale: fluid markers 0.85 dx across, wall squares dx
    points = (ax.transData.transform((dx, 0.0)) - ax.transData.transform((0.0, 0.0)))[0] * 72.0 / fig.dpi
    for k, collection in enumerate(ax.collections):
        collection.set_sizes([max(0.5, ((1.0 if k == 0 else 0.85) * points) ** 2)])
    ax.set_xlabel(f"r [{unit}] (mirrored about the axis)" if axisymmetric else f"x [{unit}]")
    ax.set_ylabel(f"z [{unit}]" if axisymmetric else f"y [{unit}]")
    t_scale, t_unit = unit_for(t, _TIMES)
    ax.set_title(f"{title}  t = {t * t_scale:.4g} {t_unit}".strip())
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def series_plot(path: Path, name: str, series: dict[str, np.ndarray], axes=None) -> list[str]:
    """Plot every series against the first one (the time axis); a series sampled on its own
    time axis (a key ending in `_t` before it) is plotted against that. With `axes` (a
    probe's `SeriesAxes`) the time is drawn in its scale and the series that share a unit
    share a panel labelled with it; without, the time is in s, ms or µs and all share one.
    Returns the panels' y labels and, last, the time axis's label."""
    keys = list(series)
    t_key = keys[0]
    ref_keys = [k for k in keys[1:] if k.startswith("reference_")]
    lines, axis = [], series[t_key]
    for k in keys[1:]:
        if k.startswith("reference_"):
            continue
        if k.endswith("_t"):
            axis = series[k]
            continue
        if len(series[k]) == len(axis):
            lines.append((k, axis))
    is_time = t_key in ("t", "time")
    t_end = float(np.max(np.abs(series[t_key]), initial=0.0))
    t_scale, t_unit = unit_for(t_end, _TIMES) if is_time else (1.0, "")
    t_label = f"t [{t_unit}]" if is_time else t_key
    unit_of, label_of = {k: "" for k, _ in lines}, {}
    if axes is not None:
        if axes.time_scale is not None:
            t_scale, t_label = 1.0 / axes.time_scale, axes.time_label
        unit_of = {k: axes.units.get(k, k) for k, _ in lines}
        label_of = axes.labels
    panels = list(dict.fromkeys(unit_of.values())) or [""]
    panel_height = 2.3 if len(panels) < 4 else 1.8
    fig, ax = plt.subplots(len(panels), 1, figsize=(6.4, 1.2 + panel_height * len(panels)), dpi=110,
                           sharex=True, squeeze=False)
    ax = ax[:, 0]
    for k, x in lines:
        ax[panels.index(unit_of[k])].plot(x * t_scale, series[k], label=label_of.get(k, k))
    if len(ref_keys) == 2:
        target = ref_keys[1][len("reference_"):]
        row = panels.index(unit_of[target]) if target in unit_of else 0
        ax[row].plot(series[ref_keys[0]] * t_scale, series[ref_keys[1]], "ko", label="reference")
    for row, unit in zip(ax, panels):
        names = row.get_legend_handles_labels()[1]
        if axes is not None:  # one series: its name and unit on the axis; several: a legend
            only = names[0] if len(names) == 1 else ""
            row.set_ylabel(f"{only} [{unit}]".strip() if unit else only, fontsize=9)
        if len(names) > 1 or (names and axes is None):
            row.legend(fontsize=8)
        row.grid(alpha=0.3)
    ax[-1].set_xlabel(t_label)
    ax[0].set_title(name)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return [row.get_ylabel() for row in ax] + [t_label]


def saturation_plot(path: Path, fluid: str, curves: dict) -> None:
    """p_sat(T) of several backends' saturation tables on one semilog figure."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=110)
    for name, sat in curves.items():
        T = sat.T0 + sat.dT * np.arange(sat.p_sat.size)
        ax.semilogy(T, sat.p_sat, label=f"{name}: {sat.source}")
    ax.axhline(101325.0, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("T [K]")
    ax.set_ylabel("p_sat [Pa]")
    ax.set_title(f"saturation pressure of {fluid}")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
