"""A vapour film between a liquid and a wall above the liquid's Leidenfrost temperature.

At a wall hotter than T_L a liquid never touches it: a vapour layer of a few micrometres,
thinner than a particle spacing, carries it (the seed's 250 C wall; the seed's group added a
film-boiling model later, SAE 2019-01-0291). Particles cannot resolve that layer, so this is a
sub-grid model of it for a flat wall below the liquid (normal +y at `wall_y`), in 2D planar:

    film thickness under a liquid particle a   delta_a = y_a - y_w - dx/2   (carried when < dx)
    heat conducted across the film             q_a = k_v (T_w - T_B) / delta_a
    vapour it makes at the liquid's underside  m''_a = q_a / h_v
    lubrication pressure of a footprint        p_a = 6 mu_v m''_a (L^2 - (x_a - x_c)^2) / (rho_v delta_a^3)

The last is the pressure that drives the vapour made under a footprint (centre x_c, half-width
L: the carried particles, split where they are more than 2 dx apart) out to its edges as a
Poiseuille flow in a layer of thickness delta (planar squeeze film). Each carried particle
feels p_a dx / m_a away from the wall (its share of the footprint), may give the vapour it
makes, m''_a dx per unit depth, to its gas neighbours (below), and loses the
wall's direct conduction: the heat that crosses the film is spent on that vapour, so the
liquid's underside stays at its saturation temperature instead of being heated as if it wet
the wall. `sim.shared["film_heat_flow"]` is the model's change to the walls' heat flow [W per
unit depth]: what crosses the films, sum_a q_a dx, less the conduction taken back (so the heat
plugin's `wall_heat_flow` plus it is what the hot wall gives); `film_thinnest` is the thinnest
film now [m]. Below a film of `delta_min` dx the film is counted as collapsed (the liquid touches:
`film_collapsed`), and the pressure is that of delta_min.

The film's vapour is handed to the gas only with `vapour_to_gas: true`: handed to the gas
particles around the footprint (kernel weights), it unsettled the 1 m/s impact on the 250 C
wall at 16 per D within 1 us of touchdown (a gas particle under the drop doubles its mass in
0.8 us; gas at up to 140 m/s, liquid density +-26 %; without it: 13 m/s and +-5 %). By
default the liquid keeps that mass and `film_vapour_mass` reports it (a fraction of the drop
in `film_vapour_fraction`): the mass the film would have evaporated, left out of the scene.

For orientation, iso-octane at 5 m/s on a 250 C wall (rho U^2 = 17 kPa, L = D/2): delta =
1.6 um, half of the spacing at 16 particles per diameter. Vapour properties: k_v and mu_v in
the config (hydrocarbon vapour near 450 K), rho_v from the ideal gas law with the liquid's
molar mass at the film temperature (T_w + T_B)/2.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field as F

from sphkit.api import Field, PairTerm, Physics, PluginConfig, hookimpl
from sphkit.materials import P_ATM

from .heat import wall_conduction
from .phase_change import evaporation_roles

R_GAS = 8.314462618


class FilmBoilingConfig(PluginConfig):
    T_leidenfrost: float = F(gt=0.0, description="the liquid's Leidenfrost temperature [K]: walls above it "
                                                 "carry a vapour film (the case states its value and source)")
    wall_y: float = F(0.0, description="height of the wall surface [m] (a flat wall below the liquid)")
    k_vapour: float = F(0.03, gt=0.0, description="thermal conductivity of the vapour in the film [W/m/K]")
    mu_vapour: float = F(1.0e-5, gt=0.0, description="viscosity of the vapour in the film [Pa s]")
    delta_min: float = F(0.02, gt=0.0, lt=0.5, description="thinnest film [dx]; below it the film counts "
                                                           "as collapsed and the pressure is held")
    vapour_to_gas: bool = F(False, description="give the film's vapour to the gas around the carried particles; "
                                               "false (measured: unstable, see the module docstring): the "
                                               "liquid keeps that mass and film_vapour_mass reports it")
    cfl: float = F(0.2, gt=0.0, le=0.5, description="dt <= cfl sqrt(m delta / (4 F)) over the carried particles")
    void_support: bool = F(True, description="the space the particles leave empty between the liquid and the wall "
                                             "is vapour: the liquid there is not pulled into it by its own "
                                             "pressure (false: the bare particle sum, measured to hold the drop "
                                             "down; docs/impact.md)")


@njit(cache=True)
def carried_particles(x, phase, mobile, liquid, y_w, dx):
    """Indices of the liquid particles less than dx above the film (delta < dx), by x."""
    n = x.shape[0]
    sel = np.zeros(n, np.bool_)
    for a in range(n):
        if mobile[a] == 1 and phase[a] == liquid and x[a, 1] - y_w - 0.5 * dx < dx:
            sel[a] = True
    out = np.flatnonzero(sel)
    return out[np.argsort(x[out, 0], kind="mergesort")]


@njit(cache=True)
def film_forces(idx, x, m, T_wall_w, T_B, h_v, k_v, mu_v, rho_v, y_w, dx, delta_min, dudt, mdot):
    """Pressure force and vapour rate (mdot[j] for the j-th of idx) of each carried particle
    (idx by x); returns (collapsed count, smallest film [m], largest force/mass ratio for the
    dt limit)."""
    n = idx.size
    collapsed = 0
    thinnest = 1e300
    stiff = 0.0
    start = 0
    while start < n:
        end = start + 1
        while end < n and x[idx[end], 0] - x[idx[end - 1], 0] <= 2.0 * dx:
            end += 1
        lo, hi = x[idx[start], 0], x[idx[end - 1], 0]
        xc, L = 0.5 * (lo + hi), 0.5 * (hi - lo + dx)
        for j in range(start, end):
            a = idx[j]
            d = x[a, 1] - y_w - 0.5 * dx
            if d < delta_min * dx:
                collapsed += 1
                d = delta_min * dx
            thinnest = min(thinnest, d)
            flux = k_v * (T_wall_w - T_B) / (h_v * d)  # m'' [kg/m^2/s]
            s = x[a, 0] - xc
            p = 6.0 * mu_v * flux * max(L * L - s * s, 0.0) / (rho_v * d * d * d)
            force = p * dx  # per unit depth
            dudt[a, 1] += force / m[a]
            mdot[j] = flux * dx
            stiff = max(stiff, 4.0 * force / (m[a] * d))
        start = end
    return collapsed, thinnest, stiff


@njit(cache=True)
def support_void(x, m, rho, p, phase, mobile, liquid, rho0, V_wall, rho_wall, offsets, nb, rij, f, y_w, reach,
                 dudt, tension_control=False):
    """Liquid particles within `reach` of the wall: cancel the wall-normal part of the pull of
    their own pressure into the empty space below them, so that space acts as vapour at their
    pressure. The Hu & Adams force of a uniform pressure p_a on a is -(p_a/m_a) G_a with
    G_a = sum_b (V_a^2 + V_b^2) grad_a W_ab (walls with the volume the momentum plugin gives
    them); G_a = 0 in a full kernel, and points away from a void. Exact for the hu_adams form
    (the test holds it against that form's pair functions), not for volume_product. With the
    momentum plugin's tension control a particle below zero pressure feels no uniform part, so
    it gets no support. Returns the total force [N/m]."""
    total = 0.0
    for a in range(x.shape[0]):
        if mobile[a] != 1 or phase[a] != liquid or x[a, 1] - y_w >= reach:
            continue
        if tension_control and p[a] < 0.0:
            continue
        va = m[a] / rho[a]
        g = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            b = nb[k]
            if mobile[b]:
                vb = m[b] / rho[b]
            else:
                vb = rho0[liquid] * V_wall[b] / rho_wall[b, liquid]
            g += (va * va + vb * vb) * f[k] * rij[k, 1]
        if g > 0.0:
            dudt[a, 1] += p[a] * g / m[a]
            total += p[a] * g
    return total


@njit(cache=True)
def release_vapour(idx, mdot, offsets, nb, w, phase, gas_role, m, rho, Y, dm, drho, dY):
    """Each carried liquid particle (mdot[j] for the j-th of idx) gives its film's vapour to
    its gas neighbours (kernel weights): the liquid loses what the gas gains."""
    for j in range(idx.size):
        a = idx[j]
        total = 0.0
        for k in range(offsets[a], offsets[a + 1]):
            if gas_role[phase[nb[k]]]:
                total += w[k]
        if total <= 0.0 or mdot[j] == 0.0:
            mdot[j] = 0.0
            continue
        dm[a] -= mdot[j]
        for k in range(offsets[a], offsets[a + 1]):
            b = nb[k]
            if gas_role[phase[b]]:
                share = mdot[j] * w[k] / total
                dm[b] += share
                drho[b] += rho[b] * share / m[b]
                dY[b] += (1.0 - Y[b]) * share / m[b]


@njit(inline="always")
def insulated_wall_conduction(a, b, r, f, rho, phase, T, T_couples, rho0, V_wall, rho_wall, kappa, cp,
                              eta2, film_gap):
    """Takes back the heat plugin's direct wall conduction from a particle the film carries."""
    if film_gap[a] <= 0.0:
        return 0.0
    return -wall_conduction(a, b, r, f, rho, phase, T, T_couples, rho0, V_wall, rho_wall, kappa, cp, eta2)


@njit(inline="always")
def insulated_wall_heat(a, acc, m, phase, cp, rate_T, film_insulation):
    """The conduction taken back from dT_a/dt, kept as the heat flow it was (<= 0) [W/m]."""
    rate_T[a] += acc[0]
    film_insulation[a] = m[a] * cp[phase[a]] * acc[0]


class FilmBoiling(Physics):
    name = "film_boiling"
    stage = "forces"
    summary = "sub-grid vapour film under a liquid on a wall above its Leidenfrost temperature"
    Config = FilmBoilingConfig
    provides = ("film_carried", "film_collapsed", "film_heat_flow", "film_thinnest")
    optional = ("tension_control",)

    @classmethod
    def needed(cls, scene, config):
        if "physics.film_boiling" not in scene.sections:
            return False, "not requested (no physics.film_boiling section)"
        liquid, _, why = evaporation_roles(scene)
        if liquid is None:
            return False, f"requested, but {why}"
        if scene.dim != 2:
            return False, "requested, but the film model is planar 2D only"
        hot = float(scene.wall_temperatures.max()) if scene.wall_temperatures.size else float("nan")
        if not hot > config.T_leidenfrost:
            return False, (f"requested, but no wall is above the Leidenfrost temperature "
                           f"{config.T_leidenfrost:g} K (hottest wall {hot:g} K)")
        return True, f"a wall at {hot:g} K is above {liquid}'s Leidenfrost temperature {config.T_leidenfrost:g} K"

    def fields(self, scene):
        return [Field("film_gap", doc="thickness of the vapour film under a carried liquid particle [m] "
                                      "(0: not carried)"),
                Field("film_insulation", doc="the wall conduction the film takes back from a carried "
                                             "particle [W per unit depth, <= 0]")]

    def setup(self, sim):
        liquid, gases, _ = evaporation_roles(sim.scene)
        names = list(sim.phases.names)
        self.liquid = names.index(liquid)
        self.gas_role = np.array([n in gases for n in names], dtype=np.bool_)
        props = sim.scene.phases[liquid]
        self.T_B, self.h_v, M = props["T_B"], props["h_v"], props["M"]
        self.T_w = float(sim.scene.wall_temperatures.max())  # the hot wall (needed() checked it)
        self.rho_v = P_ATM * M / (R_GAS * 0.5 * (self.T_w + self.T_B))
        self.kappa = np.nan_to_num(sim.phases["kappa"])
        self.cp = np.where(np.isnan(sim.phases["cp"]), 1.0, sim.phases["cp"])
        self.stiff = 0.0
        self.collapsed_max = 0
        self.carried_max = 0
        self.thinnest = np.inf
        self.film_mass = 0.0
        self.support = self.support_max = 0.0
        sim.shared["film_carried"] = 0
        sim.shared["film_collapsed"] = 0
        sim.shared["film_heat_flow"] = 0.0
        sim.shared["film_thinnest"] = float("nan")

    def pair_terms(self, scene):
        return [PairTerm("insulated_wall", "fluid-wall", pair=insulated_wall_conduction, sums=1,
                         finish=insulated_wall_heat, writes=("rate:T", "film_insulation"),
                         args=("kappa", "cp", "eta2"))]

    def pair_args(self, sim):
        heat = getattr(sim.case.physics, "heat", None)  # the same regulariser as the term it takes back
        return {"kappa": self.kappa, "cp": self.cp, "eta2": (heat.eta if heat is not None else 0.01) * sim.h ** 2}

    def prepare(self, sim):
        P, c = sim.particles, self.config
        self.idx = carried_particles(P["x"], P["phase"], P["mobile"], self.liquid, c.wall_y, sim.dx)
        P["film_gap"][:] = 0.0
        gap = P["film_gap"]
        d = P["x"][self.idx, 1] - c.wall_y - 0.5 * sim.dx
        gap[self.idx] = np.maximum(d, c.delta_min * sim.dx)

    def rates(self, sim):
        P, c, nb = sim.particles, self.config, sim.nbrs
        mdot = np.zeros(self.idx.size)  # the carried particles' only (film_gap was set in prepare)
        collapsed, thinnest, self.stiff = film_forces(
            self.idx, P["x"], P["m"], self.T_w, self.T_B, self.h_v, c.k_vapour, c.mu_vapour, self.rho_v,
            c.wall_y, sim.dx, c.delta_min, P.rate("u"), mdot)
        if c.void_support:
            reach = 2.0 * sim.h - 0.5 * sim.dx  # the first wall layer (dx/2 below the surface) in the kernel
            self.support = support_void(P["x"], P["m"], P["rho"], P["p"], P["phase"], P["mobile"], self.liquid,
                                        sim.phases["rho0"], P["V_wall"], P["rho_wall"], nb.offsets, nb.idx,
                                        nb.rij, nb.f, c.wall_y, reach, P.rate("u"),
                                        bool(sim.shared.get("tension_control", False)))
            self.support_max = max(self.support_max, self.support)
        if c.vapour_to_gas:
            release_vapour(self.idx, mdot, nb.offsets, nb.idx, nb.w, P["phase"], self.gas_role, P["m"],
                           P["rho"], P["Y"], P.rate("m"), P.rate("rho"), P.rate("Y"))
        self.mdot_total = float(mdot.sum())
        # the film's change to the walls' heat flow: what crosses the films (it makes vapour)
        # less the direct conduction taken back from the carried particles
        sim.shared["film_heat_flow"] = self.mdot_total * self.h_v + float(np.sum(P["film_insulation"]))
        sim.shared["film_thinnest"] = float(thinnest) if self.idx.size else float("nan")
        sim.shared["film_carried"] = int(self.idx.size)
        sim.shared["film_collapsed"] = int(collapsed)
        self.collapsed_max = max(self.collapsed_max, collapsed)
        self.carried_max = max(self.carried_max, int(self.idx.size))
        if self.idx.size:
            self.thinnest = min(self.thinnest, thinnest)

    def dt_limit(self, sim):
        return self.config.cfl / np.sqrt(self.stiff) if self.stiff > 0.0 else None

    def after_step(self, sim):
        self.film_mass += getattr(self, "mdot_total", 0.0) * sim.dt

    def diagnostics(self, sim):
        nan = float("nan")

        def metric(v):
            return {"value": v, "reference": nan, "error": nan, "tolerance": nan}
        return {"film_carried_max": metric(self.carried_max), "film_collapsed_max": metric(self.collapsed_max),
                "film_thinnest_um": metric(self.thinnest * 1e6 if np.isfinite(self.thinnest) else nan),
                "film_vapour_mass": metric(self.film_mass), "film_vapour_density": metric(self.rho_v),
                "film_void_support_max": metric(self.support_max)}


@hookimpl
def sphkit_physics():
    return [FilmBoiling]
