"""Checkpoints: everything a run needs to continue, written atomically, read back on --resume.

A checkpoint holds the particle arrays (every declared field, in their current order), the
simulation's clock and counters, each physics' own state (its instance attributes: probes'
samples, split/merge counts, ...) and the driver's (snapshot schedule, guards). It is written
to a temporary file in the same directory, flushed, fsync'ed and renamed over the previous
one, so a kill at any moment leaves the last complete checkpoint.

Determinism: a checkpoint is taken right after one of the core's own particle reorders (the
driver waits for it), which rebuild the pair list from the positions; a resumed run rebuilds it
from the same positions, so its pair sums run in the same order and, the loops being
per-particle gathers, it reproduces the uninterrupted run bit for bit (tested with kill -9 at
random moments), and a run with checkpoints is the run without them.
"""
from __future__ import annotations

import os
import pickle
from pathlib import Path

import numpy as np

FORMAT = 1
NAME = "checkpoint.pkl"
#: attributes of the simulation that the step loop changes
SIM_STATE = ("t", "step", "dt", "dt_stable", "max_speed", "next_id", "_last_reorder", "dt_limits")


class CheckpointError(ValueError):
    """A checkpoint that cannot be used to resume; the message says why."""


def physics_state(phys) -> dict:
    """A physics' own state: its instance attributes except its config (from the case) and
    references to the simulation or to functions (rebuilt by setup)."""
    out = {}
    for key, value in vars(phys).items():
        if key == "config" or callable(value) or key.startswith("_sim"):
            continue
        try:
            pickle.dumps(value)
        except Exception as exc:
            raise CheckpointError(f"{phys.section}.{phys.name}: attribute {key!r} cannot be saved in a "
                                  f"checkpoint ({type(exc).__name__}); keep per-run state picklable") from None
        out[key] = value
    return out


def save(path: Path, sim, case_json: str, driver: dict) -> None:
    """Write the checkpoint atomically (temporary file, fsync, rename)."""
    P = sim.particles
    state = {
        "format": FORMAT,
        "case": case_json,
        "sim": {k: getattr(sim, k) for k in SIM_STATE},
        "arrays": {k: np.array(v) for k, v in P.arrays.items()},
        "physics": {name: physics_state(phys) for name, phys in sim.physics.items()},
        "driver": driver,
        # axisymmetric runs: which original each mirror row copies, and the reflection count
        "axis": dict(vars(sim.axis)) if sim.axis is not None else None,
    }
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        pickle.dump(state, f, protocol=pickle.HIGHEST_PROTOCOL)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    try:  # the rename itself reaches the disk
        fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
    except OSError:
        pass


def load(path: Path, case_json: str) -> dict:
    """Read a checkpoint and check that it belongs to this case."""
    path = Path(path)
    if not path.exists():
        raise CheckpointError(f"--resume: no checkpoint in {path.parent}/ (a run writes one every "
                              "output.checkpoint_every steps)")
    with open(path, "rb") as f:
        state = pickle.load(f)
    if state.get("format") != FORMAT:
        raise CheckpointError(f"--resume: checkpoint format {state.get('format')} is not {FORMAT}")
    if state["case"] != case_json:
        raise CheckpointError("--resume: the case (with its --set overrides) differs from the one the "
                              "checkpointed run used; give the same case and overrides")
    return state


def restore(sim, state: dict) -> None:
    """Put a set-up simulation into the checkpointed state."""
    P = sim.particles
    arrays = state["arrays"]
    n = len(arrays["x"])
    for name, arr in arrays.items():
        P.arrays[name] = np.ascontiguousarray(arr)
    for name, rate in list(P.rates.items()):
        P.rates[name] = np.zeros((n,) + rate.shape[1:])
    P.n = n
    for key, value in state["sim"].items():
        setattr(sim, key, value)
    for name, values in state["physics"].items():
        vars(sim.physics[name]).update(values)
    if sim.axis is not None and state.get("axis") is not None:
        vars(sim.axis).update(state["axis"])
    sim.nbrs.invalidate()
