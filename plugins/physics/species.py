"""Vapour species diffusion (the seed's dY/dt = div(rho D grad Y)/rho):

    dY_a/dt = sum_b m_b (rho_a D_a + rho_b D_b) r_ab.grad_a W_ab / (rho_a rho_b (r_ab^2 + eta)) (Y_a - Y_b)

Y is the vapour mass fraction. It evolves in phases with a vapour diffusivity (`D_vapour`,
the gas); particles of a phase without one (the liquid) hold their Y, which the phase-change
physics sets to the saturation value Y_s(T) at the interface: a gas-liquid pair then uses
2 rho_g D_g (a Dirichlet interface value, as in the seed's evaporation flux). Walls are
impermeable to vapour: they take no part in the sums. dt limit 0.1 h^2 / D_max.
"""
from __future__ import annotations

import numpy as np
from pydantic import Field as F

from sphkit.api import Field, PhaseProperty, Physics, PluginConfig, hookimpl
from sphkit.operators import ARITHMETIC, diffusion_rate


class SpeciesConfig(PluginConfig):
    eta: float = F(0.01, gt=0.0, le=0.1, description="regulariser eta / h^2")


class Species(Physics):
    name = "species"
    stage = "species"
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
        if "physics.species" in scene.sections:
            return True, "requested in the case (physics.species)"
        return False, "no vapour and no evaporating liquid in the scene"

    def fields(self, scene):
        return [Field("Y", integrated=True, doc="vapour mass fraction [-]"),
                Field("Y_couples", dtype="int8", default=1,
                      doc="1: takes part in vapour diffusion; 0: impermeable wall particle")]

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
        P["Y_couples"][:] = np.where(P["mobile"] == 0, 0, 1)
        self.ones = np.ones_like(self.D)
        self.D_max = float(self.D.max())

    def rates(self, sim):
        P, nb = sim.particles, sim.nbrs
        diffusion_rate(nb.offsets, nb.idx, nb.r, nb.f, P["m"], P["rho"], P["phase"], P["Y"],
                       self.D, True, self.ones, P["mobile"], P["Y_couples"], 2.0, ARITHMETIC,
                       self.config.eta * sim.h ** 2, P.rate("Y"))

    def dt_limit(self, sim):
        return 0.1 * sim.h ** 2 / self.D_max


@hookimpl
def sphkit_physics():
    return [Species]
