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


# --- fluids a backend knows by name, with no data file ----------------------------------------
# Independent reference values for ethanol and n-dodecane (not CoolProp's):
#   CRC Handbook of Chemistry and Physics (97th ed., 2016), "Physical constants of organic
#   compounds" and "Enthalpy of vaporization": ethanol rho(20 C) = 0.7893 g/cm^3,
#   T_b = 78.29 C = 351.44 K, Delta_vap H(T_b) = 38.56 kJ/mol (/ 46.068 g/mol = 8.37e5 J/kg),
#   p_vap(25 C) = 7.87 kPa; n-dodecane rho(20 C) = 0.7495 g/cm^3, T_b = 216.32 C = 489.47 K.
#   Jasper, J. Phys. Chem. Ref. Data 1 (1972) 841: ethanol sigma = 24.05 - 0.0832 t mN/m,
#   22.39 mN/m at 20 C.

def test_ethanol_on_coolprop_needs_no_data_file(backends):
    assert "ethanol" not in fluids()
    mat = resolve(backends, liquid={"fluid": "ethanol", "backend": "coolprop"})["liquid"]
    assert (mat.fluid, mat.state, mat.missing) == ("Ethanol", "liquid", {})
    P = mat.properties
    assert P["rho0"] == pytest.approx(789.3, rel=5e-3)  # measured 789.34
    assert P["T_B"] == pytest.approx(351.44, abs=0.5)  # measured 351.57
    assert P["h_v"] == pytest.approx(8.37e5, rel=0.03)  # measured 8.496e5 (+1.5 %)
    assert P["sigma"] == pytest.approx(0.02239, rel=0.03)  # measured 0.02237
    assert P["M"] == pytest.approx(0.046068, rel=1e-3)
    p, h = mat.saturation.at([298.15, P["T_B"]])
    assert p[0] == pytest.approx(7.87e3, rel=0.03)  # measured 7886 Pa
    assert p[1] == pytest.approx(101325.0, rel=2e-3) and h[1] == pytest.approx(P["h_v"], rel=1e-3)
    assert "coolprop Ethanol" in mat.sources["rho0"]


@pytest.mark.parametrize("name", ["n-Dodecane", "dodecane", "N-DODECANE", "nc12h26"])
def test_n_dodecane_resolves_by_name_and_alias(backends, name):
    mat = resolve(backends, liquid={"fluid": name, "backend": "coolprop"})["liquid"]
    assert mat.fluid == "n-Dodecane" and mat.state == "liquid"
    assert mat.properties["rho0"] == pytest.approx(749.5, rel=5e-3)  # measured 749.36
    assert mat.properties["T_B"] == pytest.approx(489.47, abs=0.5)  # measured 489.44, above the table
    assert mat.saturation.T0 == pytest.approx(263.6, abs=0.1)  # the table starts at the triple point


def test_state_from_saturation_or_from_the_case(backends):
    hot = resolve(backends, liquid={"fluid": "ethanol", "backend": "coolprop"}, T_ref=360.0)["liquid"]
    assert hot.state == "gas" and hot.saturation is None  # 360 K > T_B = 351.6 K
    assert hot.properties["rho0"] == pytest.approx(101325 * 0.046068 / (R_GAS * 360.0), rel=0.03)
    vapour = resolve(backends, gas={"fluid": "ethanol", "backend": "coolprop", "state": "gas"})["gas"]
    assert vapour.state == "gas" and "saturated vapour at 293.15 K" in vapour.sources["rho0"]
    from sphkit.materials import MaterialError
    with pytest.raises(MaterialError, match="describes water as a liquid"):
        resolve(backends, gas={"fluid": "water", "backend": "coolprop", "state": "gas"})


def test_cantera_knows_its_pure_fluids_by_name(backends):
    names = backends["cantera"][0].known_fluids()
    assert {"water", "nitrogen", "methane", "oxygen", "carbon-dioxide", "heptane"} <= set(names)
    mat = resolve(backends, gas={"fluid": "CH4", "backend": "cantera", "fallback": "coolprop"})["gas"]
    assert mat.fluid == "methane" and mat.state == "gas" and mat.missing == {}
    assert mat.properties["M"] == pytest.approx(0.01604, rel=1e-3)
    assert "fallback coolprop" in mat.sources["mu"] and "cantera methane" in mat.sources["rho0"]


def test_unknown_name_lists_close_matches(backends):
    from sphkit.materials import MaterialError
    with pytest.raises(MaterialError, match=r"unknown fluid 'ethanl'.*close matches: Ethanol \(coolprop\)"):
        resolve(backends, liquid={"fluid": "ethanl", "backend": "coolprop"})
    with pytest.raises(MaterialError, match="table has no fluid 'ethanol'.*backends that know it: coolprop"):
        resolve(backends, liquid={"fluid": "ethanol"})


def evaporating_case(liquid="ethanol", phases=None):
    return material_case({"liquid": {"fluid": liquid, "backend": "coolprop"},
                          "gas": {"fluid": "air", "backend": "coolprop"}}, phases)


def test_ethanol_air_case_validates_and_offers_the_saturation_table():
    with pytest.raises(CaseError, match=r"no vapour diffusivity of Ethanol in air.*set phases\.gas\.D_vapour"):
        validate_case(evaporating_case())
    # 1.2e-5 m^2/s: a round test value; the test checks only that the case's value is used
    case, _, _ = validate_case(evaporating_case(phases={"gas": {"D_vapour": 1.2e-5}}))
    assert case.phases["gas"].D_vapour == 1.2e-5
    assert case.phases["liquid"].rho0 == pytest.approx(789.3, rel=5e-3)
    mat = case.resolved_materials["liquid"]
    sat = mat.saturation  # what an evaporation plugin reads: p_sat(T), h_v(T) with no data file
    assert sat is not None and "coolprop Ethanol" in sat.source
    assert sat.at([298.15])[0][0] == pytest.approx(7.87e3, rel=0.03)
    assert case.resolved_materials["gas"].sources["D_vapour"] == "case file (phases.gas.D_vapour)"


def test_a_property_no_backend_gives_is_a_named_error():
    # CoolProp (8.1 here) has no viscosity or conductivity model for diethyl ether; the
    # values set below are test values
    with pytest.raises(CaseError, match=r"DiethylEther .*no value for kappa, mu .*set phases\.liquid\.kappa, "
                                        r"phases\.liquid\.mu in the case"):
        validate_case(evaporating_case("diethyl ether", {"gas": {"D_vapour": 1e-5}}))
    plan = case_from(evaporating_case("diethyl ether", {"gas": {"D_vapour": 1e-5},
                                                        "liquid": {"mu": 2.2e-4, "kappa": 0.13}}))
    assert plan.scene.phases["liquid"]["mu"] == 2.2e-4
    assert "from case file (phases.liquid.mu)" in format_plan(plan)


def test_materials_cli_lists_and_shows_fluids_without_data_files(capsys):
    from sphkit.cli import main
    assert main(["materials"]) == 0
    out = capsys.readouterr().out
    assert "by name, no data file needed" in out and "n-Dodecane" in out and "HFC-134a" in out
    assert main(["materials", "show", "ethanol", "--backend", "coolprop"]) == 0
    out = capsys.readouterr().out
    assert "Ethanol (liquid) from backend coolprop" in out and "sigma" in out
