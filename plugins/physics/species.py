"""Vapour species diffusion (the seed's dY/dt = div(rho D grad Y)/rho):

    dY_a/dt = sum_b m_b (rho_a D_a + rho_b D_b) r_ab.grad_a W_ab / (rho_a rho_b (r_ab^2 + eta)) (Y_a - Y_b)

Y is the vapour mass fraction. It evolves in phases with a vapour diffusivity (`D_vapour`,
the gas); particles of a phase without one (the liquid) hold their Y, which the phase-change
physics sets to the saturation value Y_s(T) at the interface: a gas-liquid pair then uses
2 rho_g D_g (a Dirichlet interface value, as in the seed's evaporation flux). Walls are
impermeable to vapour: the term runs over fluid pairs only. dt limit 0.1 h^2 / D_max.
Axisymmetric runs add the hoop part of the Laplacian, D_a (1/r) dY/dr, as heat does for T.
"""
from __future__ import annotations

import numpy as np
from pydantic import Field as F

from numba import njit

from sphkit.api import Field, PairTerm, PhaseProperty, Physics, PluginConfig, hookimpl
from sphkit.operators import diffusion_flux, radial_derivative


@njit(inline="always")
def vapour_diffusion(a, b, r, f, m, rho, phase, Y, D, eta2):
    """rho D of a and b summed (the seed's form); a phase without D (the liquid) holds its Y,
    coupled with 2 rho_a D_a (a Dirichlet value at the interface)."""
    da = D[phase[a]]
    if da == 0.0:
        return 0.0
    ka = da * rho[a]
    kb = D[phase[b]] * rho[b]
    kab = 2.0 * ka if kb == 0.0 else ka + kb
    return diffusion_flux(m[b] / rho[b], rho[a], kab, f, r, eta2, Y[a] - Y[b])


@njit(inline="always")
def radial_vapour_gradient(a, b, f, rx, m, rho, Y):
    """dY/dr at a over fluid neighbours (the liquid's Y is the interface value; mirrors included)."""
    return radial_derivative(m[b] / rho[b], f, rx, Y[b] - Y[a])


@njit(inline="always")
def hoop_diffusion(a, acc, x, phase, D, rate_Y):
    """Axisymmetric runs: D_a (1/r) dY/dr, the part of the cylindrical Laplacian the planar
    sums miss. On the first column the mirrored Y makes dY/dr ~ r d2Y/dr2, so the quotient
    tends to its limit on the axis. A phase without D (the liquid) holds its Y."""
    da = D[phase[a]]
    if da == 0.0:
        return
    rate_Y[a] += da * acc[0] / x[a, 0]


class SpeciesConfig(PluginConfig):
    eta: float = F(0.01, gt=0.0, le=0.1, description="regulariser eta / h^2")


class Species(Physics):
    name = "species"
    stage = "species"
    axisymmetric = True
    summary = "vapour mass-fraction diffusion in the gas; impermeable walls"
    Config = SpeciesConfig
    phase_properties = {
        "D_vapour": PhaseProperty(None, "diffusivity of the vapour in this phase D [m^2/s] "
                                        "(gas only; none: the phase holds its Y)", ge=0.0),
    }

    @classmethod
    def needed(cls, scene, config):
        Y = scene.values("Y")
        if Y is not None and np.nanmax(np.nan_to_num(Y)) > 0:
            return True, f"vapour present (Y up to {np.nanmax(Y):g})"
        from sphkit_plugins.physics.phase_change import evaporation_roles
        liquid, _, why = evaporation_roles(scene)
        if liquid is not None:
            return True, f"vapour from evaporation ({why})"
        if "physics.species" in scene.sections:
            return True, "requested in the case (physics.species)"
        return False, "no vapour and no evaporating liquid in the scene"

    def fields(self, scene):
        return [Field("Y", integrated=True, doc="vapour mass fraction [-]")]

    def _diffusivity(self, phases) -> np.ndarray:
        return np.array([phases[p].get("D_vapour") or 0.0 for p in phases])

    def dt_estimate(self, scene):
        d = self._diffusivity(scene.phases).max()
        return 0.1 * scene.h ** 2 / d if d > 0 else None

    def setup(self, sim):
        P = sim.particles
        self.D = self._diffusivity(sim.scene.phases)
        if not np.any(self.D[[sim.phases.names.index(p) for p in sim.scene.fluid_phases]] > 0):
            raise ValueError("species: no fluid phase has D_vapour; set phases.<gas>.D_vapour")
        self.D_max = float(self.D.max())

    def pair_terms(self, scene):
        terms = [PairTerm("diffusion", "fluid-fluid", pair=vapour_diffusion, into=("rate:Y",),
                          args=("D", "eta2"))]
        if scene.axisymmetric:
            terms.append(PairTerm("hoop_diffusion", "fluid-fluid", pair=radial_vapour_gradient, sums=1,
                                  finish=hoop_diffusion, writes=("rate:Y",), args=("D",)))
        return terms

    def pair_args(self, sim):
        return {"D": self.D, "eta2": self.config.eta * sim.h ** 2}

    def dt_limit(self, sim):
        return 0.1 * sim.h ** 2 / self.D_max


@hookimpl
def sphkit_physics():
    return [Species]
