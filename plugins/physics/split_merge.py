"""Particle splitting and merging: keeps fluid particle masses within [gamma_min, gamma_max] m_r.

Phase change moves mass between particles (liquid particles shrink, gas particles grow). After
each step a fluid particle with m/m_r > gamma_max splits in two daughters of m/2, and one with
m/m_r < gamma_min merges with its nearest mobile neighbour of its phase (m_r = rho0 dx^dim,
the initial particle mass of its phase). Walls never split or merge.

Split: the daughters copy every field (u, rho, T, Y, ...) and sit at x -+ d e, d = `separation`
(m/rho)^(1/dim); e is the one of `directions` candidate directions (a hash of id and step: a
run is reproducible, no global random state) that keeps the daughters farthest from the other
particles within 2h (daughters of neighbours split in the same step included).
Merge: mass and momentum summed, x the mass-weighted centroid, V = m_a/rho_a + m_b/rho_b,
rho = m/V, p volume-weighted (the linear EOS value of that rho), every other float field
mass-weighted; the kinetic energy the merge removes, m_a m_b |u_a - u_b|^2 / (2 (m_a + m_b)),
goes to heat (T += dKE / (m cp)) when the run has T. Pairing: candidates in order of (m, id),
lightest first; each takes its nearest free partner within 2h whose mass keeps the sum
<= gamma_max m_r; a particle takes part in at most one merge per step.

Axisymmetric runs: m/m_r is read with the planar mass m/(2 pi |r|) and m_r = rho0 dx^2 (a
ring's mass grows with r at a fixed area, so the ring mass alone would split every particle far
from the axis); the split separation uses the planar area. Ring masses are what is halved,
summed and conserved. The mirror particles are taken away during the changes and made again
after them; a daughter placed across the axis is put back at |r|.

Pair list: after_step is not guaranteed a list at the end-of-step positions (the core updates
it only when some plugin has after_step passes), so on a step with a candidate this plugin
calls `sim.nbrs.update(x)` (a no-op check when the list is valid; a rebuild if stale).
Measured noise and the default choices: docs/split_merge.md.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field as F
from pydantic import model_validator

from sphkit.api import MIRROR, PhaseProperty, Physics, PluginConfig, hookimpl
from sphkit.kernels import SUPPORT_RADIUS
from sphkit.operators import separation2


class SplitMergeConfig(PluginConfig):
    gamma_max: float = F(1.5, gt=1.0, le=4.0,
                         description="split a fluid particle when m/m_r exceeds this (PHYSICS.md: 1.5-2)")
    gamma_min: float = F(0.4, gt=0.0, lt=1.0,
                         description="merge a fluid particle when m/m_r falls below this (PHYSICS.md: 0.3-0.5)")
    separation: float = F(0.25, gt=0.0, le=0.5,
                          description="daughters at x -+ separation (m/rho)^(1/dim) [parent size]")
    directions: int = F(8, ge=1, le=64,
                        description="candidate split directions tried (hash of id and step); the one "
                                    "farthest from other particles wins")

    @model_validator(mode="after")
    def _bounds(self):
        if not self.gamma_min < 0.5 * self.gamma_max:
            raise ValueError(f"gamma_min ({self.gamma_min:g}) must be below gamma_max / 2 "
                             f"({0.5 * self.gamma_max:g}): otherwise a split daughter (m/2) would merge "
                             "again at the next step")
        return self


@njit(cache=True)
def classify(m, phase, mobile, m_r, gmax, gmin, flag):
    """flag = 1 (split), -1 (merge candidate), 0; returns the split and merge-candidate counts."""
    ns = 0
    nm = 0
    for i in range(m.size):
        flag[i] = 0
        if mobile[i] != 1:
            continue
        g = m[i] / m_r[phase[i]]
        if g > gmax:
            flag[i] = 1
            ns += 1
        elif g < gmin:
            flag[i] = -1
            nm += 1
    return ns, nm


@njit(cache=True)
def ratio_range(m, phase, mobile, m_r, lo, hi):
    """Update the per-phase min and max of m/m_r over the fluid."""
    for i in range(m.size):
        if mobile[i] == 1:
            g = m[i] / m_r[phase[i]]
            k = phase[i]
            lo[k] = min(lo[k], g)
            hi[k] = max(hi[k], g)


@njit(cache=True)
def pair_merges(order, flag, m, x, phase, mobile, ident, offsets, idx, length, periodic,
                r_max, m_cap, pairs):
    """Lightest candidates first: each takes its nearest free same-phase mobile neighbour
    within r_max (ties: lower id) whose mass keeps the sum <= m_cap; returns the pair count."""
    taken = np.zeros(m.size, dtype=np.bool_)
    count = 0
    r2max = r_max * r_max
    for a in order:
        if taken[a]:
            continue
        best = -1
        best_r2 = r2max
        for k in range(offsets[a], offsets[a + 1]):
            b = idx[k]
            if (b == a or taken[b] or flag[b] == 1 or mobile[b] != 1 or phase[b] != phase[a]
                    or m[a] + m[b] > m_cap[phase[a]]):
                continue
            r2 = separation2(x, a, b, length, periodic)
            if r2 < best_r2 or (r2 == best_r2 and best >= 0 and ident[b] < ident[best]):
                best, best_r2 = b, r2
        if best >= 0:
            taken[a] = True
            taken[best] = True
            pairs[count, 0] = a
            pairs[count, 1] = best
            count += 1
    return count


@njit(cache=True)
def merge_core(pairs, m, x, u, rho, lo, length, periodic):
    """Survivor pairs[k, 0] takes the centroid, summed mass and momentum, rho from V_a + V_b;
    returns the kinetic energy each merge removes."""
    dke = np.empty(pairs.shape[0])
    dim = x.shape[1]
    for k in range(pairs.shape[0]):
        a, b = pairs[k, 0], pairs[k, 1]
        ma, mb = m[a], m[b]
        mt = ma + mb
        du2 = 0.0
        for d in range(dim):
            r = x[b, d] - x[a, d]
            if periodic[d]:
                r -= length[d] * np.round(r / length[d])
            x[a, d] += mb / mt * r
            if periodic[d]:
                x[a, d] = lo[d] + (x[a, d] - lo[d]) % length[d]
            du = u[a, d] - u[b, d]
            du2 += du * du
            u[a, d] = (ma * u[a, d] + mb * u[b, d]) / mt
        dke[k] = 0.5 * ma * mb / mt * du2
        rho[a] = mt / (ma / rho[a] + mb / rho[b])
        m[a] = mt
    return dke


@njit(cache=True)
def weighted_rows(a2, pairs, wa, wb):
    """Row pairs[k, 0] of a 2D view becomes (wa a + wb b) / (wa + wb)."""
    for k in range(pairs.shape[0]):
        a, b = pairs[k, 0], pairs[k, 1]
        s = wa[k] + wb[k]
        for c in range(a2.shape[1]):
            a2[a, c] = (wa[k] * a2[a, c] + wb[k] * a2[b, c]) / s


@njit(cache=True)
def _hash01(a, b, c):
    """A uniform number in [0, 1) from three non-negative integers (splitmix64 finaliser)."""
    z = (np.uint64(a) * np.uint64(0x9E3779B97F4A7C15) + np.uint64(b) * np.uint64(0xBF58476D1CE4E5B9)
         + np.uint64(c) * np.uint64(0x94D049BB133111EB))
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z = z ^ (z >> np.uint64(31))
    return (z >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True)
def _direction(ident, step, k, ndir, dim, e):
    """Candidate direction k of a particle: in 2D the half circle in ndir steps from a hashed
    angle (e and -e give the same pair), in 3D hashed unit vectors."""
    if dim == 1:
        e[0] = 1.0
    elif dim == 2:
        t = np.pi * (_hash01(ident, step, 0) + k / ndir)
        e[0] = np.cos(t)
        e[1] = np.sin(t)
    else:
        z = 2.0 * _hash01(ident, step, 2 * k + 1) - 1.0
        t = 2.0 * np.pi * _hash01(ident, step, 2 * k + 2)
        s = np.sqrt(max(1.0 - z * z, 0.0))
        e[0] = s * np.cos(t)
        e[1] = s * np.sin(t)
        e[2] = z


@njit(cache=True)
def place_splits(splits, alive, x, m, rho, ident, step, offsets, idx, length, periodic,
                 separation, ndir, r_max, disp):
    """disp[j] = d e of split j: of ndir candidate directions the one whose daughters x -+ d e
    are farthest from the live particles within r_max (and from the daughters of neighbours
    placed before it, in the order of `splits`)."""
    n, dim = x.shape
    slot = np.full(n, -1, dtype=np.int64)
    e = np.zeros(dim)
    p = np.zeros(dim)
    for j in range(splits.size):
        a = splits[j]
        d = separation * (m[a] / rho[a]) ** (1.0 / dim)
        best = -1.0
        for k in range(ndir if dim > 1 else 1):
            _direction(ident[a], step, k, ndir, dim, e)
            worst = r_max * r_max
            for nb in range(offsets[a], offsets[a + 1]):
                b = idx[nb]
                if not alive[b] or b == a:
                    continue
                for sa in (-1.0, 1.0):  # the two daughters of a
                    for sb in (-1.0, 0.0, 1.0):  # b itself, or its daughters if it split already
                        if (slot[b] < 0) != (sb == 0.0):
                            continue
                        s = 0.0
                        for c in range(dim):
                            r = x[a, c] + sa * d * e[c] - x[b, c]
                            if sb != 0.0:
                                r -= sb * disp[slot[b], c]
                            if periodic[c]:
                                r -= length[c] * np.round(r / length[c])
                            s += r * r
                        worst = min(worst, s)
            if worst > best:
                best = worst
                for c in range(dim):
                    p[c] = d * e[c]
        for c in range(dim):
            disp[j, c] = p[c]
        slot[a] = j


@njit(cache=True)
def shift_rows(x, rows, disp, sign, lo, length, periodic):
    """x[rows[j]] += sign disp[j], wrapped on periodic axes."""
    for j in range(rows.size):
        a = rows[j]
        for c in range(x.shape[1]):
            x[a, c] += sign * disp[j, c]
            if periodic[c]:
                x[a, c] = lo[c] + (x[a, c] - lo[c]) % length[c]


def _totals(P, cp) -> tuple[float, np.ndarray, float, float | None]:
    """Fluid mass, momentum, momentum scale sum m|u| and energy sum m (cp T + u^2/2)."""
    fluid = P["mobile"] == 1
    m, u = P["m"][fluid], P["u"][fluid]
    mom = (m[:, None] * u).sum(axis=0)
    scale = float(np.sum(m * np.linalg.norm(u, axis=1)))
    energy = None
    if cp is not None and "T" in P:
        energy = float(np.sum(m * (cp[P["phase"][fluid]] * P["T"][fluid] + 0.5 * np.sum(u * u, axis=1))))
    return float(m.sum()), mom, scale, energy


#: fields a merge does not mass-weight (handled by merge_core, volume-weighted, or identity)
_SPECIAL = {"x", "u", "m", "rho", "p", "id"}


class SplitMerge(Physics):
    name = "split_merge"
    stage = "topology"
    summary = "split heavy and merge light fluid particles (mass, momentum, energy conserved)"
    Config = SplitMergeConfig
    axisymmetric = True
    phase_properties = {
        "cp": PhaseProperty(None, "specific heat capacity C_p [J/(kg K)]", ge=0.0),
    }

    @classmethod
    def needed(cls, scene, config):
        key = "physics.split_merge"
        if key in scene.sections:
            return True, f"requested in the case ({key})"
        if "physics.phase_change" in scene.disabled:
            return False, "particle masses do not change (physics.phase_change.enabled: false)"
        from sphkit_plugins.physics.phase_change import evaporation_roles
        liquid, gases, why = evaporation_roles(scene)  # the same rule as the phase change's
        if liquid is not None:
            return True, (f"phase change moves mass ({why}): particles split above {config.gamma_max:g} m_r "
                          f"and merge below {config.gamma_min:g} m_r")
        return False, f"particle masses do not change ({why})"

    def setup(self, sim):
        P = sim.particles
        self.m_r = np.ascontiguousarray(sim.phases["rho0"] * sim.dx ** sim.dim, dtype=float)
        self.m_cap = self.config.gamma_max * self.m_r
        self.r_max = SUPPORT_RADIUS * sim.h
        g = sim.nbrs.grid
        self.lo = np.ascontiguousarray(g.lo[:sim.dim])
        self.length = np.ascontiguousarray((g.hi - g.lo)[:sim.dim])
        self.periodic = np.ascontiguousarray(g.periodic[:sim.dim])
        cp = sim.phases["cp"] if "cp" in sim.phases else None
        self.cp = None if cp is None else np.nan_to_num(cp, nan=0.0)
        nph = len(sim.phases.names)
        self.ratio_lo = np.full(nph, np.inf)
        self.ratio_hi = np.full(nph, -np.inf)
        # m/m_r range over the run after each step's changes (the initial state is not counted)
        self.n0 = int(np.sum(P["mobile"] == 1))
        self.n_min = self.n_max = int(P.n)
        self.splits = self.merges = 0
        self.heat_unplaced = 0.0  # [J] merge KE with no T field (or cp = 0) to put it in
        self.worst = {"mass": 0.0, "momentum": 0.0, "energy": 0.0}
        self._flag = np.zeros(P.n, dtype=np.int8)

    @staticmethod
    def measured_mass(sim) -> np.ndarray:
        """The mass m/m_r reads: m, or in an axisymmetric run the planar m / (2 pi |r|) that the
        core keeps current (`m_planar`, refreshed after each step and after the mirrors are made)."""
        return sim.particles["m_planar" if sim.scene.axisymmetric else "m"]

    def after_step(self, sim):
        P = sim.particles
        if self._flag.size != P.n:
            self._flag = np.zeros(P.n, dtype=np.int8)
        cfg = self.config
        ns, nm = classify(self.measured_mass(sim), P["phase"], P["mobile"], self.m_r, cfg.gamma_max,
                          cfg.gamma_min, self._flag)
        if ns or nm:
            real = P["mobile"] != MIRROR
            flag = self._flag[real].copy()  # the mirrors (flag 0) are the last rows
            with sim.real_particles() as P:
                self._change(sim, flag)
        ratio_range(self.measured_mass(sim), P["phase"], P["mobile"], self.m_r, self.ratio_lo, self.ratio_hi)
        self.n_min = min(self.n_min, int(P.n))
        self.n_max = max(self.n_max, int(P.n))

    def _change(self, sim, flag) -> None:
        """Merges (in place), then splits, then one resize."""
        P = sim.particles
        before = _totals(P, self.cp)
        sim.nbrs.update(P["x"])  # valid pairs at the end-of-step positions (see module doc)
        nb = sim.nbrs
        alive = np.ones(P.n, dtype=np.bool_)
        cand = np.flatnonzero(flag == -1)
        n_merge = 0
        measured = self.measured_mass(sim)
        if cand.size:
            order = cand[np.lexsort((P["id"][cand], measured[cand]))]
            pairs = np.empty((cand.size, 2), dtype=np.int64)
            n_merge = pair_merges(order, flag, measured, P["x"], P["phase"], P["mobile"], P["id"],
                                  nb.offsets, nb.idx, self.length, self.periodic, self.r_max,
                                  self.m_cap, pairs)
            pairs = pairs[:n_merge]
        if n_merge:
            self._merge(sim, pairs)
            alive[pairs[:, 1]] = False
        splits = np.flatnonzero(flag == 1)
        new = None
        if splits.size:
            splits = splits[np.argsort(P["id"][splits], kind="stable")]
            disp = np.zeros((splits.size, sim.dim))
            place_splits(splits, alive, P["x"], measured, P["rho"], P["id"], sim.step, nb.offsets,
                         nb.idx, self.length, self.periodic, self.config.separation,
                         self.config.directions, self.r_max, disp)
            P["m"][splits] *= 0.5
            new = {name: P[name][splits].copy() for name in P.arrays if name != "id"}
            shift_rows(P["x"], splits, disp, -1.0, self.lo, self.length, self.periodic)
            shift_rows(new["x"], np.arange(splits.size), disp, 1.0, self.lo, self.length, self.periodic)
            if sim.scene.axisymmetric:  # a daughter across the axis is put back at |r|
                P["x"][splits, 0] = np.abs(P["x"][splits, 0])
                new["x"][:, 0] = np.abs(new["x"][:, 0])
        if n_merge or splits.size:
            sim.resize(alive, new)
            self.splits += int(splits.size)
            self.merges += int(n_merge)
            self._record(before, _totals(P, self.cp))

    def _merge(self, sim, pairs) -> None:
        P = sim.particles
        a, b = pairs[:, 0], pairs[:, 1]
        ma, mb = P["m"][a].copy(), P["m"][b].copy()
        va, vb = ma / P["rho"][a], mb / P["rho"][b]
        for name, arr in P.arrays.items():
            if name in _SPECIAL or arr.dtype.kind != "f":
                continue
            weighted_rows(arr.reshape(arr.shape[0], -1), pairs, ma, mb)
        if "p" in P:
            weighted_rows(P["p"].reshape(-1, 1), pairs, va, vb)
        dke = merge_core(pairs, P["m"], P["x"], P["u"], P["rho"], self.lo, self.length, self.periodic)
        cp = self.cp[P["phase"][a]] if self.cp is not None else np.zeros(a.size)
        if "T" in P:
            heat = cp > 0
            P["T"][a[heat]] += dke[heat] / (P["m"][a[heat]] * cp[heat])
            self.heat_unplaced += float(dke[~heat].sum())
        else:
            self.heat_unplaced += float(dke.sum())

    def _record(self, before, after) -> None:
        """Largest relative change of fluid mass, momentum (over sum m|u|) and energy."""
        m0, p0, s0, e0 = before
        m1, p1, s1, e1 = after
        self.worst["mass"] = max(self.worst["mass"], abs(m1 - m0) / m0)
        scale = max(s0, s1)
        if scale > 0:
            self.worst["momentum"] = max(self.worst["momentum"], float(np.linalg.norm(p1 - p0)) / scale)
        if e0 is not None and e0 != 0:
            self.worst["energy"] = max(self.worst["energy"], abs(e1 - e0) / abs(e0))

    def diagnostics(self, sim):
        cfg = self.config
        n0 = max(self.n0, 1)
        out = {}
        for key, count in (("splits", self.splits), ("merges", self.merges)):
            # informational: events per initial fluid particle; above 1 flags a split/merge cycle
            out[f"split_merge_{key}"] = {"value": float(count), "reference": float(self.n0),
                                         "error": count / n0, "tolerance": 1.0}
        for key, count in (("particles_min", self.n_min), ("particles_max", self.n_max)):
            n_start = self.n0 + int(np.sum(sim.particles["mobile"] == 0))
            out[f"split_merge_{key}"] = {"value": float(count), "reference": float(n_start),
                                         "error": abs(count - n_start) / max(n_start, 1), "tolerance": 1.0}
        for k, name in enumerate(sim.phases.names):
            if name not in sim.scene.fluid_phases or not np.isfinite(self.ratio_hi[k]):
                continue
            lo, hi = float(self.ratio_lo[k]), float(self.ratio_hi[k])
            out[f"mass_ratio_min_{name}"] = {"value": lo, "reference": cfg.gamma_min,
                                             "error": max(0.0, cfg.gamma_min - lo) / cfg.gamma_min,
                                             "tolerance": 0.0}
            out[f"mass_ratio_max_{name}"] = {"value": hi, "reference": cfg.gamma_max,
                                             "error": max(0.0, hi - cfg.gamma_max) / cfg.gamma_max,
                                             "tolerance": 0.0}
        for key, value in self.worst.items():
            out[f"split_merge_{key}_change"] = {"value": value, "reference": 0.0, "error": value,
                                                "tolerance": 1e-12}
        return out


@hookimpl
def sphkit_physics():
    return [SplitMerge]
