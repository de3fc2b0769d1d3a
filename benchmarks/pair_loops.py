"""Time per pair of the generated (fused) loops against a minimal hand-written numba loop.

    python3 benchmarks/pair_loops.py            # writes docs/bench/pair_loops.json

For the Taylor-Green rates pass (continuity in the seed's mass form with delta-SPH, momentum
in the seed's form, gravity) the same arithmetic is written here by hand as one numba loop
with the geometry computed on the fly, the shortest code that does the same work. Both are
timed on the same particles, pair list and thread count, after a warm-up call; the ratio is
the cost of generating the loop from pair terms (the goal: at most 1.2x). It also times the
rates pass of the square drop (two phases, surface tension) and of the dam break (walls),
per listed pair, for the record.
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit, prange

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from conftest import case_from  # noqa: E402
from sphkit.case import load_raw  # noqa: E402
from sphkit.kernels import w_and_f  # noqa: E402
from sphkit.simulation import Simulation  # noqa: E402


@njit(parallel=True, cache=True)
def hand_written(n, offsets, idx, x, box, h, support2, mobile, phase, u, m, rho, p, mu, c, rho0,
                 delta, eta2, rate_rho, rate_u):
    for a in prange(n):
        if mobile[a] == 0:
            continue
        ka = phase[a]
        drho = 0.0
        ax = 0.0
        ay = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = idx[k]
            rx = x[a, 0] - x[b, 0]
            if rx > 0.5 * box[0]:
                rx -= box[0]
            elif rx < -0.5 * box[0]:
                rx += box[0]
            ry = x[a, 1] - x[b, 1]
            if ry > 0.5 * box[1]:
                ry -= box[1]
            elif ry < -0.5 * box[1]:
                ry += box[1]
            r2 = rx * rx + ry * ry
            if r2 >= support2:
                continue
            r = np.sqrt(r2)
            w, f = w_and_f(r, 1, 2, h)
            vx = u[a, 0] - u[b, 0]
            vy = u[a, 1] - u[b, 1]
            dot = vx * rx + vy * ry
            drho += m[b] * dot * f
            drho_ab = rho[a] - rho[b]
            drho += delta * h * c[ka] * (2.0 * drho_ab * f * r2 / ((r2 + eta2) * rho[b]) * m[b])
            kb = phase[b]
            rr = rho[a] * rho[b]
            pab = (p[a] + p[b]) / rr
            visc = m[b] * (mu[ka] + mu[kb]) * f * r2 / (rr * (r2 + eta2))
            fp = -m[b] * pab * f
            ax += fp * rx + visc * vx
            ay += fp * ry + visc * vy
        rate_rho[a] += drho
        rate_u[a, 0] += ax
        rate_u[a, 1] += ay


def best_of(fn, repeat: int) -> float:
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def prepared(case: str, *sets: str) -> Simulation:
    plan = case_from(load_raw(ROOT / "cases" / case, ["output.pictures=0", *sets]))
    sim = Simulation(plan)
    sim.setup()
    sim.reorder()
    sim.evaluate()
    return sim


def rates_pass(sim: Simulation):
    args = sim._pair_args()
    passes = sim.loops.passes["rates"]
    return lambda: [p(sim, args) for p in passes]


def main() -> None:
    out = {}
    sim = prepared("taylor_green.yaml", "resolution.nx=200")
    P, nb = sim.particles, sim.nbrs
    cont = sim.physics["continuity"]
    mom = sim.physics["momentum"]
    r_rho, r_u = np.zeros(P.n), np.zeros((P.n, 2))

    def manual():
        hand_written(P.n, nb.offsets, nb.idx, P["x"], nb.box, sim.h, nb.support ** 2, P["mobile"],
                     P["phase"], P["u"], P["m"], P["rho"], P["p"], mom.mu, sim.phases["c"],
                     sim.phases["rho0"], cont.config.delta, cont.config.eta * sim.h ** 2, r_rho, r_u)

    generated = rates_pass(sim)
    t_gen = best_of(generated, 20)
    t_man = best_of(manual, 20)
    # same arithmetic: the sums agree to round-off
    P.zero_rates()
    generated()
    r_rho[:] = 0.0
    r_u[:] = 0.0
    manual()
    agree = float(np.max(np.abs(P.rate("u") - r_u)) / np.max(np.abs(r_u)))
    npairs = int(nb.npairs)
    out["taylor_green_nx200"] = {
        "particles": P.n, "listed_pairs": npairs, "generated_s": t_gen, "hand_written_s": t_man,
        "generated_ns_per_pair": 1e9 * t_gen / npairs, "hand_written_ns_per_pair": 1e9 * t_man / npairs,
        "ratio": t_gen / t_man, "max_rel_difference": agree,
        "terms": [p.terms for p in sim.loops.passes["rates"]]}
    for name, case, sets in (("square_drop_nx100", "square_drop.yaml", ["resolution.nx=100"]),
                             ("dam_break_a33", "dam_break.yaml", ["resolution.dx=0.00438"])):
        s = prepared(case, *sets)
        t = best_of(rates_pass(s), 20)
        out[name] = {"particles": s.particles.n, "listed_pairs": int(s.nbrs.npairs), "rates_passes_s": t,
                     "ns_per_pair": 1e9 * t / s.nbrs.npairs,
                     "terms": [p.terms for p in s.loops.passes["rates"]]}
    import numba
    out["threads"] = numba.get_num_threads()
    print(json.dumps(out, indent=2))
    path = ROOT / "docs" / "bench" / "pair_loops.json"
    path.write_text(json.dumps(out, indent=2) + "\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
