"""Heat conduction (the seed's energy equation without the latent-heat sink):

    dT_a/dt = (1/C_p,a) sum_b m_b K_ab r_ab.grad_a W_ab / (rho_a rho_b (r_ab^2 + eta)) (T_a - T_b)

K_ab = kappa_a + kappa_b (the seed) or the harmonic form 4 kappa_a kappa_b/(kappa_a + kappa_b)
for pairs of different materials (see sphkit.operators). Walls: a wall body given a
temperature T_w conducts into the fluid through the same operator; its particles carry the
mirrored value 2 T_w - sum_f T_f W / sum_f W before each evaluation (as Adami et al. mirror
the velocity for no-slip), which puts T = T_w on the wall surface; "held" keeps them at T_w,
which measured puts the surface at the first wall layer, dx/2 too deep. A wall body without a
temperature is adiabatic (it takes no part in the sums). Walls are not a phase: a fluid
particle a meets a wall with its own conductivity (2 kappa_a) and the volume the wall presents
to a's phase (see the walls plugin); the heat each fluid particle takes from the walls is kept
in `q_wall` and its sum over the fluid in `sim.shared["wall_heat_flow"]` (W, per unit depth in
2D; the planar value in axisymmetric runs), positive into the fluid. dt limit 0.1 h^2 / alpha_max.
Axisymmetric runs add the hoop term (kappa/(rho C_p)) (1/r) dT/dr (hoop_conduction).
"""
from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field as F

from numba import njit

from sphkit.api import Field, PairTerm, PhaseProperty, Physics, PluginConfig, hookimpl
from sphkit.operators import MEANS, diffusion_flux, pair_coefficient, radial_derivative


class HeatConfig(PluginConfig):
    conductivity_mean: Literal["arithmetic", "harmonic"] = F(
        "harmonic", description="pair conductivity: harmonic 4 k_a k_b/(k_a+k_b) (measured right at a "
                                "material interface) or arithmetic k_a+k_b (the seed); equal for one material")
    wall_temperature: Literal["mirrored", "held"] = F(
        "mirrored", description="mirrored: wall particles carry 2 T_w - (fluid average), so T_w holds at "
                                "the wall surface; held: they carry T_w (the surface moves dx/2 into the wall)")
    eta: float = F(0.01, gt=0.0, le=0.1, description="regulariser eta / h^2")


def require(phases: dict, props: tuple[str, ...], used: list[str], who: str) -> None:
    """Every phase in use has the properties a plugin needs, or a clear error naming them."""
    for name in used:
        for prop in props:
            if phases[name].get(prop) is None:
                raise ValueError(f"phases.{name}.{prop} is needed by {who}; set it in the case")


@njit(inline="always")
def wall_fluid_temperature(a, b, w, T):
    return w, w * T[b]


@njit(inline="always")
def mirror_temperature(a, acc, T, T_wall, T_couples):
    """A wall particle at T_w carries 2 T_w - (fluid average), so T_w holds on the surface."""
    if T_couples[a]:
        T[a] = 2.0 * T_wall[a] - acc[1] / acc[0] if acc[0] > 0.0 else T_wall[a]


@njit(inline="always")
def conduction(a, b, r, f, m, rho, phase, T, kappa, cp, mean, eta2):
    ka = kappa[phase[a]]
    if ka == 0.0:
        return 0.0
    kb = kappa[phase[b]]
    kab = ka if kb == 0.0 else pair_coefficient(ka, kb, mean)  # b without kappa holds its T
    return diffusion_flux(m[b] / rho[b], rho[a], kab, f, r, eta2, T[a] - T[b]) / cp[phase[a]]


@njit(inline="always")
def wall_conduction(a, b, r, f, rho, phase, T, T_couples, rho0, V_wall, rho_wall, kappa, cp, eta2):
    """An isothermal wall with the fluid's own conductivity (2 kappa_a: the harmonic mean of
    kappa_a with itself) and the volume the wall presents to a; adiabatic walls take no part."""
    ka = kappa[phase[a]]
    if ka == 0.0 or not T_couples[b]:
        return 0.0
    vb = rho0[phase[a]] * V_wall[b] / rho_wall[b, phase[a]]
    return diffusion_flux(vb, rho[a], 2.0 * ka, f, r, eta2, T[a] - T[b]) / cp[phase[a]]


@njit(inline="always")
def wall_heat(a, acc, m, phase, cp, rate_T, q_wall):
    """Adds the walls' conduction to dT_a/dt and keeps it as the heat flow it is,
    q_wall = m_a C_p dT_a/dt [W; per unit depth in 2D]."""
    rate_T[a] += acc[0]
    q_wall[a] = m[a] * cp[phase[a]] * acc[0]


@njit(inline="always")
def radial_temperature_gradient(a, b, f, rx, m, rho, T):
    """dT/dr at a: sum_b V_b (T_b - T_a) dW_ab/dr_a (fluid neighbours, mirror particles included)."""
    return radial_derivative(m[b] / rho[b], f, rx, T[b] - T[a])


@njit(inline="always")
def hoop_conduction(a, acc, x, rho, phase, kappa, cp, rate_T):
    """Axisymmetric runs: the hoop part of the Laplacian that the planar sums miss,
    (kappa_a / (rho_a C_p,a)) (1/r) dT/dr. On the first column of particles the mirrored
    temperature makes dT/dr ~ r d2T/dr2, so the quotient tends to its limit on the axis."""
    k = phase[a]
    if kappa[k] == 0.0:
        return
    rate_T[a] += kappa[k] / (rho[a] * cp[k]) * acc[0] / x[a, 0]


class Heat(Physics):
    name = "heat"
    stage = "heat"
    axisymmetric = True
    summary = "heat conduction; isothermal (given T) and adiabatic walls"
    Config = HeatConfig
    provides = ("wall_heat_flow",)
    phase_properties = {
        "kappa": PhaseProperty(None, "thermal conductivity kappa [W/(m K)]", ge=0.0),
        "cp": PhaseProperty(None, "specific heat capacity C_p [J/(kg K)]", ge=0.0),
    }

    @classmethod
    def needed(cls, scene, config):
        T = scene.values("T")
        if T is None or np.all(np.isnan(T)):
            return False, "no body sets a temperature"
        lo, hi = np.nanmin(T), np.nanmax(T)
        if hi > lo:
            return True, f"temperatures differ in the scene ({lo:g} to {hi:g} K)"
        return False, f"every body is at {lo:g} K: isothermal"

    def fields(self, scene):
        return [Field("T", integrated=True, doc="temperature [K]"),
                Field("T_couples", dtype="int8", default=1,
                      doc="1: takes part in conduction; 0: adiabatic wall particle"),
                Field("T_wall", doc="prescribed temperature of a wall particle [K]")] + (
            [Field("q_wall", doc="heat flow from the walls into a fluid particle, m C_p dT/dt from its "
                                 "wall pairs [W; per unit depth in 2D]")] if self.wall_heat(scene) else [])

    @staticmethod
    def wall_heat(scene) -> bool:
        """Whether some wall is held at a temperature (the walls then conduct into the fluid)."""
        return bool(scene.n_wall and scene.wall_temperatures.size)

    def dt_estimate(self, scene):
        require(scene.phases, ("kappa", "cp"), scene.fluid_phases, "heat")
        alpha = max(scene.phases[p]["kappa"] / (scene.phases[p]["rho0"] * scene.phases[p]["cp"])
                    for p in scene.fluid_phases)
        return 0.1 * scene.h ** 2 / alpha if alpha > 0 else None

    def setup(self, sim):
        P = sim.particles
        T0 = sim.scene.values("T")
        if T0 is None:  # enabled by hand in a scene that sets no temperature
            T0 = np.full(P.n, np.nan)
        fixed = P["mobile"] == 0
        given = ~np.isnan(T0)  # particles are still in creation order at setup
        P["T_couples"][:] = np.where(fixed & ~given, 0, 1)
        fluid_T = P["T"][~fixed & given]
        P["T"][fixed & ~given] = fluid_T.mean() if fluid_T.size else 0.0  # display only
        P["T_wall"][:] = P["T"]
        used = sorted({sim.phases.names[k] for k in np.unique(P["phase"][P["T_couples"] == 1])})
        require(sim.scene.phases, ("kappa", "cp"), used, "heat")
        self.kappa = np.nan_to_num(sim.phases["kappa"])
        self.cp = np.where(np.isnan(sim.phases["cp"]), 1.0, sim.phases["cp"])
        alpha = self.kappa / (sim.phases["rho0"] * self.cp)
        self.alpha_max = float(np.max(alpha[[sim.phases.names.index(p) for p in used]]))
        self.mean = MEANS[self.config.conductivity_mean]
        sim.shared["wall_heat_flow"] = float("nan")  # until the first evaluation

    def pair_terms(self, scene):
        terms = [PairTerm("conduction", "fluid-fluid", pair=conduction, into=("rate:T",),
                          args=("kappa", "cp", "mean", "eta2"))]
        if self.wall_heat(scene):
            terms.append(PairTerm("wall_conduction", "fluid-wall", pair=wall_conduction, sums=1,
                                  finish=wall_heat, writes=("rate:T", "q_wall"), args=("kappa", "cp", "eta2")))
            if self.config.wall_temperature == "mirrored":
                terms.append(PairTerm("mirror_wall_temperature", "wall-fluid", hook="prepare",
                                      pair=wall_fluid_temperature, sums=2, finish=mirror_temperature,
                                      writes=("T",)))
        if scene.axisymmetric:
            terms.append(PairTerm("hoop_conduction", "fluid-fluid", pair=radial_temperature_gradient, sums=1,
                                  finish=hoop_conduction, writes=("rate:T",), args=("kappa", "cp")))
        return terms

    def rates(self, sim):
        if "q_wall" in sim.particles:
            P = sim.particles
            sim.shared["wall_heat_flow"] = float(np.sum(P["q_wall"][P["mobile"] == 1]))

    def pair_args(self, sim):
        return {"kappa": self.kappa, "cp": self.cp, "mean": self.mean,
                "eta2": self.config.eta * sim.h ** 2}

    def dt_limit(self, sim):
        return 0.1 * sim.h ** 2 / self.alpha_max if self.alpha_max > 0 else None

    def thermal_energy(self, sim) -> float:
        """sum m C_p T over the fluid [J]: conserved to round-off when every wall is adiabatic."""
        P = sim.particles
        fluid = P["mobile"] == 1
        return float(np.sum(P["m"][fluid] * self.cp[P["phase"][fluid]] * P["T"][fluid]))


@hookimpl
def sphkit_physics():
    return [Heat]
