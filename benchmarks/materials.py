"""Material backends compared, and the cost of a saturation lookup inside a numba kernel.

    python3 benchmarks/materials.py        # writes docs/materials.md and docs/materials_*.png
"""
from __future__ import annotations

import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from numba import njit, prange  # noqa: E402

from sphkit.materials import MaterialsSection, interpolate, resolve_materials, vapour_mass_fraction  # noqa: E402
from sphkit.plugins import discover, material_backends  # noqa: E402

DOCS = Path(__file__).resolve().parents[1] / "docs"
T = np.arange(300.0, 370.0 + 1e-9, 10.0)


def curves():
    pm, _ = discover()
    backends = material_backends(pm)
    out = {}
    for fluid in ("water", "n-heptane", "iso-octane"):
        for name in ("table", "coolprop", "cantera"):
            section = MaterialsSection.model_validate({"liquid": {"fluid": fluid, "backend": name}})
            try:
                out[(fluid, name)] = resolve_materials(section, backends)["liquid"].saturation
            except ValueError as exc:
                out[(fluid, name)] = str(exc)
    return out


@njit(parallel=True, cache=True)
def plain(T, out):
    for i in prange(T.size):
        out[i] = 1.0001 * T[i] + 0.5  # two arithmetic operations


@njit(parallel=True, cache=True)
def lookup(T, out, T0, inv_dT, p, h):
    for i in prange(T.size):
        out[i] = interpolate(T0, inv_dT, p, h, T[i])[0]


@njit(parallel=True, cache=True)
def lookup_Ys(T, out, T0, inv_dT, p, h, M_v, M_g):
    for i in prange(T.size):
        out[i] = vapour_mass_fraction(interpolate(T0, inv_dT, p, h, T[i])[0], 101325.0, M_v, M_g)


def timing(sat, n=5_000_000, repeats=7):
    rng = np.random.default_rng(0)
    T = rng.uniform(300.0, 370.0, n)
    out = np.empty(n)
    res = {}
    for name, fn, args in (("copy + 2 flops", plain, ()),
                           ("p_sat lookup", lookup, (sat.T0, sat.inv_dT, sat.p_sat, sat.h_v)),
                           ("p_sat lookup + Y_s", lookup_Ys, (sat.T0, sat.inv_dT, sat.p_sat, sat.h_v, 0.1, 0.028))):
        fn(T, out, *args)
        best = min(_time(fn, T, out, args) for _ in range(repeats))
        res[name] = best / n * 1e9
    return res


def _time(fn, T, out, args):
    t0 = time.perf_counter()
    fn(T, out, *args)
    return time.perf_counter() - t0


HAND_WRITTEN = "<!-- hand-written from here on"


def hand_written() -> str:
    """The guide part of docs/materials.md, which this script keeps as it is."""
    path = DOCS / "materials.md"
    text = path.read_text() if path.exists() else ""
    at = text.find(HAND_WRITTEN)
    return text[at:] if at >= 0 else ""


def main():
    c = curves()
    lines = ["# Materials", "",
             "Produced by `python3 benchmarks/materials.py`. Saturation pressure of the three backends "
             "(the table backend is the seed's Clausius–Clapeyron law with h_v at T_B).", "",
             "## Clausius–Clapeyron (table) against CoolProp, and Cantera against CoolProp", "",
             "| fluid | T [K] | p_sat CoolProp [Pa] | table / CoolProp − 1 | Cantera / CoolProp − 1 |",
             "|---|---|---|---|---|"]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), dpi=110)
    for fluid in ("water", "n-heptane", "iso-octane"):
        ref = c[(fluid, "coolprop")]
        table = c[(fluid, "table")]
        pt, _ = table.at(T)
        Tf = np.linspace(300, 370, 71)
        ax1.semilogy(Tf, table.at(Tf)[0], "--", label=f"{fluid}: table (Clausius-Clapeyron)")
        if isinstance(ref, str):
            lines.append(f"| {fluid} | 300–370 | – ({ref.split(': ', 1)[-1]}) | – | – |")
            continue
        pc, _ = ref.at(T)
        ct = c[(fluid, "cantera")]
        pk = ct.at(T)[0] if not isinstance(ct, str) else None
        ax1.semilogy(Tf, ref.at(Tf)[0], label=f"{fluid}: CoolProp")
        ax2.plot(Tf, 100 * (table.at(Tf)[0] / ref.at(Tf)[0] - 1), label=f"{fluid}: table vs CoolProp")
        if pk is not None:
            ax2.plot(Tf, 100 * (ct.at(Tf)[0] / ref.at(Tf)[0] - 1), ":", label=f"{fluid}: Cantera vs CoolProp")
        for i, t in enumerate(T):
            kk = f"{pk[i] / pc[i] - 1:+.4f}" if pk is not None else "–"
            lines.append(f"| {fluid} | {t:.0f} | {pc[i]:.5g} | {pt[i] / pc[i] - 1:+.3f} | {kk} |")
        dev = np.abs(table.at(Tf)[0] / ref.at(Tf)[0] - 1)
        lines.append(f"| {fluid} | max 300–370 | | {dev.max():.3f} | "
                     f"{np.abs(ct.at(Tf)[0] / ref.at(Tf)[0] - 1).max():.4f} |" if pk is not None else "")
    ax1.set_xlabel("T [K]"); ax1.set_ylabel("p_sat [Pa]"); ax1.grid(alpha=0.3, which="both"); ax1.legend(fontsize=7)
    ax2.set_xlabel("T [K]"); ax2.set_ylabel("deviation [%]"); ax2.grid(alpha=0.3); ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(DOCS / "materials_saturation.png")
    plt.close(fig)
    t = timing(c[("water", "coolprop")])
    base = t["copy + 2 flops"]
    lines += ["", "![saturation curves](materials_saturation.png)", "",
              "## Cost of a saturation lookup in a numba kernel", "",
              "A `prange` loop over 5 million temperatures (uniform 300–370 K), best of 7, "
              "2 threads; the table is CoolProp's water curve on a 2001-point grid. The backends "
              "are only called at set-up: the time loop sees the uniform-grid table.", "",
              "| loop body | ns per element | relative to copy + 2 flops |", "|---|---|---|"]
    for name, ns in t.items():
        lines.append(f"| {name} | {ns:.2f} | {ns / base:.2f} |")
    fig, ax = plt.subplots(figsize=(5.5, 3.2), dpi=110)
    ax.barh(list(t), list(t.values()))
    ax.set_xlabel("ns per element")
    ax.set_title("saturation lookup inside numba")
    fig.tight_layout()
    fig.savefig(DOCS / "materials_lookup_cost.png")
    plt.close(fig)
    lines += ["", "![lookup cost](materials_lookup_cost.png)", ""]
    (DOCS / "materials.md").write_text("\n".join(lines) + "\n" + hand_written())
    print("\n".join(lines))


if __name__ == "__main__":
    main()
