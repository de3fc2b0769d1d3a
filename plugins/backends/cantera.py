"""Material backend `cantera`: density, C_p, molar mass and the saturation curve from
Cantera's PureFluid objects. It knows by name every pure fluid (thermo `pure-fluid`) of the
installed Cantera's liquidvapor.yaml (water, nitrogen, methane, hydrogen, oxygen,
carbon-dioxide, heptane, HFC-134a in Cantera 3), by its phase name, species formula or factory
name (`ct.Heptane`). Cantera has no liquid transport or surface tension: viscosity,
conductivity, surface tension and diffusivities come from the named fallback backend, and the
plan says so. A saturation range that starts below the triple point starts at it instead."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from sphkit.api import hookimpl
from sphkit.materials import Backend, Material, MaterialError, table_from

_SOURCE = "liquidvapor.yaml"
_FLUIDS: dict[str, list[str]] = {}
_NO_TRANSPORT = "Cantera PureFluid has no transport properties or surface tension"
_FACTORY = {"hfc134a": "Hfc134a", "carbondioxide": "CarbonDioxide"}  # ct.<name>() spellings


def _key(name: str) -> str:
    return "".join(ch for ch in name.lower() if ch.isalnum())


def _pure_fluids() -> dict[str, list[str]]:
    """Phase name -> aliases (species formula, factory name) of liquidvapor.yaml's pure fluids."""
    if not _FLUIDS:
        import cantera as ct
        path = next((Path(d) / _SOURCE for d in ct.get_data_directories()
                     if (Path(d) / _SOURCE).is_file()), None)
        if path is None:
            return {}
        for phase in yaml.safe_load(path.read_text()).get("phases", []):
            if phase.get("thermo") == "pure-fluid":
                name = phase["name"]
                factory = _FACTORY.get(_key(name), name.capitalize())
                _FLUIDS[name] = [*phase.get("species", []), factory]
    return _FLUIDS


def _fluid(name: str):
    import cantera as ct
    return ct.PureFluid(_SOURCE, name)


class CanteraBackend(Backend):
    name = "cantera"
    summary = "Cantera PureFluid: density, C_p and saturation; transport from a fallback backend"
    file_key = "cantera"

    def available(self):
        try:
            import cantera  # noqa: F401
        except ImportError:
            return False, "Cantera is not installed (pip install cantera)"
        return True, ""

    def has(self, fluid):
        return fluid.cantera in _pure_fluids()

    def known_fluids(self):
        return sorted(_pure_fluids(), key=str.lower)

    def by_name(self, name):
        wanted = _key(name)
        return next((n for n, aliases in _pure_fluids().items()
                     if wanted in {_key(n), *map(_key, aliases)}), None)

    def saturation_temperature(self, fluid, p):
        pf = _fluid(fluid.cantera)
        if p >= pf.critical_pressure:
            return None
        return _boiling_point(pf, p)

    def resolve(self, fluid, T_ref, p_ref, T_grid, fallback):
        pf = _fluid(fluid.cantera)
        where = f"cantera {fluid.cantera}"
        props, sources, missing, diff = _from_fallback(fluid, T_ref, p_ref, T_grid, fallback)
        at = _reference_state(pf, fluid, T_ref, p_ref, where)
        props["rho0"], props["cp"] = pf.density_mass, pf.cp_mass
        props["M"] = pf.mean_molecular_weight / 1000.0
        for k in ("rho0", "cp", "M"):
            sources[k] = at
            missing.pop(k, None)
        sat = None
        if fluid.state == "liquid":
            sat = _saturation(pf, fluid, p_ref, T_grid, where, props, sources)
            missing.pop("T_B", None), missing.pop("h_v", None)
        return Material(fluid.name, fluid.state, self.name, props, sources, sat, diff, missing)


def _from_fallback(fluid, T_ref, p_ref, T_grid, fallback):
    """What the fallback backend gives (transport, sigma, diffusivities), or why nothing."""
    missing = {k: f"{_NO_TRANSPORT}" + ("" if fallback else "; the fallback backend has no such fluid")
               for k in ("mu", "kappa") + (("sigma",) if fluid.state == "liquid" else ())}
    if fallback is None:
        return {}, {}, missing, {}
    base = fallback.resolve(fluid, T_ref, p_ref, T_grid, None)
    props = dict(base.properties)
    sources = {k: f"{s} (fallback {fallback.name}: {_NO_TRANSPORT})" for k, s in base.sources.items()}
    missing = {k: f"{why}; fallback {fallback.name} has none" for k, why in missing.items() if k not in props}
    missing.update({k: v for k, v in base.missing.items() if k not in props})
    diff = {k: (v, f"{s} (fallback {fallback.name})") for k, (v, s) in base.vapour_diffusivity.items()}
    return props, sources, missing, diff


def _reference_state(pf, fluid, T_ref, p_ref, where) -> str:
    """A liquid is the saturated liquid at T_ref; a gas is at (T_ref, p_ref), or the saturated
    vapour at T_ref where that is below T_sat(p_ref)."""
    try:
        if fluid.state == "liquid":
            pf.TQ = T_ref, 0.0
            return f"{where}, saturated liquid at {T_ref:g} K"
        if p_ref < pf.critical_pressure and T_ref < _boiling_point(pf, p_ref):
            pf.TQ = T_ref, 1.0
            return f"{where}, saturated vapour at {T_ref:g} K (below T_sat({p_ref:g} Pa))"
        pf.TP = T_ref, p_ref
        return f"{where} at {T_ref:g} K, {p_ref:g} Pa"
    except Exception as exc:  # cantera.CanteraError: outside the equation of state's range
        raise MaterialError(f"{fluid.name}: Cantera has no {fluid.state} state at {T_ref:g} K "
                            f"({str(exc).strip().splitlines()[-1]}); check materials.T_ref or the "
                            "phase's state") from None


def _boiling_point(pf, p: float) -> float:
    """T_sat(p) by bisection on ln p_sat(T) from TQ states (PQ can fail to converge for Heptane)."""
    lo, hi = pf.min_temp + 1e-6, pf.critical_temperature * (1 - 1e-6)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        pf.TQ = mid, 0.0
        lo, hi = (mid, hi) if pf.P < p else (lo, mid)
    return 0.5 * (lo + hi)


def _saturation(pf, fluid, p_ref, T_grid, where, props, sources):
    """T_B and h_v at p_ref into props; the p_sat(T), h_v(T) table on the grid."""
    T_grid = np.linspace(max(T_grid[0], pf.min_temp + 1e-6), T_grid[-1], T_grid.size)
    if T_grid[-1] >= pf.critical_temperature:
        raise MaterialError(f"{fluid.name}: saturation table reaches the critical point "
                            f"{pf.critical_temperature:.1f} K; lower materials.saturation_range")
    props["T_B"] = _boiling_point(pf, p_ref)
    props["h_v"] = _latent_heat(pf, props["T_B"])
    sources["T_B"] = f"{where}, from the saturation curve at {p_ref:g} Pa"
    sources["h_v"] = f"{where}, at T_B"
    p = np.empty_like(T_grid)
    h = np.empty_like(T_grid)
    for i, T in enumerate(T_grid):
        pf.TQ = T, 0.0
        p[i] = pf.P
        h[i] = _latent_heat(pf, T)
    return table_from(T_grid, p, h, f"{where} saturation curve")


def _latent_heat(pf, T: float) -> float:
    pf.TQ = T, 0.0
    h_l = pf.enthalpy_mass
    pf.TQ = T, 1.0
    return pf.enthalpy_mass - h_l


@hookimpl
def sphkit_material_backends():
    return [CanteraBackend()]
