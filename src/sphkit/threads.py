"""How many threads the numba loops of a run use.

A step is a handful of parallel regions; each ends when its slowest thread does, so beside a
competing process a region waits for a descheduled thread. Below `SERIAL_BELOW` particles a
run uses one thread (the parallel regions then cost nothing to synchronise); above it, all
cores. `SPHKIT_THREADS` (or `sphkit run --threads N`) overrides. The threshold and the wait
policy are measured in docs/benchmarks.md (benchmarks/threads.py).
"""
from __future__ import annotations

import os

import numba

#: particle count below which one thread beats two beside a competing process (measured)
SERIAL_BELOW = 0


def choose(n_particles: int, requested: int | None = None) -> int:
    """Threads for a run of n particles: requested, else $SPHKIT_THREADS, else the rule above."""
    available = numba.config.NUMBA_NUM_THREADS
    if requested is None and os.environ.get("SPHKIT_THREADS"):
        requested = int(os.environ["SPHKIT_THREADS"])
    if requested is not None:
        return max(1, min(int(requested), available))
    return 1 if n_particles < SERIAL_BELOW else available


def apply(n_particles: int, requested: int | None = None) -> int:
    k = choose(n_particles, requested)
    numba.set_num_threads(k)
    return k
