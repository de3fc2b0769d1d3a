"""Material backend `table`: the constants of the fluid files in materials/ (the paper's
table), saturation by the seed's Clausius-Clapeyron law with h_v at the boiling point."""
from __future__ import annotations

import numpy as np

from sphkit.api import hookimpl
from sphkit.materials import Backend, Material, MaterialError, clausius_clapeyron, fluids, table_from


class TableBackend(Backend):
    name = "table"
    summary = "the fluid files' constants; Clausius-Clapeyron saturation (seed)"

    def has(self, fluid):
        """Only fluids with a data file: the table knows no fluid by name."""
        return fluid.name in fluids()

    def resolve(self, fluid, T_ref, p_ref, T_grid, fallback):
        props = {k: q.value for k, q in fluid.properties.items()}
        sources = {k: f"table: {q.source}" for k, q in fluid.properties.items()}
        sat = None
        if fluid.state == "liquid":
            missing = [k for k in ("h_v", "M", "T_B") if k not in props]
            if missing:
                raise MaterialError(f"{fluid.name}: the table backend needs {missing} for saturation")
            p = clausius_clapeyron(T_grid, props["h_v"], props["M"], props["T_B"], p_ref)
            h = np.full_like(T_grid, props["h_v"])
            sat = table_from(T_grid, p, h, f"Clausius-Clapeyron, h_v = {props['h_v']:g} J/kg at T_B "
                                           f"= {props['T_B']:g} K, p_ag = {p_ref:g} Pa (table)")
        diff = {k: (q.value, f"table: {q.source}") for k, q in fluid.vapour_diffusivity.items()}
        return Material(fluid.name, fluid.state, self.name, props, sources, sat, diff)


@hookimpl
def sphkit_material_backends():
    return [TableBackend()]
