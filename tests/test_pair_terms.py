"""Pair terms: a user's term runs inside the generated loop; walls are not a phase; plugin
state survives reorders and a resize."""
import re
import textwrap
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, case_from, periodic_box, run_case_file, run_raw
from sphkit.api import Field, PairTerm, Physics, hookimpl
from sphkit.kernels import evaluate
from sphkit.simulation import Simulation


def readme_plugin() -> str:
    text = (ROOT / "README.md").read_text()
    section = text[text.index("### Writing a plugin"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_readme_plugin_runs_inside_the_generated_loop(tmp_path):
    """The README's example, word for word: its term joins the momentum pass, and every
    particle of a uniform periodic lattice gains a t rho_SPH/rho, with rho_SPH the kernel
    density summed here by brute force (5e-5 below rho on this lattice, so a term that dropped
    the self contribution or a neighbour would fail)."""
    (tmp_path / "push_plugin.py").write_text(readme_plugin())
    raw = periodic_box(12)
    plan = case_from(raw, base_dir=tmp_path)
    passes = dict(plan.passes)
    assert "push.push" in passes["rates#1"] and "momentum.pressure_viscosity" in passes["rates#1"]
    res = run_raw(raw, tmp_path / "out", base_dir=tmp_path)
    P = res.sim.particles
    x, h, dx = P["x"], res.sim.h, 1.0 / 12
    d = x[:, None, :] - x[None, :, :]
    d -= np.round(d)  # minimum image in the unit box
    w, _ = evaluate(np.linalg.norm(d, axis=2), "cubic_spline", 2, h)
    rho_sph = (w * P["m"][None, :]).sum(axis=1)
    assert abs(rho_sph.mean() - 1.0) > 1e-5  # the lattice sum is not exactly rho0 (rtol below: 1e-9)
    expected = 3.0 * 0.05 * rho_sph / P["rho"]
    assert np.allclose(P["u"][:, 0], expected, rtol=1e-9)
    assert np.allclose(P["u"][:, 1], 0.0, atol=1e-12)


GATED_PLUGIN = """
from numba import njit
from sphkit.api import Field, PairTerm, Physics, hookimpl


@njit(inline="always")
def kernel_sum(a, b, w, m):
    return m[b] * w


@njit(inline="always")
def left_half(a, x):
    return x[a, 0] < 0.5


@njit(inline="always")
def store(a, acc, gated_sum):
    gated_sum[a] = acc[0] + 1.0  # + 1: a particle the gate skipped still runs its finish


class Gated(Physics):
    name, stage = "gated", "forces"

    @classmethod
    def needed(cls, scene, config):
        return "physics.gated" in scene.sections, "requested in the case"

    def fields(self, scene):
        return [Field("gated_sum", doc="sum_b m_b W_ab over the left half, 0 elsewhere, plus 1")]

    def pair_terms(self, scene):
        return [PairTerm("gated", "fluid-fluid", pair=kernel_sum, sums=1, finish=store, only=left_half,
                         writes=("gated_sum",))]


@hookimpl
def sphkit_physics():
    return [Gated]
"""


def test_only_limits_the_pairs_to_the_selected_particles(tmp_path):
    """A term with `only`: the particles it selects (x < 0.5) get the brute-force kernel sum, the
    others none of it, and the finish still runs for every particle."""
    (tmp_path / "gated_plugin.py").write_text(GATED_PLUGIN)
    raw = periodic_box(12)
    raw["plugins"], raw["physics"] = ["gated_plugin.py"], {"gated": {}}
    raw["time"] = {"t_end": 1e-3}
    res = run_raw(raw, tmp_path / "out", base_dir=tmp_path)
    P = res.sim.particles
    x, h = P["x"], res.sim.h
    d = x[:, None, :] - x[None, :, :]
    d -= np.round(d)
    r = np.linalg.norm(d, axis=2)
    w, _ = evaluate(r, "cubic_spline", 2, h)
    np.fill_diagonal(w, 0.0)
    brute = (w * P["m"][None, :]).sum(axis=1)
    left = x[:, 0] < 0.5
    assert 0 < left.sum() < len(left)
    assert np.allclose(P["gated_sum"][left], brute[left] + 1.0, rtol=1e-9)
    assert np.array_equal(P["gated_sum"][~left], np.ones((~left).sum()))


@pytest.mark.parametrize("no_slip", [False, True])
def test_wall_label_does_not_change_the_physics(tmp_path, no_slip):
    """A two-phase sessile drop with its walls labelled liquid, then gas: the same particle
    state to round-off (before, gas at a liquid-labelled wall took 2 mu_g mu_l/(mu_g + mu_l)
    ~ 2 mu_g, and a liquid at a gas-labelled wall ~ 2 mu_g: practically free slip)."""
    common = ["resolution.dx=1e-4", "time.max_steps=40", f"physics.walls.no_slip={str(no_slip).lower()}"]
    runs = []
    for label in ("liquid", "gas"):
        res = run_case_file("sessile_drop.yaml", tmp_path / label, *common,
                            f"bodies.2.phase={label}", f"bodies.3.phase={label}")
        P = res.sim.particles
        order = np.argsort(P["id"])
        fluid = P["mobile"][order] == 1  # a wall's own rho is its label's rho0, used by nothing
        runs.append({k: P[k][order][fluid].copy() for k in ("x", "u", "rho", "p")})
    a, b = runs
    assert np.abs(a["u"]).max() > 1e-4  # the drop moves
    for k in a:
        scale = np.abs(a[k]).max()
        assert np.abs(a[k] - b[k]).max() <= 1e-9 * scale, k


MEMORY = textwrap.dedent('''
    import numpy as np
    from numba import njit
    from sphkit.api import Field, PairTerm, Physics, hookimpl

    @njit(inline="always")
    def weighted(a, b, w, memory):
        return w * memory[b]

    @njit(inline="always")
    def store(a, acc, neighbour_memory):
        neighbour_memory[a] = acc[0]

    class Memory(Physics):
        """Keeps per-particle memory (2 id + 1) and a pair sum of its neighbours' memory;
        removes every particle with id % 7 == 3 at step 5 and puts new ones in their place."""
        name, stage = "memory", "topology"

        @classmethod
        def needed(cls, scene, config):
            return True, "test"

        def fields(self, scene):
            return [Field("memory", default=-1.0), Field("neighbour_memory")]

        def setup(self, sim):
            P = sim.particles
            P["memory"][:] = 2 * P["id"] + 1
            sim.reorder_every = 3

        def pair_terms(self, scene):
            return [PairTerm("neighbour_sum", "fluid-fluid", pair=weighted, sums=1, finish=store,
                             writes=("neighbour_memory",))]

        def after_step(self, sim):
            if sim.step != 5:
                return
            P = sim.particles
            gone = P["id"] % 7 == 3
            new = {k: P[k][gone].copy() for k in ("x", "u", "m", "rho", "phase", "mobile")}
            self.new_ids = sim.resize(~gone, new)

    @hookimpl
    def sphkit_physics():
        return [Memory]
''')


def test_plugin_state_follows_reorders_and_a_resize(tmp_path):
    (tmp_path / "memory_plugin.py").write_text(MEMORY)
    raw = periodic_box(10)
    raw["plugins"] = ["memory_plugin.py"]
    raw["physics"] = {}
    raw["bodies"][0]["velocity"] = ["0.3*sin(2*pi*y)", "0.2*cos(2*pi*x)"]  # particles move, cells change
    raw["time"] = {"t_end": 1.0, "max_steps": 30}
    plan = case_from(raw, base_dir=tmp_path)
    sim = Simulation(plan)
    sim.setup()
    n0 = sim.particles.n
    while sim.step < 30:
        assert sim.advance(1.0)
    P = sim.particles
    new_ids = sim.physics["memory"].new_ids
    assert P.n == n0 and len(new_ids) == np.sum(np.arange(n0) % 7 == 3)
    assert len(set(P["id"].tolist())) == P.n and new_ids.min() >= n0
    old = P["id"] < n0
    assert np.array_equal(P["memory"][old], 2.0 * P["id"][old] + 1)
    assert np.all(P["memory"][~old] == -1.0)
    sim.evaluate()  # the generated pass against a brute-force sum over the current state
    x = P["x"]
    d = x[:, None, :] - x[None, :, :]
    d -= np.round(d)
    w, _ = evaluate(np.linalg.norm(d, axis=2), "cubic_spline", 2, sim.h)
    np.fill_diagonal(w, 0.0)
    assert np.allclose(P["neighbour_memory"], w @ P["memory"], rtol=1e-12)


def test_state_does_not_depend_on_the_thread_count(tmp_path, monkeypatch):
    """Every pass gathers a particle's sums on one thread in a fixed order, so the thread
    tuner may switch freely: one and two threads give the same bits."""
    states = []
    for n in ("1", "2"):
        monkeypatch.setenv("SPHKIT_THREADS", n)
        res = run_case_file("drop_in_gas_rest.yaml", tmp_path / n, "resolution.nx=20", "time.max_steps=30")
        assert res.summary["threads"] == min(int(n), res.summary["threads"] if n == "1" else 2)
        P = res.sim.particles
        order = np.argsort(P["id"])
        states.append(np.hstack([P["x"][order], P["u"][order], P["rho"][order, None]]))
    assert np.array_equal(states[0], states[1])


def test_generated_loops_are_cached_between_processes(tmp_path):
    """The first process writes the pass modules and numba compiles them into its cache; a
    second process of the same case writes no module and no cache entry (it loads them)."""
    import os
    import subprocess
    import sys

    import yaml

    from conftest import still_water
    case = tmp_path / "still.yaml"
    raw = still_water(8)
    raw["time"] = {"t_end": 1.0, "max_steps": 3}
    case.write_text(yaml.safe_dump(raw))
    env = dict(os.environ, SPHKIT_CACHE_DIR=str(tmp_path / "loops"))
    env.pop("NUMBA_CACHE_DIR", None)  # numba then caches beside the modules, where this test looks

    def run(out: str) -> dict[str, float]:
        subprocess.run([sys.executable, "-m", "sphkit.cli", "run", str(case), "--out", str(tmp_path / out),
                        "--quiet"], env=env, check=True, capture_output=True)
        return {str(p.relative_to(tmp_path)): p.stat().st_mtime_ns for p in (tmp_path / "loops").rglob("*")
                if p.is_file()}

    first = run("one")
    modules = [k for k in first if k.endswith(".py")]
    assert len(modules) >= 3 and any(k.endswith(".nbi") for k in first)
    assert run("two") == first


def test_an_unwritable_loop_cache_falls_back_to_the_temp_folder(tmp_path, monkeypatch):
    from sphkit import loops
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("a file where the cache folder should be")
    monkeypatch.setenv("SPHKIT_CACHE_DIR", str(blocker / "loops"))
    path = loops._write_module("sphkit_loop_test_fallback", "x = 1\n")
    assert path.read_text() == "x = 1\n" and blocker not in path.parents
