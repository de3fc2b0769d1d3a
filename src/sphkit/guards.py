"""Run guards: what a weakly compressible run must not do silently.

After every step the core measures, over the fluid, the largest density deviation
|rho/rho_0 - 1| (a weakly compressible run should stay near 1 %; above `DENSITY_WARN` the
sound speed is too low for the flow: the water-box test case reached 10 %), and counts fluid
particles outside the domain on its non-periodic axes (splashed out of a container, or through
a wall). Both go into the progress line and summary.json (`guards`), with a warning printed
once when a level is crossed.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass, field

import numpy as np
from numba import njit

#: |rho/rho_0 - 1| above which a run warns (the weakly compressible target is 1 %)
DENSITY_WARN = 0.03


@njit(cache=True)
def measure(rho, phase, mobile, rho0, x, lo, hi, bounded):
    """(largest |rho/rho0 - 1| over the fluid, fluid particles outside [lo, hi] on bounded axes)."""
    dev = 0.0
    out = 0
    n, dim = x.shape
    for i in range(n):
        if not mobile[i]:
            continue
        d = abs(rho[i] / rho0[phase[i]] - 1.0)
        if d > dev:
            dev = d
        for a in range(dim):
            if bounded[a] and (x[i, a] < lo[a] or x[i, a] > hi[a]):
                out += 1
                break
    return dev, out


@dataclass
class Guards:
    lo: np.ndarray
    hi: np.ndarray
    bounded: np.ndarray
    stream: object = sys.stderr
    max_density_deviation: float = 0.0
    density_deviation: float = 0.0
    outside: int = 0
    max_outside: int = 0
    warnings: list[str] = field(default_factory=list)

    @classmethod
    def for_case(cls, case, stream=sys.stderr) -> "Guards":
        dim = case.dimension
        periodic = list(case.domain.periodic or [False] * dim)
        return cls(np.array(case.domain.lo, float), np.array(case.domain.hi, float),
                   np.array([0 if p else 1 for p in periodic], np.int8), stream)

    def check(self, sim) -> None:
        P = sim.particles
        dev, out = measure(P["rho"], P["phase"], P["mobile"], sim.phases["rho0"], P["x"],
                           self.lo, self.hi, self.bounded)
        self.density_deviation, self.outside = dev, out
        if dev > self.max_density_deviation:
            if dev > DENSITY_WARN >= self.max_density_deviation:
                self._warn(f"density deviates {100 * dev:.1f} % from rho_0 at step {sim.step} "
                           f"(t = {sim.t:.4g} s; weakly compressible target 1 %, warning above "
                           f"{100 * DENSITY_WARN:g} %): raise the sound speed "
                           "(physics.continuity.sound_speed_factor or phases.<name>.sound_speed)")
            self.max_density_deviation = dev
        if out > self.max_outside:
            if self.max_outside == 0:
                self._warn(f"{out} fluid particle(s) left the domain at step {sim.step} (t = {sim.t:.4g} s)")
            self.max_outside = out

    def _warn(self, text: str) -> None:
        self.warnings.append(text)
        if self.stream is not None:
            print(f"sphkit: warning: {text}", file=self.stream, flush=True)

    def summary(self) -> dict:
        return {"max_density_deviation": self.max_density_deviation,
                "density_warn_level": DENSITY_WARN,
                "fluid_outside_domain_max": self.max_outside,
                "fluid_outside_domain_end": self.outside,
                "warnings": list(self.warnings)}
