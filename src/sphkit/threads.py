"""How many threads the numba loops of a run use, chosen by measuring.

A step is a handful of parallel regions, and each ends when its slowest thread does: beside
one competing CPU-bound process a region waits for a descheduled thread, and two threads ran
the dam break 1.8-2.9x slower than alone — slower than one thread, which the competitor
barely touches (1.0-1.04x; docs/benchmarks.md, benchmarks/threads.py). Alone, two threads
are 1.4-1.9x faster than one. No fixed rule wins both, so a run measures: `Tuner` times
every step, and every `period_s` of wall time runs a short window of steps with the other
thread count, keeping whichever had the shorter median step. Results do not depend on it:
every pair loop gathers each particle's sums on one thread in a fixed order (no reduction
across threads), so the state is bit-identical whatever the thread count.

`SPHKIT_THREADS=N` (or `numba`'s own NUMBA_NUM_THREADS) fixes the count and turns the tuner off.
"""
from __future__ import annotations

import os
import statistics
import time

import numba


def available() -> int:
    return int(numba.config.NUMBA_NUM_THREADS)


def requested() -> int | None:
    value = os.environ.get("SPHKIT_THREADS")
    return max(1, min(int(value), available())) if value else None


class Tuner:
    """Keeps the thread count whose recent steps were faster; probes the other now and then."""

    def __init__(self, window: int = 12, period_s: float = 2.0, warmup: int = 3):
        fixed = requested()
        self.enabled = fixed is None and available() > 1
        self.options = (available(), 1)
        self.current = fixed or available()
        self.window, self.period_s, self.warmup = window, period_s, warmup
        self.samples: dict[int, list[float]] = {k: [] for k in self.options}
        self.probing = False
        self.last_probe = time.perf_counter()
        self.switches = 0
        self.steps = 0
        numba.set_num_threads(self.current)

    def step_done(self, seconds: float) -> None:
        self.steps += 1
        if not self.enabled or self.steps <= self.warmup:
            return
        mine = self.samples[self.current]
        mine.append(seconds)
        del mine[:-self.window]
        now = time.perf_counter()
        if self.probing:
            if len(mine) >= self.window:
                other = self.options[1] if self.current == self.options[0] else self.options[0]
                best = min((self.current, other),
                           key=lambda k: statistics.median(self.samples[k]) if self.samples[k] else float("inf"))
                self._use(best)
                self.probing = False
                self.last_probe = now
        elif len(mine) >= self.window and now - self.last_probe > self.period_s:
            self.probing = True
            other = self.options[1] if self.current == self.options[0] else self.options[0]
            self.samples[other] = []
            self._use(other)

    def _use(self, k: int) -> None:
        if k != self.current:
            self.switches += 1
        self.current = k
        numba.set_num_threads(k)
