"""Momentum equation: pressure, Monaghan artificial viscosity, laminar viscosity, gravity.

    du_a/dt = g - sum_b m_b (P_ab + Pi_ab) grad_a W_ab
              + sum_b m_b (mu_a + mu_b) r_ab.grad_a W_ab / (rho_a rho_b (r_ab^2 + eta)) u_ab

P_ab is (p_a + p_b)/(rho_a rho_b) in the seed's form, p_a/rho_a^2 + p_b/rho_b^2 in
Monaghan's, and in the tensile-instability-control form (Sun et al. 2018) the seed's form
where p_a >= 0 and (p_b - p_a)/(rho_a rho_b) where p_a < 0. The viscous term is Morris et
al. (1997). Pi_ab = -alpha c_ab h u_ab.r_ab / (rho_ab (r^2 + eta)) on approach (Monaghan 1992).
Fixed particles present the velocity in the field `u_bc` (if a wall plugin provides it) to
the viscous term, so walls can be no-slip.

The multiphase form (Hu & Adams, JCP 213, 2006), the default where the scene has two fluid
phases, sums volumes instead of densities, so a density jump of 1000 is not smoothed:

    du_a/dt = g - (1/m_a) sum_b (V_a^2 + V_b^2) [ p~_ab F_ab r_ab - eta~_ab F_ab u_ab ] + Pi term
    p~_ab = (rho_b p_a + rho_a p_b)/(rho_a + rho_b),  eta~_ab = 2 mu_a mu_b/(mu_a + mu_b)

with V = m/rho and F = W'(r)/r. Next to a wall particle w the pair pressure is, by default
(`wall_pressure: own`), particle a's own pressure carried hydrostatically to the wall,
p~ = (p_a + p_w,a)/2 with p_w,a = p_a + rho_a g.(x_w - x_a), never below zero (a wall does not
pull on fluid under tension). Clamping at the background pressure instead, as the walls plugin
does for the Adami pressure, biased the sessile drops toward larger angles (90 deg read 95.0
instead of 92.3: the wall pushes low-pressure gas away but never pulls). With `extrapolated` it is
(p_a + p_w)/2 with the wall's Adami pressure. The Adami pressure is a Shepard average over the
fluid around the wall particle, so at a contact line it mixes the liquid's Laplace pressure
with the gas's; its variation along the wall then pushes the liquid's bottom row outward
(measured: the foot of a sessile drop creeps along a free-slip wall). The own pressure has no
such variation. Single-phase forms always use the Adami pressure.
"""
from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit, prange
from pydantic import Field as F

from sphkit.api import Field, PhaseProperty, Physics, PluginConfig, hookimpl

FORMS = {"seed": 0, "monaghan": 1, "tic": 2, "hu_adams": 3}


class MomentumConfig(PluginConfig):
    pressure_form: Literal["auto", "seed", "monaghan", "tic", "hu_adams"] = F(
        "auto", description="pressure and viscous terms: seed (p_a+p_b)/(rho_a rho_b), monaghan, tic, "
                            "or hu_adams (multiphase volume form); auto: hu_adams with two fluid phases, else seed")
    alpha: float = F(0.0, ge=0.0, le=2.0, description="Monaghan artificial viscosity alpha")
    eta: float = F(0.01, gt=0.0, le=0.1, description="regulariser eta / h^2")
    interface_repulsion: float = F(0.0, ge=0.0, le=10.0,
                                   description="hu_adams form: extra pressure eps * p_background between "
                                               "particles of different phases (keeps the phases from mixing)")
    wall_pressure: Literal["own", "extrapolated"] = F(
        "own", description="hu_adams form next to walls: own, the particle's pressure carried hydrostatically "
                           "to the wall particle; extrapolated, the wall's Adami pressure (mixes the phases at a contact line)")


@njit(parallel=True, cache=True)
def momentum_rates(offsets, idx, rij, r, f, u, u_visc, m, rho, p, phase, mobile, mu, c, g,
                   form, alpha, h, eta2, p_int, wall_own, du):
    n, dim = u.shape
    for a in prange(n):
        if not mobile[a]:
            continue
        ka = phase[a]
        ax = 0.0
        ay = 0.0
        az = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            fk = f[k]
            if fk == 0.0:
                continue
            b = idx[k]
            kb = phase[b]
            rr = rho[a] * rho[b]
            if form == 1:
                pab = p[a] / (rho[a] * rho[a]) + p[b] / (rho[b] * rho[b])
            elif form == 2 and p[a] < 0.0:
                pab = (p[b] - p[a]) / rr
            else:
                pab = (p[a] + p[b]) / rr
            r2 = r[k] * r[k]
            va = 0.0  # assigned on every path: numba's parfor miscompiles it otherwise
            vb = 0.0
            gr = 0.0
            if form == 3:  # Hu & Adams: inter-particle pressure and viscosity, volume weights
                va = m[a] / rho[a]
                vb = m[b] / rho[b]
                if mobile[b]:
                    pab = (rho[b] * p[a] + rho[a] * p[b]) / (rho[a] + rho[b])
                    if kb != ka:
                        pab += p_int
                elif wall_own:  # p_w = p_a + rho_a g.(x_w - x_a), x_w - x_a = -r_ab
                    gr += g[0] * rij[k, 0]
                    if dim > 1:
                        gr += g[1] * rij[k, 1]
                    if dim > 2:
                        gr += g[2] * rij[k, 2]
                    pab = max(p[a] - 0.5 * rho[a] * gr, 0.0)
                else:
                    pab = 0.5 * (p[a] + p[b])
                pab *= (va * va + vb * vb) / (m[a] * m[b])  # so that fp = -m_b * pab * F below
            rx = rij[k, 0]
            ry = rij[k, 1] if dim > 1 else 0.0
            rz = rij[k, 2] if dim > 2 else 0.0
            vx = u[a, 0] - u[b, 0]
            vy = u[a, 1] - u[b, 1] if dim > 1 else 0.0
            vz = u[a, 2] - u[b, 2] if dim > 2 else 0.0
            udotr = vx * rx + vy * ry + vz * rz
            pi_ab = 0.0
            if alpha > 0.0 and udotr < 0.0:
                mu_ab = h * udotr / (r2 + eta2)
                pi_ab = -alpha * 0.5 * (c[ka] + c[kb]) * mu_ab / (0.5 * (rho[a] + rho[b]))
            if form == 3:
                mab = mu[ka] + mu[kb]
                eta_ab = 2.0 * mu[ka] * mu[kb] / mab if mab > 0.0 else 0.0
                visc = (va * va + vb * vb) / m[a] * eta_ab * fk
            else:
                visc = m[b] * (mu[ka] + mu[kb]) * fk * r2 / (rr * (r2 + eta2))
            fp = -m[b] * (pab + pi_ab) * fk
            ax += fp * rx + visc * (u[a, 0] - u_visc[b, 0])
            if dim > 1:
                ay += fp * ry + visc * (u[a, 1] - u_visc[b, 1])
            if dim > 2:
                az += fp * rz + visc * (u[a, 2] - u_visc[b, 2])
        du[a, 0] += g[0] + ax
        if dim > 1:
            du[a, 1] += g[1] + ay
        if dim > 2:
            du[a, 2] += g[2] + az


@njit(parallel=True, cache=True)
def max_norm(v, mobile):
    n, dim = v.shape
    m2 = 0.0
    for i in prange(n):
        s = 0.0
        for d in range(dim):
            s += v[i, d] * v[i, d]
        m2 = max(m2, s if mobile[i] else 0.0)
    return np.sqrt(m2)


class Momentum(Physics):
    name = "momentum"
    stage = "forces"
    summary = "pressure gradient, artificial and laminar viscosity, gravity"
    Config = MomentumConfig
    phase_properties = {"mu": PhaseProperty(0.0, "dynamic viscosity mu [Pa s]", ge=0.0)}

    @classmethod
    def needed(cls, scene, config):
        if scene.n_fluid:
            return True, "the scene has fluid that moves"
        return False, "no fluid in the scene"

    def fields(self, scene):
        return [Field("u", components="dim", integrated=True, doc="velocity [m/s]"),
                Field("p", doc="pressure [Pa]")]

    def _nu_max(self, phases) -> float:
        return max((props.get("mu") or 0.0) / props["rho0"] for props in phases.values())

    def dt_estimate(self, scene):
        nu = self._nu_max(scene.phases)
        return 0.125 * scene.h ** 2 / nu if nu > 0 else None

    def setup(self, sim):
        self.mu = np.nan_to_num(sim.phases["mu"])
        self.nu_max = self._nu_max(sim.scene.phases)
        self.form = FORMS[self.resolved_form(sim.scene)]
        p_r = sim.phases["p_r"] if "p_r" in sim.phases else np.zeros(1)
        self.p_interface = self.config.interface_repulsion * float(np.max(np.abs(p_r)))

    def resolved_form(self, scene) -> str:
        form = self.config.pressure_form
        if form == "auto":
            form = "hu_adams" if len(scene.fluid_phases) > 1 else "seed"
        return form

    def plan_notes(self, scene):
        form = self.resolved_form(scene)
        note = f"pressure/viscous form: {form}"
        if form == "hu_adams" and scene.n_wall:
            note += f"; wall pressure: {self.config.wall_pressure}"
        return [note]

    def rates(self, sim):
        P, nb = sim.particles, sim.nbrs
        u_visc = P["u_bc"] if "u_bc" in P else P["u"]
        c = sim.phases["c"] if "c" in sim.phases else np.zeros(len(sim.phases.names))
        momentum_rates(nb.offsets, nb.idx, nb.rij, nb.r, nb.f, P["u"], u_visc, P["m"],
                       P["rho"], P["p"], P["phase"], P["mobile"], self.mu, c, sim.gravity,
                       self.form, self.config.alpha, sim.h, self.config.eta * sim.h ** 2,
                       self.p_interface, self.config.wall_pressure == "own", P.rate("u"))

    def dt_limit(self, sim):
        P = sim.particles
        limits = []
        if self.nu_max > 0:
            limits.append(0.125 * sim.h ** 2 / self.nu_max)
        a_max = max_norm(P.rate("u"), P["mobile"])
        if a_max > 0:
            limits.append(0.25 * np.sqrt(sim.h / a_max))
        return min(limits) if limits else None


@hookimpl
def sphkit_physics():
    return [Momentum]
