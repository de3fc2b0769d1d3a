"""Material backend `coolprop`: properties at a reference state and the saturation curve
from CoolProp's low-level AbstractState (HEOS), built once per fluid at set-up.
A saturation range that starts below the triple point starts at it instead."""
from __future__ import annotations

import numpy as np

from sphkit.api import hookimpl
from sphkit.materials import Backend, Material, MaterialError, table_from

_STATES: dict[str, object] = {}


def _state(name: str):
    """One AbstractState per fluid for the whole process."""
    import CoolProp
    if name not in _STATES:
        _STATES[name] = CoolProp.AbstractState("HEOS", name)
    return _STATES[name]


class CoolPropBackend(Backend):
    name = "coolprop"
    summary = "CoolProp HEOS: properties at (T_ref, p_ref), saturation p_sat(T), h_v(T)"

    def available(self):
        try:
            import CoolProp  # noqa: F401
        except ImportError:
            return False, "CoolProp is not installed (pip install CoolProp)"
        return True, ""

    def has(self, fluid):
        return fluid.coolprop is not None

    def resolve(self, fluid, T_ref, p_ref, T_grid, fallback):
        import CoolProp
        st = _state(fluid.coolprop)
        where = f"coolprop {fluid.coolprop}"
        props, sources = {}, {}
        if fluid.state == "liquid":  # the saturated liquid at T_ref: liquid even above p_sat
            st.update(CoolProp.QT_INPUTS, 0.0, T_ref)
            at = f"{where}, saturated liquid at {T_ref:g} K"
        else:
            st.update(CoolProp.PT_INPUTS, p_ref, T_ref)
            at = f"{where} at {T_ref:g} K, {p_ref:g} Pa"
        props["rho0"], props["mu"] = st.rhomass(), st.viscosity()
        props["kappa"], props["cp"] = st.conductivity(), st.cpmass()
        props["M"] = st.molar_mass()
        for k in props:
            sources[k] = at
        sat = None
        if fluid.state == "liquid":
            props["sigma"] = st.surface_tension()
            sources["sigma"] = at
            st.update(CoolProp.PQ_INPUTS, p_ref, 0.0)
            props["T_B"] = st.T()
            sources["T_B"] = f"{where}, saturation temperature at {p_ref:g} Pa"
            T_grid = np.linspace(max(T_grid[0], st.Ttriple()), T_grid[-1], T_grid.size)
            p = np.empty_like(T_grid)
            h = np.empty_like(T_grid)
            t_crit = st.T_critical()
            if T_grid[-1] >= t_crit:
                raise MaterialError(f"{fluid.name}: saturation table up to {T_grid[-1]:g} K reaches "
                                    f"the critical point {t_crit:.1f} K; lower it")
            for i, T in enumerate(T_grid):
                st.update(CoolProp.QT_INPUTS, 0.0, T)
                p[i], h_l = st.p(), st.hmass()
                st.update(CoolProp.QT_INPUTS, 1.0, T)
                h[i] = st.hmass() - h_l
            props["h_v"] = float(np.interp(props["T_B"], T_grid, h))
            sources["h_v"] = f"{where}, at T_B"
            sat = table_from(T_grid, p, h, f"{where} saturation curve")
        diff = {}
        if fallback is not None:  # CoolProp has no binary diffusivities
            base = fallback.resolve(fluid, T_ref, p_ref, T_grid, None)
            diff = {k: (v, f"{s} (fallback: CoolProp has no diffusivities)")
                    for k, (v, s) in base.vapour_diffusivity.items()}
        return Material(fluid.name, fluid.state, self.name, props, sources, sat, diff)


@hookimpl
def sphkit_material_backends():
    return [CoolPropBackend()]
