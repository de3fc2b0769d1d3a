"""Vaporization at a liquid-gas interface (the seed's mass-transfer pair term, PHYSICS.md §2):

    dm_g/dt = sum_l 2 m_g m_l D_g r_gl.grad_g W_gl / (rho_l (r_gl^2 + eta) (1 - Y_g)) (Y_g - Y_l)
    dm_l/dt = - (the same pair value, summed over the gas neighbours g of l)
    drho_g/dt += rho_g (dm_g/dt) / m_g          (the seed's mdot''' in the gas's continuity)
    dT_l/dt  += h_v(T_l) (dm_l/dt) / (m_l C_p,l) (the latent-heat sink)

Liquid particles carry the saturated vapour mass fraction Y_l = Y_s(T_l) from the liquid's
saturation table (any material backend, or the seed's Clausius-Clapeyron law), looked up in the
generated loop; the species plugin then diffuses vapour from them into the gas (a Dirichlet
value at the interface). The pair value is computed once per (gas, liquid) pair with the same
operands whichever particle gathers it, so liquid + gas mass is conserved to round-off. A gas
particle gains density (mass into a fixed volume: the Stefan flow starts from its pressure),
and a liquid particle loses density the same way (`liquid_loss: density`): it keeps its volume,
its pressure falls and its neighbours close in, so the arrangement recedes with the mass. The
seed's form, the liquid keeping its density and shrinking in place (`volume`), lets the liquid's
volumes fall behind its arrangement and the shrunken surface particles be pushed out: the static
drop (6 per r_0) left its law by 3 % at 3.6 ms with liquid m/m_r down to 0.035, against 9.3 ms
and m/m_r >= 0.40 with `density` (docs/evaporation_static_drop.md, section 4). The vapour needs no extra
term: dY_g/dt = (diffusive flux)/m_g is exactly what vapour arriving at rate dm_g/dt with
(1 - Y_g) of it new mass does to Y_g. The vapour arrives at the liquid's velocity
(`vapour_momentum`): du_g/dt += sum_l (dm_gl/dt)(u_l - u_g)/m_g, the transfer's momentum
balance, which gives the vapour's recoil on the liquid (without it the static drop drifts
off-centre twice as far or more: docs/evaporation_static_drop.md, section 5).

dt limit: no particle may lose more than `mass_cfl` of its mass in a step (so no mass goes
negative, whatever the physical time step).

Axisymmetric runs: the pair value is computed from the planar masses the pair terms read, and
a ring pair exchanges it times 2 pi (|r_a| + |r_b|)/2, the circumference at the pair's mean
radius: the same number whichever particle gathers it (a pair with a mirror particle and the
mirror pair at its original give it too), so the ring masses' liquid + gas total is conserved
to round-off; the density and latent-heat rates divide by the particle's own ring mass.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from typing import Literal

from pydantic import Field as F

from sphkit.api import Field, PairTerm, PhaseProperty, Physics, PluginConfig, hookimpl
from sphkit.operators import component
from sphkit.materials import (P_ATM, SaturationTable, clausius_clapeyron, interpolate, saturation_grid,
                              table_from, vapour_mass_fraction)

#: roles of a phase in the pair term (per-phase array `role`)
INERT, LIQUID, GAS = 0, 1, 2


class PhaseChangeConfig(PluginConfig):
    latent_heat: bool = F(True, description="the latent-heat sink cools the liquid (false: the liquid "
                                            "keeps its temperature: isothermal evaporation, as the "
                                            "Stefan and static-drop references assume)")
    saturation: str = F("auto", pattern="^(auto|backend|clausius_clapeyron)$",
                        description="Y_s(T) from the material backend's saturation table (backend), the "
                                    "seed's Clausius-Clapeyron law from h_v, M, T_B (clausius_clapeyron), "
                                    "or auto: the backend's where the case has materials:, else the law")
    p_ambient: float | None = F(None, gt=0.0, description="ambient pressure p_ag of X_s = p_s / p_ag [Pa]; "
                                                          "default materials.p_ref or 101325")
    interface_value: Literal["mirrored", "held"] = F(
        "mirrored", description="the Y liquid particles present to the gas: held, Y_s on their centres (the "
                                "interface then sits dx/2 too deep); mirrored, 2 Y_s - (gas-side average), "
                                "which puts Y_s on the interface (the heat plugin's wall rule)")
    y_cap: float = F(0.999, gt=0.5, lt=1.0, description="Y_g is capped here in the 1/(1 - Y_g) "
                                                        "factor (Y_s -> 1 at the boiling point)")
    mass_cfl: float = F(0.1, gt=0.0, le=0.5, description="largest fraction of its mass a particle "
                                                         "may lose in one step")
    eta: float = F(0.01, gt=0.0, le=0.1, description="regulariser eta / h^2")
    vapour_momentum: bool = F(
        True, description="the vapour a gas particle gains arrives with the liquid's velocity: du_g/dt = "
                          "sum_l (dm_gl/dt) (u_l - u_g) / m_g, so the transfer conserves momentum and the vapour "
                          "recoils on the liquid (false: a gas particle keeps its velocity as it gains mass, the "
                          "momentum dm u_g comes from nowhere, and the static drop drifts off-centre twice as "
                          "far or more)")
    liquid_loss: Literal["volume", "density"] = F(
        "density", description="what an evaporating liquid particle loses with its mass: volume (it keeps its "
                              "density and shrinks), or density (drho_l/dt = rho_l (dm_l/dt) / m_l, the mirror of "
                              "the gas's term: it keeps its volume, its pressure falls and its neighbours close in)")


def evaporation_roles(scene) -> tuple[str | None, list[str], str]:
    """(evaporating liquid, gases that carry its vapour, reason) from the scene's phases.

    A liquid evaporates when it has h_v, T_B and M and meets a fluid phase with a vapour
    diffusivity D_vapour and a molar mass; the saturation needs a temperature, so some body
    must set one (an isothermal scene without temperatures stays without evaporation)."""
    ph = scene.phases
    fluid = scene.fluid_phases
    liquids = [p for p in fluid if all((ph[p].get(k) or 0.0) > 0 for k in ("h_v", "T_B", "M"))
               and not (ph[p].get("D_vapour") or 0.0) > 0]
    gases = [p for p in fluid if (ph[p].get("D_vapour") or 0.0) > 0]
    if not liquids or not gases:
        what = "no fluid phase with h_v, T_B and M" if not liquids else "no fluid phase with D_vapour"
        return None, [], f"nothing evaporates ({what})"
    T = scene.values("T")
    if T is None or np.all(np.isnan(T)):
        return None, [], (f"{liquids[0]} meets {', '.join(gases)}, but no body sets a temperature "
                          "(the saturation needs one): no evaporation")
    return liquids[0], gases, f"{liquids[0]} evaporates into {', '.join(gases)}"


@njit(inline="always")
def saturated_liquid(a, phase, T, Y_s, role, T0, inv_dT, p_sat, h_vap, p_amb, M_v, M_g):
    """Liquid particles: the saturated vapour mass fraction at their temperature."""
    if role[phase[a]] == 1:
        p, _ = interpolate(T0, inv_dT, p_sat, h_vap, T[a])
        Y_s[a] = vapour_mass_fraction(p, p_amb, M_v, M_g)


@njit(inline="always")
def gas_side_average(a, b, w, phase, Y, role):
    if role[phase[a]] == 1 and role[phase[b]] == 2:
        return w, w * Y[b]
    return 0.0, 0.0


@njit(inline="always")
def interface_value(a, acc, phase, Y, Y_s, role, mirrored):
    """The Y a liquid particle presents to the gas: Y_s, or mirrored 2 Y_s - (gas-side Shepard
    average), which puts Y_s on the interface rather than on the liquid particles' centres."""
    if role[phase[a]] == 1:
        if mirrored and acc[0] > 0.0:
            Y[a] = min(max(2.0 * Y_s[a] - acc[1] / acc[0], 0.0), 1.0)
        else:
            Y[a] = Y_s[a]


@njit(inline="always")
def transfer_rate(g, l, r, f, m, rho, Y, D, y_cap, eta2):
    """The seed's pair value dm_g/dt of gas particle g from liquid particle l (> 0: evaporation)."""
    r2 = r * r
    yg = min(Y[g], y_cap)
    return 2.0 * m[g] * m[l] * D * f * r2 / (rho[l] * (r2 + eta2) * (1.0 - yg)) * (Y[g] - Y[l])


@njit(inline="always")
def signed_transfer(a, b, r, f, m, rho, phase, Y, role, D_v, y_cap, eta2):
    """(dm_a/dt of the pair, whether a is the liquid): the seed's pair value, gained by the gas
    particle and lost by the liquid one; 0 unless a and b are a gas and its evaporating liquid."""
    ra, rb = role[phase[a]], role[phase[b]]
    if ra == 2 and rb == 1:
        return transfer_rate(a, b, r, f, m, rho, Y, D_v[phase[a]], y_cap, eta2), False
    if ra == 1 and rb == 2:
        return -transfer_rate(b, a, r, f, m, rho, Y, D_v[phase[b]], y_cap, eta2), True
    return 0.0, False


@njit(inline="always")
def vaporization(a, b, r, f, m, rho, phase, Y, role, D_v, y_cap, eta2, liquid_density):
    """(dm/dt, drho/dt): the gas gains density with its mass, the liquid loses it only with
    liquid_density (else it keeps its density and shrinks)."""
    dm, liquid = signed_transfer(a, b, r, f, m, rho, phase, Y, role, D_v, y_cap, eta2)
    return dm, rho[a] * dm / m[a] if liquid_density or not liquid else 0.0


@njit(inline="always")
def vaporization_latent(a, b, r, f, m, rho, phase, Y, T, cp, role, D_v, y_cap, eta2,
                        T0, inv_dT, p_sat, h_vap, liquid_density):
    """As vaporization, and the liquid's latent-heat sink h_v(T) (dm/dt) / (m C_p)."""
    dm, drho = vaporization(a, b, r, f, m, rho, phase, Y, role, D_v, y_cap, eta2, liquid_density)
    if role[phase[a]] == 1 and dm != 0.0:
        _, hv = interpolate(T0, inv_dT, p_sat, h_vap, T[a])
        return dm, drho, hv * dm / (m[a] * cp[phase[a]])
    return dm, drho, 0.0


@njit(inline="always")
def vapour_momentum(a, b, r, f, dim, m, rho, u, phase, Y, role, D_v, y_cap, eta2):
    """A gas particle's share of sum_l (dm_gl/dt) (u_l - u_g) / m_g: the vapour it gains from
    liquid particle b arrives at b's velocity (m_g u_g + m_l u_l is then unchanged by the pair)."""
    dm, liquid = signed_transfer(a, b, r, f, m, rho, phase, Y, role, D_v, y_cap, eta2)
    if liquid or dm == 0.0:
        return 0.0, 0.0, 0.0
    k = dm / m[a]
    return (k * (u[b, 0] - u[a, 0]), k * (component(u, b, 1, dim) - component(u, a, 1, dim)),
            k * (component(u, b, 2, dim) - component(u, a, 2, dim)))


@njit(inline="always")
def vapour_momentum_ring(a, b, r, f, dim, m, rho, u, x, phase, Y, role, D_v, y_cap, eta2):
    """vapour_momentum of ring particles (the planar rate per planar mass times r_mean / r_a)."""
    ux, uy, uz = vapour_momentum(a, b, r, f, dim, m, rho, u, phase, Y, role, D_v, y_cap, eta2)
    share = ring_share(a, b, x)[1]
    return ux * share, uy * share, uz * share


@njit(inline="always")
def ring_share(a, b, x):
    """(2 pi r_mean of the pair, r_mean / r_a): a planar pair rate in ring units, and the
    factor that turns a planar rate per planar mass of a into the ring one."""
    ra, rb = abs(x[a, 0]), abs(x[b, 0])
    return np.pi * (ra + rb), 0.5 * (ra + rb) / ra


@njit(inline="always")
def vaporization_ring(a, b, r, f, m, rho, phase, Y, x, role, D_v, y_cap, eta2, liquid_density):
    dm, drho = vaporization(a, b, r, f, m, rho, phase, Y, role, D_v, y_cap, eta2, liquid_density)
    circumference, share = ring_share(a, b, x)
    return dm * circumference, drho * share


@njit(inline="always")
def vaporization_latent_ring(a, b, r, f, m, rho, phase, Y, T, x, cp, role, D_v, y_cap, eta2,
                             T0, inv_dT, p_sat, h_vap, liquid_density):
    dm, drho, dT = vaporization_latent(a, b, r, f, m, rho, phase, Y, T, cp, role, D_v, y_cap, eta2,
                                       T0, inv_dT, p_sat, h_vap, liquid_density)
    circumference, share = ring_share(a, b, x)
    return dm * circumference, drho * share, dT * share


class PhaseChange(Physics):
    name = "phase_change"
    stage = "phase_change"
    axisymmetric = True
    summary = "vaporization: mass from liquid to gas at Y_s(T), latent heat; the seed's pair term"
    Config = PhaseChangeConfig
    phase_properties = {
        "h_v": PhaseProperty(None, "latent heat of vaporization h_v [J/kg] (evaporating liquid)", ge=0.0),
        "T_B": PhaseProperty(None, "boiling point at the ambient pressure T_B [K] (evaporating liquid)", ge=0.0),
        "M": PhaseProperty(None, "molar mass M [kg/mol] (evaporating liquid and the gas)", ge=0.0),
        "cp": PhaseProperty(None, "specific heat capacity C_p [J/(kg K)]", ge=0.0),
    }

    @classmethod
    def needed(cls, scene, config):
        liquid, _, why = evaporation_roles(scene)
        return liquid is not None, why

    def fields(self, scene):
        return [Field("m", integrated=True, doc="mass [kg] (changes by vaporization)"),
                Field("Y", integrated=True, doc="vapour mass fraction [-]"),
                Field("Y_s", doc="saturated vapour mass fraction at the particle's temperature (liquid) [-]"),
                Field("T", integrated=self.config.latent_heat, doc="temperature [K]")]

    def saturation_table(self, case, scene, liquid: str) -> SaturationTable:
        """The liquid's p_sat(T), h_v(T): its material backend's, or the seed's law."""
        mats = getattr(case, "resolved_materials", {}) or {}
        mode = self.config.saturation
        mat = mats.get(liquid)
        if mode in ("auto", "backend") and mat is not None and mat.saturation is not None:
            return mat.saturation
        if mode == "backend":
            raise ValueError(f"physics.phase_change.saturation: backend, but phase {liquid!r} has no "
                             "saturation table from a material backend (give it under materials:)")
        props = scene.phases[liquid]
        lo, hi = (case.materials.saturation_range if case.materials is not None else (200.0, props["T_B"] + 100.0))
        T = saturation_grid(lo, hi)
        p_amb = self.ambient_pressure(case)
        return table_from(T, clausius_clapeyron(T, props["h_v"], props["M"], props["T_B"], p_amb),
                          np.full_like(T, props["h_v"]),
                          f"Clausius-Clapeyron, h_v = {props['h_v']:g} J/kg at T_B = {props['T_B']:g} K")

    def ambient_pressure(self, case) -> float:
        if self.config.p_ambient is not None:
            return self.config.p_ambient
        return case.materials.p_ref if getattr(case, "materials", None) is not None else P_ATM

    def plan_notes(self, scene):
        liquid, gases, why = evaporation_roles(scene)
        if liquid is None:
            return []
        heat = "with the latent-heat sink" if self.config.latent_heat else "isothermal (no latent heat)"
        return [f"phase change: {why}, {heat}; saturation {self.config.saturation}"]

    def setup(self, sim):
        scene = sim.scene
        liquid, gases, why = evaporation_roles(scene)
        if liquid is None:
            raise ValueError(f"physics.phase_change: enabled, but {why}")
        names = sim.phases.names
        role = np.zeros(len(names), np.int64)
        role[names.index(liquid)] = LIQUID
        for g in gases:
            role[names.index(g)] = GAS
        self.role, self.liquid, self.gases = role, names.index(liquid), [names.index(g) for g in gases]
        Ms = [scene.phases[g].get("M") for g in gases]
        if any(M is None for M in Ms) or len(set(Ms)) > 1:
            raise ValueError(f"phases.{gases[0]}.M: the gas's molar mass is needed for Y_s (one value "
                             "for every gas phase); set it or give the gas under materials:")
        self.M_v, self.M_g = float(scene.phases[liquid]["M"]), float(Ms[0])
        self.table = self.saturation_table(sim.case, scene, liquid)
        self.p_amb = self.ambient_pressure(sim.case)
        self.D_v = np.nan_to_num(sim.phases["D_vapour"]) if "D_vapour" in sim.phases else np.zeros(len(names))
        P = sim.particles
        T = P["T"][self._liquid(P)]
        if T.size and (np.isnan(T).any() or T.min() < self.table.T0 or T.max() > self.table.T_max):
            raise ValueError(f"phase_change: liquid temperatures {np.nanmin(T):.1f}..{np.nanmax(T):.1f} K "
                             f"are outside the saturation table {self.table.T0:g}..{self.table.T_max:g} K "
                             "(give the liquid body a temperature; widen materials.saturation_range)")
        if self.config.latent_heat and ("cp" not in sim.phases or np.isnan(sim.phases["cp"][self.liquid])):
            raise ValueError(f"phases.{liquid}.cp is needed for the latent-heat sink; set it, or "
                             "physics.phase_change.latent_heat: false")
        self.cp = np.nan_to_num(sim.phases["cp"], nan=1.0) if "cp" in sim.phases else np.ones(len(names))
        self.liquid_mass0 = float(P["m"][self._liquid(P)].sum())
        self.vapour0 = self.vapour_mass(sim)
        self.max_mass_error = 0.0

    def _liquid(self, P) -> np.ndarray:
        return (P["phase"] == self.liquid) & (P["mobile"] == 1)

    def vapour_mass(self, sim) -> float:
        """Vapour in the gas, sum m Y over the gas particles [kg (per m^(3-dim))]."""
        P = sim.particles
        gas = np.isin(P["phase"], self.gases) & (P["mobile"] == 1)
        return float(np.sum(P["m"][gas] * P["Y"][gas]))

    def pair_terms(self, scene):
        set_ys = PairTerm("saturated_liquid", "fluid", finish=saturated_liquid, writes=("Y_s",), hook="prepare",
                          args=("role", "T0", "inv_dT", "p_sat", "h_vap", "p_amb", "M_v", "M_g"))
        set_y = PairTerm("interface_value", "other-phase", pair=gas_side_average, sums=2, finish=interface_value,
                         writes=("Y",), hook="prepare", args=("role", "mirrored"))
        ring = scene.axisymmetric
        if self.config.latent_heat:
            transfer = PairTerm("vaporization", "other-phase",
                                pair=vaporization_latent_ring if ring else vaporization_latent,
                                into=("rate:m", "rate:rho", "rate:T"),
                                args=("role", "D_v", "y_cap", "eta2", "T0", "inv_dT", "p_sat", "h_vap",
                                      "liquid_density"))
        else:
            transfer = PairTerm("vaporization", "other-phase", pair=vaporization_ring if ring else vaporization,
                                into=("rate:m", "rate:rho"), args=("role", "D_v", "y_cap", "eta2", "liquid_density"))
        terms = [set_ys, set_y, transfer]
        if self.config.vapour_momentum:
            terms.append(PairTerm("vapour_momentum", "other-phase",
                                  pair=vapour_momentum_ring if ring else vapour_momentum,
                                  into=("rate:u",), args=("role", "D_v", "y_cap", "eta2")))
        return terms

    def pair_args(self, sim):
        t = self.table
        return {"role": self.role, "T0": t.T0, "inv_dT": t.inv_dT, "p_sat": t.p_sat, "h_vap": t.h_v,
                "p_amb": self.p_amb, "M_v": self.M_v, "M_g": self.M_g, "D_v": self.D_v,
                "y_cap": self.config.y_cap, "liquid_density": self.config.liquid_loss == "density",
                "mirrored": self.config.interface_value == "mirrored", "eta2": self.config.eta * sim.h ** 2, "cp": self.cp}

    def rates(self, sim):
        P = sim.particles
        liquid = self._liquid(P)
        if np.isnan(P["Y_s"][liquid]).any():
            T = P["T"][liquid]
            raise FloatingPointError(f"phase_change: a liquid temperature ({T.min():.1f}..{T.max():.1f} K) left "
                                     f"the saturation table {self.table.T0:g}..{self.table.T_max:g} K; "
                                     "widen materials.saturation_range")

    def dt_limit(self, sim):
        P = sim.particles
        dm = P.rate("m")
        losing = dm < 0.0
        if not losing.any():
            return None
        return self.config.mass_cfl * float(np.min(P["m"][losing] / -dm[losing]))

    def after_step(self, sim):
        """The transfer's own balance: what the liquid loses, the gas gains (sum of dm/dt over
        all particles against the transfer rate); splits, merges and outflow are not its part."""
        dm = sim.particles.rate("m")
        moved = 0.5 * float(np.abs(dm).sum())
        if moved > 0:
            self.max_mass_error = max(self.max_mass_error, abs(float(dm.sum())) / moved)

    def diagnostics(self, sim):
        P = sim.particles
        liquid_mass = float(P["m"][self._liquid(P)].sum())
        evaporated = self.liquid_mass0 - liquid_mass
        vapour_gain = self.vapour_mass(sim) - self.vapour0
        scale = max(abs(evaporated), 1e-300)
        return {
            "mass_conservation": {"value": self.max_mass_error, "reference": 0.0,
                                  "error": self.max_mass_error, "tolerance": 1e-12},
            "evaporated_fraction": {"value": evaporated / self.liquid_mass0, "reference": None,
                                    "error": None, "tolerance": None},
            "vapour_balance": {"value": vapour_gain / scale, "reference": 1.0,
                               "error": abs(vapour_gain - evaporated) / scale, "tolerance": None},
        }


@hookimpl
def sphkit_physics():
    return [PhaseChange]
