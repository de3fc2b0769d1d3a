"""Checkpoint and resume: a run killed with SIGKILL and resumed ends bit-identical to one that
was never interrupted; a resume that cannot work says why."""
import json
import os
import random
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from conftest import CASES

CASE = str(CASES / "drop_in_gas_rest.yaml")
SETS = ["--set", "resolution.nx=16", "--set", "time.t_end=2e-5", "--set", "output.checkpoint_every=25",
        "--set", "resolution.neighbor_skin=0.02",  # frequent rebuilds: checkpoints wait for a reorder
        "--set", "output.pictures=0", "--set", "output.snapshots=4"]


#: an axisymmetric run: its mirror particles and their bookkeeping must come back as they were
AXI_CASE = str(CASES / "drop_at_rest_axisymmetric.yaml")
AXI_SETS = ["--set", "resolution.nx=10", "--set", "time.t_end=1.2e-5", "--set", "output.checkpoint_every=25",
            "--set", "resolution.neighbor_skin=0.02", "--set", "output.pictures=0", "--set", "output.snapshots=4"]


def sphkit(*args, case: str = CASE, sets: list[str] = SETS) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "sphkit.cli", "run", case, "--quiet", *args, *sets],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def final_state(out) -> dict:
    with h5py.File(out / "result.h5") as f:
        g = f["snapshots"]
        last = g[sorted(g)[-1]]
        return {"step": int(last.attrs["step"]), "n_snapshots": len(g), **{k: last[k][()] for k in last}}


def checkpoint_step(out) -> int | None:
    try:
        import pickle
        with open(out / "checkpoint.pkl", "rb") as f:
            return pickle.load(f)["sim"]["step"]
    except (OSError, EOFError, KeyError):
        return None


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("ck") / "whole"
    p = sphkit("--out", str(out))
    assert p.wait(timeout=300) == 0, p.stderr.read()
    return out


def kill_and_resume(uninterrupted, tmp_path, kills: int, seed: int, case: str = CASE,
                    sets: list[str] = SETS) -> list[int]:
    """Kill runs with SIGKILL at random moments after their first checkpoint, resume each, and
    compare with the uninterrupted run; returns the checkpoint steps they resumed from."""
    reference = final_state(uninterrupted)
    summary = json.loads((uninterrupted / "summary.json").read_text())
    rng = random.Random(seed)
    resumed_from = []
    for k in range(3 * kills):
        if len(resumed_from) == kills:
            break
        out = tmp_path / f"killed{k}"
        p = sphkit("--out", str(out), case=case, sets=sets)
        t0 = time.time()
        while checkpoint_step(out) is None and p.poll() is None and time.time() - t0 < 120:
            time.sleep(0.05)
        time.sleep(rng.uniform(0.0, 1.0))  # a random moment after the first checkpoint
        if p.poll() is not None:  # it finished first: not a kill, try another moment
            p.wait()
            continue
        os.kill(p.pid, signal.SIGKILL)
        p.wait()
        killed_at = checkpoint_step(out)
        with h5py.File(out / "result.h5") as f:  # readable after the kill, every snapshot whole
            for g in f["snapshots"].values():
                assert {"x", "u", "rho"} <= set(g) and g["x"].shape[0] == g.attrs["n"]
        r = sphkit("--resume", str(out), case=case, sets=sets)
        assert r.wait(timeout=300) == 0, r.stderr.read()
        state = final_state(out)
        assert state["step"] == reference["step"] and state["n_snapshots"] == reference["n_snapshots"]
        for name in ("x", "u", "rho", "m", "p"):
            assert np.array_equal(state[name], reference[name]), f"{name} differs after resuming at {killed_at}"
        resumed = json.loads((out / "summary.json").read_text())
        assert resumed["metrics"] == summary["metrics"] and resumed["steps"] == summary["steps"]
        resumed_from.append(killed_at)
    assert len(resumed_from) == kills, f"only {len(resumed_from)} of {kills} runs could be killed in time"
    return resumed_from


def test_killed_runs_resume_to_the_same_final_state(uninterrupted, tmp_path):
    """One SIGKILL after the first checkpoint; kill_and_resume asserts the resumed final state
    (x, u, rho, m, p), step count and summary metrics equal the uninterrupted run's."""
    steps = kill_and_resume(uninterrupted, tmp_path, kills=1, seed=12)
    assert len(steps) == 1 and 0 < steps[0] < json.loads((uninterrupted / "summary.json").read_text())["steps"]


@pytest.mark.slow
def test_a_killed_axisymmetric_run_resumes_to_the_same_final_state(tmp_path):
    """End to end, with mirror particles (15 s). The checkpoint's axis state is checked
    directly in test_axisymmetric.py; this run also passed before it was saved, because the
    next step re-selects mirrors that cover the wrong particles."""
    whole = tmp_path / "whole"
    p = sphkit("--out", str(whole), case=AXI_CASE, sets=AXI_SETS)
    assert p.wait(timeout=300) == 0, p.stderr.read()
    steps = kill_and_resume(whole, tmp_path, kills=1, seed=7, case=AXI_CASE, sets=AXI_SETS)
    assert len(steps) == 1 and steps[0] > 0


@pytest.mark.slow
def test_twenty_kills_resume_to_the_same_final_state(uninterrupted, tmp_path):
    steps = kill_and_resume(uninterrupted, tmp_path, kills=20, seed=2026)
    print("resumed from checkpoint steps", steps)
    assert len(set(steps)) > 3  # the kills fell at different moments


def test_resume_of_another_case_is_refused(uninterrupted):
    p = subprocess.run([sys.executable, "-m", "sphkit.cli", "run", CASE, "--quiet", "--resume", str(uninterrupted),
                        *SETS, "--set", "resolution.nx=18"], capture_output=True, text=True)
    assert p.returncode == 2 and "differs from the one the checkpointed run used" in p.stderr


def test_resume_without_a_checkpoint_is_refused(tmp_path):
    p = subprocess.run([sys.executable, "-m", "sphkit.cli", "run", CASE, "--quiet", "--resume", str(tmp_path)],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "no checkpoint" in p.stderr
