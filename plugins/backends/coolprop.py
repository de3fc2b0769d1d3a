"""Material backend `coolprop`: properties at a reference state and the saturation curve
from CoolProp's low-level AbstractState (HEOS), built once per fluid at set-up.

It knows every fluid of `CoolProp.CoolProp.FluidsList()` by its name and CoolProp's aliases,
with or without a data file. What CoolProp lacks (binary diffusivities always; viscosity or
conductivity for a few fluids) comes from the fallback backend where it has the fluid.
A saturation range that starts below the triple point starts at it instead."""
from __future__ import annotations

import numpy as np

from sphkit.api import hookimpl
from sphkit.materials import Backend, Material, MaterialError, table_from

_STATES: dict[str, object] = {}
_NAMES: dict[str, str] = {}


def _state(name: str):
    """One AbstractState per fluid for the whole process."""
    import CoolProp
    if name not in _STATES:
        _STATES[name] = CoolProp.AbstractState("HEOS", name)
    return _STATES[name]


def _key(name: str) -> str:
    return "".join(ch for ch in name.lower() if ch.isalnum())


def _names() -> dict[str, str]:
    """Normalised name or alias -> CoolProp fluid name; keys shared by two fluids are dropped
    (CoolProp's comma-separated alias lists split names such as 1,1,1,4,4,4-... into '1', '4')."""
    if not _NAMES:
        import CoolProp.CoolProp as CP
        seen: dict[str, set[str]] = {}
        for fluid in CP.FluidsList():
            aliases = CP.get_fluid_param_string(fluid, "aliases").split(",")
            for alias in (fluid, *aliases):
                k = _key(alias)
                if k and not k.isdigit():
                    seen.setdefault(k, set()).add(fluid)
        _NAMES.update({k: next(iter(v)) for k, v in seen.items() if len(v) == 1})
    return _NAMES


class CoolPropBackend(Backend):
    name = "coolprop"
    summary = "CoolProp HEOS: properties at (T_ref, p_ref), saturation p_sat(T), h_v(T)"
    file_key = "coolprop"

    def available(self):
        try:
            import CoolProp  # noqa: F401
        except ImportError:
            return False, "CoolProp is not installed (pip install CoolProp)"
        return True, ""

    def has(self, fluid):
        return fluid.coolprop is not None

    def known_fluids(self):
        import CoolProp.CoolProp as CP
        return sorted(CP.FluidsList(), key=str.lower)

    def by_name(self, name):
        return _names().get(_key(name))

    def saturation_temperature(self, fluid, p):
        import CoolProp
        st = _state(fluid.coolprop)
        try:
            st.update(CoolProp.PQ_INPUTS, p, 0.0)
        except ValueError:
            return None
        return st.T()

    def resolve(self, fluid, T_ref, p_ref, T_grid, fallback):
        st = _state(fluid.coolprop)
        where = f"coolprop {fluid.coolprop}"
        at = _reference_state(st, fluid, T_ref, p_ref, where)
        props, sources, missing = _constants(st, fluid.state, at)
        sat = None
        if fluid.state == "liquid":
            sat = _saturation(st, fluid, p_ref, T_grid, where, props, sources)
        diff = {}
        if fallback is not None:  # CoolProp has no binary diffusivities
            base = fallback.resolve(fluid, T_ref, p_ref, T_grid, None)
            for key in [k for k in missing if k in base.properties]:
                props[key] = base.properties[key]
                sources[key] = f"{base.sources[key]} (fallback {fallback.name}: {missing.pop(key)})"
            diff = {k: (v, f"{s} (fallback: CoolProp has no diffusivities)")
                    for k, (v, s) in base.vapour_diffusivity.items()}
        return Material(fluid.name, fluid.state, self.name, props, sources, sat, diff, missing)


def _reference_state(st, fluid, T_ref, p_ref, where) -> str:
    """Set the state the constants are taken at; say which it is.

    A liquid is the saturated liquid at T_ref (liquid even above p_sat); a gas is at
    (T_ref, p_ref), or the saturated vapour at T_ref where T_ref is below T_sat(p_ref)."""
    import CoolProp
    try:
        if fluid.state == "liquid":
            st.update(CoolProp.QT_INPUTS, 0.0, T_ref)
            return f"{where}, saturated liquid at {T_ref:g} K"
        st.update(CoolProp.PQ_INPUTS, p_ref, 1.0)
        if T_ref > st.T():
            st.update(CoolProp.PT_INPUTS, p_ref, T_ref)
            return f"{where} at {T_ref:g} K, {p_ref:g} Pa"
        st.update(CoolProp.QT_INPUTS, 1.0, T_ref)
        return f"{where}, saturated vapour at {T_ref:g} K (below T_sat({p_ref:g} Pa))"
    except ValueError as exc:
        if fluid.state == "gas":  # no saturation at p_ref (above the critical pressure)
            try:
                st.update(CoolProp.PT_INPUTS, p_ref, T_ref)
                return f"{where} at {T_ref:g} K, {p_ref:g} Pa"
            except ValueError:
                pass
        raise MaterialError(f"{fluid.name}: CoolProp has no {fluid.state} state at {T_ref:g} K "
                            f"({exc}); check materials.T_ref or the phase's state") from None


def _constants(st, state: str, at: str) -> tuple[dict, dict, dict]:
    """The constants CoolProp gives at the current state, and why any it cannot."""
    getters = {"rho0": st.rhomass, "mu": st.viscosity, "kappa": st.conductivity,
               "cp": st.cpmass, "M": st.molar_mass}
    if state == "liquid":
        getters["sigma"] = st.surface_tension
    props, sources, missing = {}, {}, {}
    for key, get in getters.items():
        try:
            props[key] = float(get())
            sources[key] = at
        except ValueError as exc:
            missing[key] = f"CoolProp: {exc}"
    return props, sources, missing


def _saturation(st, fluid, p_ref, T_grid, where, props, sources):
    """T_B and h_v at p_ref into props; the p_sat(T), h_v(T) table on the grid."""
    import CoolProp
    st.update(CoolProp.PQ_INPUTS, p_ref, 0.0)
    props["T_B"], h_l = st.T(), st.hmass()
    st.update(CoolProp.PQ_INPUTS, p_ref, 1.0)
    props["h_v"] = st.hmass() - h_l
    sources["T_B"] = f"{where}, saturation temperature at {p_ref:g} Pa"
    sources["h_v"] = f"{where}, at T_B"
    T_grid = np.linspace(max(T_grid[0], st.Ttriple()), T_grid[-1], T_grid.size)
    t_crit = st.T_critical()
    if T_grid[-1] >= t_crit:
        raise MaterialError(f"{fluid.name}: saturation table up to {T_grid[-1]:g} K reaches "
                            f"the critical point {t_crit:.1f} K; lower materials.saturation_range")
    p = np.empty_like(T_grid)
    h = np.empty_like(T_grid)
    for i, T in enumerate(T_grid):
        st.update(CoolProp.QT_INPUTS, 0.0, T)
        p[i], h_l = st.p(), st.hmass()
        st.update(CoolProp.QT_INPUTS, 1.0, T)
        h[i] = st.hmass() - h_l
    return table_from(T_grid, p, h, f"{where} saturation curve")


@hookimpl
def sphkit_material_backends():
    return [CoolPropBackend()]
