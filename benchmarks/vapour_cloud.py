"""Axisymmetric vapour diffusion: a Gaussian cloud on the axis spreads as a sphere.

Y = exp(-(r^2 + z^2)/s0^2) in air at rest, run to 4 D t = s0^2, against the sphere's
(s0^2/(s0^2 + 4Dt))^(3/2) exp(-rho^2/(s0^2 + 4Dt)) and the cylinder's law (exponent 1, what the
planar sums alone model); rms over the cloud rho^2 < 4 (s0^2 + 4 D t). The numbers in
docs/axisymmetric.md; tests/test_axisymmetric.py runs the 20 here.

    python3 benchmarks/vapour_cloud.py [--nx 10 20 40]
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from conftest import run_raw  # noqa: E402
from test_axisymmetric import axi_box  # noqa: E402

D, S0 = 2e-5, 1e-5


def errors(nx: int) -> tuple[float, float, float]:
    """(rms against the sphere's law, against the cylinder's, the peak Y) at nx across r."""
    t = S0 * S0 / (4 * D)
    raw = axi_box(time={"t_end": t})
    raw["resolution"]["nx"] = nx
    raw["phases"] = {"gas": {"rho0": 1.2, "mu": 1.8e-5, "sound_speed": 10.0, "p_background": 100.0,
                             "D_vapour": D}}
    raw["bodies"][0].update(phase="gas", fields={"Y": f"exp(-(x*x + y*y)/{S0 * S0!r})"})
    with tempfile.TemporaryDirectory() as out:
        P = run_raw(raw, Path(out) / "run").sim.particles
    fluid = P["mobile"] == 1
    x, Y = P["x"][fluid], P["Y"][fluid]
    s2 = S0 * S0 + 4 * D * t
    rho2 = (x ** 2).sum(axis=1)
    cloud = rho2 < 4 * s2
    def rms(exponent):
        return float(np.sqrt(np.mean((Y[cloud] - (S0 * S0 / s2) ** exponent * np.exp(-rho2[cloud] / s2)) ** 2)))
    return rms(1.5), rms(1.0), float(Y[cloud].max())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, nargs="+", default=[10, 20, 40])
    args = ap.parse_args()
    print("| particles across r in [0, 5 s0] | rms vs sphere | rms vs cylinder | peak Y (exact 0.3536) |")
    print("|---|---|---|---|")
    for nx in args.nx:
        sphere, cylinder, peak = errors(nx)
        print(f"| {nx} | {sphere:.3g} | {cylinder:.3g} | {peak:.4f} |")


if __name__ == "__main__":
    main()
