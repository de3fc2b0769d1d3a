"""Run guards: what a weakly compressible run must not do silently.

After every step the core measures, over the fluid, the largest density deviation
|rho/rho_0 - 1| (a weakly compressible run should stay near 1 %; above `DENSITY_WARN` the
sound speed is too low for the flow: the water-box test case reached 10 %), and counts fluid
particles outside the domain on its non-periodic axes (splashed out of a container, or through
a wall) and fluid particles inside a wall (nearer than 0.5 dx to a wall particle: also walls
inside the domain), and the largest Mach number |u|/c of a fluid particle against its phase's sound speed
(above sqrt(DENSITY_WARN) = 0.17 the density varies by about Ma^2 > 3 %), and the share of the
fluid below zero absolute pressure (where a run has a pressure field): tension makes SPH
particles clump (the tensile instability; the 2 m/s drop impact blew apart with 83 % of its
liquid in tension, docs/impact.md), and a background pressure above the largest pressure
swing (rho c U at an impact) keeps the fluid out of it. That warning only with several fluid
phases: a single-phase free surface is held at p = 0 and dips below it as a matter of course
(the dam break at a/10: 89 % of the water at p < 0 in one snapshot, its front within 5 % of
the experiment). And, every `PAIR_EVERY` steps, the share of the fluid in pairs: particles with a fluid neighbour nearer
than `PAIR_DISTANCE` of their own spacing (m/rho)^(1/dim) (a lattice's nearest neighbour sits
at 1, a hexagonal arrangement's at 1.07; a pair at about 0.5): a pair acts as one particle,
so the run has half the resolution it claims. Measured with the cubic spline at h = 1.3 dx
under a background pressure: 80-88 % of the gas and 20-51 % of the liquid of the main job
(hot_1ms, 16 per D) in pairs within 5-15 us, 84 % of the gas and 62 % of the water in the
drop oscillation at 10 per D; with Wendland C2, none (docs/interface.md). All go into
summary.json (`guards`), the first two into the progress line, with a warning printed once
when a level is crossed.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass, field

import numpy as np
from numba import njit

#: |rho/rho_0 - 1| above which a run warns (the weakly compressible target is 1 %)
DENSITY_WARN = 0.03
#: Mach number above which a run warns: the density varies by about Ma^2
MACH_WARN = DENSITY_WARN ** 0.5


@njit(cache=True)
def measure(rho, phase, mobile, rho0, x, lo, hi, bounded, u, c):
    """(largest |rho/rho0 - 1| over the fluid, fluid particles outside [lo, hi] on bounded axes,
    largest |u|/c of a fluid particle)."""
    dev = 0.0
    out = 0
    mach2 = 0.0
    n, dim = x.shape
    for i in range(n):
        if mobile[i] != 1:  # walls and mirror particles
            continue
        d = abs(rho[i] / rho0[phase[i]] - 1.0)
        if d > dev:
            dev = d
        s2 = 0.0
        for a in range(dim):
            s2 += u[i, a] * u[i, a]
        ci = c[phase[i]]
        if ci > 0.0 and s2 / (ci * ci) > mach2:
            mach2 = s2 / (ci * ci)
        for a in range(dim):
            if bounded[a] and (x[i, a] < lo[a] or x[i, a] > hi[a]):
                out += 1
                break
    return dev, out, np.sqrt(mach2)


#: share of the fluid below zero absolute pressure above which a run warns
TENSION_WARN = 0.01


@njit(cache=True)
def tension_share(p, mobile):
    """Share of the fluid particles with p < 0 (absolute: p includes the background pressure)."""
    n = 0
    below = 0
    for i in range(mobile.size):
        if mobile[i] != 1:
            continue
        n += 1
        if p[i] < 0.0:
            below += 1
    return below / n if n else 0.0


#: share of the fluid in pairs above which a run warns
PAIR_WARN = 0.1
#: two fluid particles nearer than this fraction of the smaller one's spacing are a pair
PAIR_DISTANCE = 0.6
#: steps between pairing counts (pairs form over hundreds of steps; counted every step the
#: pass cost 2.5 % of the 16-per-D impact's step: 0.55 of 22 ms)
PAIR_EVERY = 10


@njit(cache=True)
def paired_share(offsets, idx, r, mobile, m, rho, dim, fraction):
    """Share of the fluid particles (mobile == 1) with a fluid neighbour nearer than `fraction`
    of the smaller of their spacings (m/rho)^(1/dim)."""
    n = 0
    paired = 0
    for a in range(mobile.size):
        if mobile[a] != 1:
            continue
        n += 1
        sa = (m[a] / rho[a]) ** (1.0 / dim)
        for k in range(offsets[a], offsets[a + 1]):
            b = idx[k]
            if mobile[b] != 1 or r[k] >= fraction * sa:
                continue
            if r[k] < fraction * (m[b] / rho[b]) ** (1.0 / dim):
                paired += 1
                break
    return paired / n if n else 0.0


#: a fluid particle closer than this (in dx) to a wall particle is inside the wall: the first
#: fluid layer sits a whole dx from the first wall layer's centres
WALL_DEPTH = 0.5


@njit(cache=True)
def inside_walls(offsets, idx, r, mobile, depth):
    """Fluid particles with a wall particle nearer than `depth`: they have crossed a wall
    surface (also a wall inside the domain, which the outside count cannot see)."""
    count = 0
    for a in range(mobile.size):
        if mobile[a] != 1:
            continue
        for k in range(offsets[a], offsets[a + 1]):
            if not mobile[idx[k]] and r[k] < depth:
                count += 1
                break
    return count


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
    max_mach: float = 0.0
    in_walls: int = 0
    max_in_walls: int = 0
    tension: float = 0.0
    max_tension: float = 0.0
    paired: float = 0.0
    max_paired: float = 0.0
    warnings: list[str] = field(default_factory=list)

    @classmethod
    def for_case(cls, case, stream=sys.stderr) -> "Guards":
        dim = case.ndim
        periodic = list(case.domain.periodic or [False] * dim)
        return cls(np.array(case.domain.lo, float), np.array(case.domain.hi, float),
                   np.array([0 if p else 1 for p in periodic], np.int8), stream)

    def check(self, sim) -> None:
        P = sim.particles
        c = sim.phases["c"] if "c" in sim.phases else np.zeros(len(sim.phases.names))
        dev, out, mach = measure(P["rho"], P["phase"], P["mobile"], sim.phases["rho0"], P["x"],
                                 self.lo, self.hi, self.bounded, P["u"], np.nan_to_num(np.asarray(c, float)))
        if mach > self.max_mach:
            if mach > MACH_WARN >= self.max_mach:
                self._warn(f"Mach number |u|/c reached {mach:.2f} at step {sim.step} (t = {sim.t:.4g} s; "
                           f"the density varies by about Ma^2, warning above {MACH_WARN:.2f}): raise the "
                           "sound speed (physics.continuity.sound_speed_factor or phases.<name>.sound_speed)")
            self.max_mach = mach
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
        if "p" in P:
            self.tension = tension_share(P["p"], P["mobile"])
            if self.tension > self.max_tension:
                if self.tension > TENSION_WARN >= self.max_tension and len(sim.scene.fluid_phases) > 1:
                    self._warn(f"{100 * self.tension:.1f} % of the fluid is below zero absolute pressure at step "
                               f"{sim.step} (t = {sim.t:.4g} s; warning above {100 * TENSION_WARN:g} %): tension "
                               "makes particles clump; raise the background pressure (phases.<name>.p_background) "
                               "above the largest pressure swing (about rho c U where a fluid hits a wall)")
                self.max_tension = self.tension
        nb = sim.nbrs
        pairs_current = nb.offsets is not None and nb.offsets.size == P.n + 1
        if pairs_current and sim.step % PAIR_EVERY == 0:
            mass = P["m_planar"] if "m_planar" in P else P["m"]  # axisymmetric: the planar mass
            self.paired = paired_share(nb.offsets, nb.idx, nb.r, P["mobile"], mass, P["rho"], sim.dim,
                                       PAIR_DISTANCE)
            if self.paired > self.max_paired:
                if self.paired > PAIR_WARN >= self.max_paired:
                    self._warn(f"{100 * self.paired:.0f} % of the fluid particles are in pairs at step {sim.step} "
                               f"(t = {sim.t:.4g} s: a neighbour nearer than {PAIR_DISTANCE:g} of their spacing; "
                               f"warning above {100 * PAIR_WARN:g} %): a pair acts as one particle. The cubic "
                               "spline pairs under a background pressure (measured); resolution.kernel: "
                               "wendland_c2 did not")
                self.max_paired = self.paired
        if sim.scene.n_wall and pairs_current:
            self.in_walls = inside_walls(nb.offsets, nb.idx, nb.r, P["mobile"], WALL_DEPTH * sim.dx)
            if self.in_walls > self.max_in_walls:
                if self.max_in_walls == 0:
                    self._warn(f"{self.in_walls} fluid particle(s) crossed a wall at step {sim.step} "
                               f"(t = {sim.t:.4g} s: nearer than {WALL_DEPTH:g} dx to a wall particle)")
                self.max_in_walls = self.in_walls

    def _warn(self, text: str) -> None:
        self.warnings.append(text)
        if self.stream is not None:
            print(f"sphkit: warning: {text}", file=self.stream, flush=True)

    def summary(self) -> dict:
        return {"max_density_deviation": self.max_density_deviation,
                "density_warn_level": DENSITY_WARN,
                "fluid_outside_domain_max": self.max_outside,
                "fluid_outside_domain_end": self.outside,
                "fluid_in_walls_max": self.max_in_walls,
                "fluid_in_walls_end": self.in_walls,
                "fluid_below_zero_pressure_max": self.max_tension,
                "fluid_below_zero_pressure_end": self.tension,
                "fluid_paired_max": self.max_paired,
                "fluid_paired_end": self.paired,
                "paired_warn_level": PAIR_WARN,
                "max_mach": self.max_mach,
                "mach_warn_level": MACH_WARN,
                "warnings": list(self.warnings)}
