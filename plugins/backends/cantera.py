"""Material backend `cantera`: the saturation curve from Cantera's PureFluid objects (Water,
Heptane, Nitrogen). Cantera has no liquid transport: viscosity, conductivity, surface tension
and diffusivities come from the named fallback backend, and the plan says so.
A saturation range that starts below the triple point starts at it instead."""
from __future__ import annotations

import numpy as np

from sphkit.api import hookimpl
from sphkit.materials import Backend, Material, MaterialError, table_from

_FACTORIES = {"water": "Water", "heptane": "Heptane", "nitrogen": "Nitrogen"}


class CanteraBackend(Backend):
    name = "cantera"
    summary = "Cantera PureFluid: density, C_p and saturation; transport from a fallback backend"

    def available(self):
        try:
            import cantera  # noqa: F401
        except ImportError:
            return False, "Cantera is not installed (pip install cantera)"
        return True, ""

    def has(self, fluid):
        return fluid.cantera in _FACTORIES

    def resolve(self, fluid, T_ref, p_ref, T_grid, fallback):
        import cantera as ct
        if fallback is None:
            raise MaterialError(f"{fluid.name}: the cantera backend needs a fallback backend "
                                "for the properties Cantera cannot give")
        base = fallback.resolve(fluid, T_ref, p_ref, T_grid, None)
        pf = getattr(ct, _FACTORIES[fluid.cantera])()
        where = f"cantera {_FACTORIES[fluid.cantera]}"
        props = dict(base.properties)
        sources = {k: f"{s} (fallback {fallback.name}: Cantera PureFluid has no transport properties)"
                   for k, s in base.sources.items()}
        if fluid.state == "liquid":
            pf.TQ = T_ref, 0.0
            at = f"{where}, saturated liquid at {T_ref:g} K"
        else:
            pf.TP = T_ref, p_ref
            at = f"{where} at {T_ref:g} K, {p_ref:g} Pa"
        props["rho0"], props["cp"] = pf.density_mass, pf.cp_mass
        props["M"] = pf.mean_molecular_weight / 1000.0
        for k in ("rho0", "cp", "M"):
            sources[k] = at
        sat = None
        if fluid.state == "liquid":
            T_grid = np.linspace(max(T_grid[0], pf.min_temp + 1e-6), T_grid[-1], T_grid.size)
            p = np.empty_like(T_grid)
            h = np.empty_like(T_grid)
            if T_grid[-1] >= pf.critical_temperature:
                raise MaterialError(f"{fluid.name}: saturation table reaches the critical point "
                                    f"{pf.critical_temperature:.1f} K; lower it")
            for i, T in enumerate(T_grid):
                pf.TQ = T, 0.0
                p[i], h_l = pf.P, pf.enthalpy_mass
                pf.TQ = T, 1.0
                h[i] = pf.enthalpy_mass - h_l
            # T_B from the TQ curve (PQ can fail to converge for Heptane)
            props["T_B"] = float(np.interp(np.log(p_ref), np.log(p), T_grid))
            props["h_v"] = float(np.interp(props["T_B"], T_grid, h))
            sources["T_B"] = f"{where}, from the saturation curve at {p_ref:g} Pa"
            sources["h_v"] = f"{where}, at T_B"
            sat = table_from(T_grid, p, h, f"{where} saturation curve")
        return Material(fluid.name, fluid.state, self.name, props, sources, sat,
                        {k: (v, f"{s} (fallback {fallback.name})") for k, (v, s) in base.vapour_diffusivity.items()})


@hookimpl
def sphkit_material_backends():
    return [CanteraBackend()]
