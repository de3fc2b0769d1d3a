"""How many threads the numba loops of a run use, chosen by measuring.

A step is a handful of parallel regions, and each ends when its slowest thread does: beside
one competing CPU-bound process a region waits for a descheduled thread, and two threads ran
the dam break 2.7-18x slower than alone, slower than one thread, which the competitor slows
1.0-1.1x (docs/benchmarks.md, benchmarks/threads.py). Alone, two threads are up to 1.9x
faster than one. No fixed rule wins both, so a run measures: `Tuner` times every step and,
once its first window is measured and then every `period_s` of wall time (doubling up to 32x
while the choice holds), runs a window with the other thread count, keeping whichever had the
shorter mean step by 10 %. The mean, not the median: beside a competitor most steps are fast
and a few wait a whole scheduler slice, and those few set the throughput. A window is at
least `window` steps and `window_s` seconds, so that it spans several scheduler slices.

Results do not depend on the count: every pair loop gathers each particle's sums on one
thread in a fixed order (no reduction across threads), so the state is bit-identical.
`SPHKIT_THREADS=N` fixes the count and turns the tuner off.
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

    def __init__(self, window: int = 12, window_s: float = 0.06, period_s: float = 2.0, warmup: int = 3):
        fixed = requested()
        self.enabled = fixed is None and available() > 1
        self.options = (available(), 1)
        self.current = fixed or available()
        self.window, self.window_s, self.period_s, self.warmup = window, window_s, period_s, warmup
        self.base_period_s = period_s
        self.samples: dict[int, list[float]] = {k: [] for k in self.options}
        self.totals: dict[int, float] = {k: 0.0 for k in self.options}  # sum of each window
        self.probing = False
        self.last_probe = -float("inf")  # the first probe as soon as a window is measured
        self.switches = 0
        self.steps = 0
        numba.set_num_threads(self.current)

    def step_done(self, seconds: float) -> None:
        self.steps += 1
        if not self.enabled or self.steps <= self.warmup:
            return
        k = self.current
        mine = self.samples[k]
        mine.append(seconds)
        self.totals[k] += seconds
        while len(mine) > self.window and self.totals[k] - mine[0] >= self.window_s:
            self.totals[k] -= mine.pop(0)  # the latest window: >= `window` steps, >= `window_s` s
        full = len(mine) >= self.window and self.totals[k] >= self.window_s
        now = time.perf_counter()
        if self.probing:
            if full:
                other = self.options[1] if self.current == self.options[0] else self.options[0]
                probe = statistics.fmean(mine)  # the probed count is self.current here
                kept = statistics.fmean(self.samples[other]) if self.samples[other] else float("inf")
                # switch only for a clear gain (10 %): alone two threads win by 1.4-1.9x and
                # beside a competitor one thread by about 2x, so noise never decides
                switched = probe < 0.9 * kept
                self._use(self.current if switched else other)
                # a probe that confirms the choice makes the next one wait twice as long
                # (2 s up to 32 s): a probe of the wrong count costs steps
                self.period_s = self.base_period_s if switched else min(2 * self.period_s, 32 * self.base_period_s)
                self.probing = False
                self.last_probe = now
        elif full and now - self.last_probe > self.period_s:
            self.probing = True
            other = self.options[1] if self.current == self.options[0] else self.options[0]
            self.samples[other] = []
            self.totals[other] = 0.0
            self._use(other)

    def _use(self, k: int) -> None:
        if k != self.current:
            self.switches += 1
        self.current = k
        numba.set_num_threads(k)
