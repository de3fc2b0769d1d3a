"""Material backends: the table's saturation law, CoolProp against Cantera, aliases, errors,
the plan's sources, the numba lookup, and a backend added by a user plugin."""
import textwrap

import numpy as np
import pytest
from numba import njit

from conftest import case_from
from sphkit.case import CaseError, validate_case
from sphkit.materials import (R_GAS, MaterialsSection, canonical, fluids, interpolate,
                              resolve_materials, vapour_mass_fraction)
from sphkit.plan import format_plan
from sphkit.plugins import discover, material_backends


@pytest.fixture(scope="module")
def backends():
    pm, _ = discover()
    return material_backends(pm)


def resolve(backends, **phases):
    return resolve_materials(MaterialsSection.model_validate(phases), backends)


def seed_Y_s(T, liquid, gas):
    """The seed's formulas written out: X_s = exp(-(h_v M_v / R)(1/T - 1/T_B)), then Y_s."""
    L, G = fluids()[liquid].properties, fluids()[gas].properties
    X = np.exp(-(L["h_v"].value * L["M"].value / R_GAS) * (1 / T - 1 / L["T_B"].value))
    return X * L["M"].value / ((1 - X) * G["M"].value + X * L["M"].value)


@pytest.mark.parametrize("liquid,gas", [("water", "air"), ("n-heptane", "nitrogen"), ("iso-octane", "air")])
def test_table_saturation_is_the_seed_law(backends, liquid, gas):
    mats = resolve(backends, pair=f"{liquid}/{gas}")
    sat, Mv, Mg = mats["liquid"].saturation, mats["liquid"].properties["M"], mats["gas"].properties["M"]
    nodes = sat.T0 + sat.dT * np.array([400, 600, 800, 1000, 1200])  # 290 ... 370 K
    p, _ = sat.at(nodes)
    Y = np.array([vapour_mass_fraction(pi, 101325.0, Mv, Mg) for pi in p])
    assert np.allclose(Y, seed_Y_s(nodes, liquid, gas), rtol=1e-12, atol=0)  # round-off at nodes
    between = nodes + 0.5 * sat.dT  # linear interpolation between nodes of the 0.1 K grid
    p, _ = sat.at(between)
    Y = np.array([vapour_mass_fraction(pi, 101325.0, Mv, Mg) for pi in p])
    assert np.allclose(Y, seed_Y_s(between, liquid, gas), rtol=1e-5, atol=0)  # ~ dT^2 (ln p)"/8
    T_B = fluids()[liquid].properties["T_B"].value
    on_grid = sat.T0 + sat.dT * np.round((T_B - sat.T0) / sat.dT)
    pB, _ = sat.at([on_grid])
    expected = np.exp(-(mats["liquid"].properties["h_v"] * Mv / R_GAS) * (1 / on_grid - 1 / T_B))
    assert pB[0] / 101325.0 == pytest.approx(expected, rel=1e-12)
    assert vapour_mass_fraction(101325.0, 101325.0, Mv, Mg) == 1.0  # X_s = 1 at T_B


@pytest.mark.parametrize("fluid", ["water", "n-heptane"])
def test_coolprop_and_cantera_agree_within_one_percent(backends, fluid):
    cp = resolve(backends, liquid={"fluid": fluid, "backend": "coolprop"})["liquid"].saturation
    ct = resolve(backends, liquid={"fluid": fluid, "backend": "cantera"})["liquid"].saturation
    T = np.linspace(300.0, 370.0, 15)
    p1, _ = cp.at(T)
    p2, _ = ct.at(T)
    assert np.max(np.abs(p2 / p1 - 1)) < 0.01


def test_aliases_resolve():
    for alias in ("iso-octane", "isooctane", "IC8H18", "Iso Octane"):
        assert canonical(alias) == "iso-octane"
    assert canonical("N2") == "nitrogen" and canonical("H2O") == "water"


def test_fluid_missing_from_a_backend_lists_those_that_have_it(backends):
    from sphkit.materials import MaterialError
    with pytest.raises(MaterialError, match="coolprop has no fluid 'iso-octane'; backends that have it: table"):
        resolve(backends, liquid={"fluid": "IC8H18", "backend": "coolprop"})


def test_cantera_fallback_is_stated(backends):
    mat = resolve(backends, liquid={"fluid": "heptane", "backend": "cantera"})["liquid"]
    assert "cantera" in mat.sources["rho0"]
    assert "fallback table" in mat.sources["mu"] and "fallback table" in mat.sources["kappa"]


def material_case(materials, phases=None):
    return {
        "name": "mat", "dimension": 1, "domain": {"lo": [0.0], "hi": [0.01]},
        "resolution": {"nx": 20}, "materials": materials, "phases": phases or {},
        "bodies": [{"shape": "box", "lo": [0.0], "hi": [0.005], "phase": "liquid", "temperature": 300.0},
                   {"shape": "box", "lo": [0.005], "hi": [0.01], "phase": "gas", "temperature": 350.0}],
        "physics": {"continuity": {"enabled": False}, "momentum": {"enabled": False}},
        "time": {"t_end": 0.01},
    }


def test_swapping_the_backend_is_one_line_and_the_plan_names_sources():
    table = case_from(material_case({"pair": "n-heptane/nitrogen"}))
    cool = case_from(material_case({"pair": "n-heptane/nitrogen", "backend": "coolprop"}))
    assert table.scene.phases["liquid"]["rho0"] == 684.0
    assert cool.scene.phases["liquid"]["rho0"] == pytest.approx(683.7, abs=0.5)
    text = format_plan(cool)
    assert "material liquid: n-heptane (liquid) via backend coolprop" in text
    assert "from coolprop n-Heptane" in text and "D_vapour  = 1e-05" in text


def test_case_values_win_over_the_material():
    plan = case_from(material_case({"pair": "water/air"}, phases={"liquid": {"kappa": 0.7}}))
    assert plan.scene.phases["liquid"]["kappa"] == 0.7
    assert "from case file (phases.liquid.kappa)" in format_plan(plan)


def test_bad_material_input_names_the_field():
    with pytest.raises(CaseError, match=r"materials.liquid.fluid: unknown fluid 'oil'"):
        validate_case(material_case({"liquid": {"fluid": "oil"}, "gas": {"fluid": "air"}}))
    with pytest.raises(CaseError, match=r"materials.liquid.backend: unknown backend 'refprop'"):
        validate_case(material_case({"liquid": {"fluid": "water", "backend": "refprop"},
                                     "gas": {"fluid": "air"}}))


def test_lookup_inside_numba_and_range(backends):
    sat = resolve(backends, pair="water/air")["liquid"].saturation

    @njit
    def lookup(T0, inv_dT, p, h, T):
        return interpolate(T0, inv_dT, p, h, T)

    p, h = lookup(sat.T0, sat.inv_dT, sat.p_sat, sat.h_v, 330.05)
    assert p == pytest.approx(sat.at([330.05])[0][0], rel=1e-14)
    assert np.isnan(lookup(sat.T0, sat.inv_dT, sat.p_sat, sat.h_v, 600.0)[0])
    from sphkit.materials import MaterialError
    with pytest.raises(MaterialError, match="outside the saturation table 250.0..450.0 K"):
        sat.at([600.0])


USER_BACKEND = textwrap.dedent('''
    import numpy as np
    from sphkit.api import hookimpl
    from sphkit.materials import Backend, Material, table_from

    class Constant(Backend):
        name = "constant_water"
        summary = "water with a flat saturation curve (test backend)"
        def has(self, fluid):
            return fluid.name == "water"
        def resolve(self, fluid, T_ref, p_ref, T_grid, fallback):
            props = {"rho0": 998.0, "kappa": 0.59, "cp": 4182.0, "mu": 1e-3}
            sat = table_from(T_grid, np.full_like(T_grid, 2000.0), np.full_like(T_grid, 2.4e6), "flat")
            return Material(fluid.name, "liquid", self.name, props, {k: "test" for k in props}, sat)

    @hookimpl
    def sphkit_material_backends():
        return [Constant()]
''')


def test_user_backend_from_a_case_plugin(tmp_path):
    (tmp_path / "my_backend.py").write_text(USER_BACKEND)
    raw = material_case({"liquid": {"fluid": "water", "backend": "constant_water"},
                         "gas": {"fluid": "air"}})
    raw["plugins"] = ["my_backend.py"]
    case, offers, _ = validate_case(raw, base_dir=tmp_path)
    assert case.phases["liquid"].rho0 == 998.0
    assert case.resolved_materials["liquid"].backend == "constant_water"
