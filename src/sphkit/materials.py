"""Materials: fluid data files, swappable backends, and the saturation table the kernels read.

Every backend hands the simulation the same thing: constant per-phase properties, each with
the name of what supplied it, and a `SaturationTable` (T -> p_sat, h_v on a uniform grid)
that numba code interpolates in a few arithmetic operations. CoolProp and Cantera are only
called here, at set-up, never inside the time loop.
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Literal

import numpy as np
import yaml
from numba import njit
from pydantic import BaseModel, ConfigDict, Field, ValidationError

R_GAS = 8.314462618  # J/(mol K)
P_ATM = 101325.0  # Pa

#: Properties a fluid file may carry, with their units.
PROPERTY_UNITS = {"rho0": "kg/m^3", "mu": "Pa s", "kappa": "W/(m K)", "cp": "J/(kg K)",
                  "M": "kg/mol", "h_v": "J/kg", "T_B": "K", "sigma": "N/m"}

#: What a fluid without a data file must get from its backends, by state (the data files say
#: for themselves what they carry).
EXPECTED = {"liquid": ("rho0", "mu", "kappa", "cp", "M", "sigma", "h_v", "T_B"),
            "gas": ("rho0", "mu", "kappa", "cp", "M")}


class MaterialError(ValueError):
    """A fluid, backend or state that cannot be resolved; the message says what can."""


class Quantity(BaseModel):
    model_config = ConfigDict(extra="forbid")
    value: float
    unit: str
    source: str = Field(min_length=3, description="where the number comes from")


class FluidFile(BaseModel):
    """One fluid's data file in materials/: constants with their sources."""

    model_config = ConfigDict(extra="forbid")
    name: str
    aliases: list[str] = []
    state: Literal["liquid", "gas"]
    coolprop: str | None = None
    cantera: str | None = None
    properties: dict[str, Quantity]
    vapour_diffusivity: dict[str, Quantity] = {}

    def model_post_init(self, _ctx) -> None:
        for key, q in self.properties.items():
            if key not in PROPERTY_UNITS:
                raise ValueError(f"{self.name}: unknown property {key!r}; known: {sorted(PROPERTY_UNITS)}")
            if q.unit != PROPERTY_UNITS[key]:
                raise ValueError(f"{self.name}.{key}: unit {q.unit!r}, expected {PROPERTY_UNITS[key]!r}")


def _data_dir() -> Path:
    return Path(str(resources.files("sphkit_materials")))


_FLUIDS: dict[str, FluidFile] | None = None


def fluids() -> dict[str, FluidFile]:
    """All fluid files, validated, by canonical name."""
    global _FLUIDS
    if _FLUIDS is None:
        out = {}
        for path in sorted(_data_dir().glob("*.yaml")):
            if path.name == "pairs.yaml":
                continue
            try:
                f = FluidFile.model_validate(yaml.safe_load(path.read_text()))
            except ValidationError as exc:
                raise MaterialError(f"materials/{path.name} is invalid:\n{exc}") from None
            out[f.name] = f
        _FLUIDS = out
    return _FLUIDS


def pairs() -> dict[str, dict[str, str]]:
    return yaml.safe_load((_data_dir() / "pairs.yaml").read_text())


def _key(name: str) -> str:
    return "".join(ch for ch in name.lower() if ch.isalnum())


def data_file_name(name: str) -> str | None:
    """The canonical name of the data file a fluid name or alias means, or None."""
    wanted = _key(name)
    for f in fluids().values():
        if wanted in {_key(f.name), *(_key(a) for a in f.aliases)}:
            return f.name
    return None


def canonical(name: str) -> str:
    """Resolve a fluid name or alias (case, '-' and spaces ignored) to its data file's name."""
    found = data_file_name(name)
    if found is None:
        raise MaterialError(f"unknown fluid {name!r}; data files: {', '.join(sorted(fluids()))}")
    return found


def close_matches(name: str, backends: dict[str, tuple["Backend", str]] | None = None) -> list[str]:
    """Fluid names like `name` (difflib), each with who has it: 'Ethanol (coolprop)'."""
    names: dict[str, tuple[str, list[str]]] = {}
    for f in fluids().values():
        for n in (f.name, *f.aliases):
            names.setdefault(_key(n), (f.name, ["data file"]))
    for bname, (b, _) in sorted((backends or {}).items()):
        if b.available()[0]:
            for n in b.known_fluids():
                entry = names.setdefault(_key(n), (n, []))
                if bname not in entry[1]:
                    entry[1].append(bname)
    merged: dict[str, list[str]] = {}
    for h in difflib.get_close_matches(_key(name), list(names), n=8, cutoff=0.6):
        shown, where = names[h]
        have = merged.setdefault(shown, [])
        have += [w for w in where if w not in have]
    return [f"{shown} ({', '.join(where)})" for shown, where in list(merged.items())[:5]]


# --- what a backend returns -----------------------------------------------------------------

@dataclass
class SaturationTable:
    """p_sat(T) and h_v(T) on a uniform temperature grid, for numba interpolation."""

    T0: float
    dT: float
    p_sat: np.ndarray
    h_v: np.ndarray
    source: str

    @property
    def inv_dT(self) -> float:
        return 1.0 / self.dT

    @property
    def T_max(self) -> float:
        return self.T0 + self.dT * (self.p_sat.size - 1)

    def at(self, T) -> tuple[np.ndarray, np.ndarray]:
        """(p_sat, h_v) at temperatures T (vectorised, for set-up and plots)."""
        T = np.atleast_1d(np.asarray(T, float))
        if T.min() < self.T0 or T.max() > self.T_max:
            raise MaterialError(f"temperature {T.min():.1f}..{T.max():.1f} K is outside the "
                                f"saturation table {self.T0:.1f}..{self.T_max:.1f} K ({self.source})")
        out_p = np.empty_like(T)
        out_h = np.empty_like(T)
        for i, t in enumerate(T):
            out_p[i], out_h[i] = interpolate(self.T0, self.inv_dT, self.p_sat, self.h_v, t)
        return out_p, out_h


@njit(cache=True, inline="always")
def interpolate(T0, inv_dT, p_sat, h_v, T):
    """Linear interpolation on the uniform grid (spacing 1/inv_dT); NaN outside it."""
    s = (T - T0) * inv_dT
    i = int(math.floor(s))
    if i < 0 or i >= p_sat.size - 1:
        if i == p_sat.size - 1 and s == i:
            return p_sat[i], h_v[i]
        return np.nan, np.nan
    w = s - i
    return p_sat[i] + w * (p_sat[i + 1] - p_sat[i]), h_v[i] + w * (h_v[i + 1] - h_v[i])


@njit(cache=True, inline="always")
def vapour_mass_fraction(p_sat, p_ambient, M_v, M_g):
    """Y_s = X_s M_v / ((1 - X_s) M_g + X_s M_v), X_s = p_sat / p_ambient (capped at 1)."""
    X = min(p_sat / p_ambient, 1.0)
    return X * M_v / ((1.0 - X) * M_g + X * M_v)


def clausius_clapeyron(T, h_v: float, M: float, T_B: float, p_ambient: float = P_ATM):
    """The seed's saturation law: p_s = p_ag exp(-(h_v M / R)(1/T - 1/T_B))."""
    T = np.asarray(T, float)
    return p_ambient * np.exp(-(h_v * M / R_GAS) * (1.0 / T - 1.0 / T_B))


@dataclass
class Material:
    """A fluid as one backend resolved it: constants with their sources, and saturation."""

    fluid: str
    state: str
    backend: str
    properties: dict[str, float]
    sources: dict[str, str]
    saturation: SaturationTable | None = None
    vapour_diffusivity: dict[str, tuple[float, str]] = field(default_factory=dict)
    #: property -> why no backend gave it (filled for fluids without a data file)
    missing: dict[str, str] = field(default_factory=dict)


class Backend:
    """A material backend: a name, the fluids it has, and how it resolves one.

    A backend that knows fluids by name (a property library) sets `file_key`, the data-file
    field that names a fluid in it, and overrides `known_fluids`, `by_name` and
    `saturation_temperature`; its fluids then need no data file.
    """

    name = ""
    summary = ""
    file_key: str | None = None

    def available(self) -> tuple[bool, str]:
        """Whether it can run here (its library imports), and why not."""
        return True, ""

    def has(self, fluid: FluidFile) -> bool:
        raise NotImplementedError

    def known_fluids(self) -> list[str]:
        """The fluids it knows by name, without a data file (for listings and close matches)."""
        return []

    def by_name(self, name: str) -> str | None:
        """Its own name for a fluid name or alias (case, '-' and spaces ignored), or None."""
        return None

    def saturation_temperature(self, fluid: FluidFile, p: float) -> float | None:
        """T_sat(p) of the fluid, to decide the state of a fluid without a data file."""
        return None

    def resolve(self, fluid: FluidFile, T_ref: float, p_ref: float, T_grid: np.ndarray,
                fallback: "Backend | None") -> Material:
        raise NotImplementedError


def saturation_grid(T_lo: float, T_hi: float, n: int = 2001) -> np.ndarray:
    return np.linspace(T_lo, T_hi, n)


def table_from(T: np.ndarray, p: np.ndarray, h: np.ndarray, source: str) -> SaturationTable:
    return SaturationTable(float(T[0]), float(T[1] - T[0]), np.ascontiguousarray(p, float),
                           np.ascontiguousarray(h, float), source)


# --- the case section and its resolution into phase properties ------------------------------

class MaterialChoice(BaseModel):
    """One phase's fluid and the backend that supplies it."""

    model_config = ConfigDict(extra="forbid")
    fluid: str = Field(description="fluid name or alias, e.g. n-heptane, isooctane, N2")
    backend: str = Field("table", description="table | coolprop | cantera | a plugin's backend")
    fallback: str = Field("table", description="backend for what `backend` cannot give")
    state: Literal["liquid", "gas"] | None = Field(
        None, description="liquid | gas; default: the data file's, or for a fluid without one, "
                          "liquid if T_ref < T_sat(p_ref)")


class MaterialsSection(BaseModel):
    """`materials:` of a case: phase name -> MaterialChoice, or the pair shorthand."""

    model_config = ConfigDict(extra="allow")
    pair: str | None = Field(None, description="liquid/gas pair, e.g. water/air: phases `liquid` and `gas`")
    backend: str = Field("table", description="backend of the pair shorthand")
    fallback: str = Field("table", description="fallback backend of the pair shorthand")
    T_ref: float = Field(293.15, gt=0, description="reference temperature of constant properties [K]")
    p_ref: float = Field(P_ATM, gt=0, description="ambient pressure [Pa]")
    saturation_range: tuple[float, float] = Field((250.0, 450.0), description="T range of the saturation table [K]")

    def choices(self) -> dict[str, MaterialChoice]:
        out: dict[str, MaterialChoice] = {}
        if self.pair:
            key = next((k for k in pairs() if _key(k) == _key(self.pair)), None)
            if key is None:
                liquid, _, gas = self.pair.partition("/")
                if not gas:
                    raise MaterialError(f"materials.pair {self.pair!r}: write LIQUID/GAS; "
                                        f"known pairs: {', '.join(pairs())}")
                spec = {"liquid": liquid, "gas": gas}
            else:
                spec = pairs()[key]
            for phase, fluid in spec.items():
                out[phase] = MaterialChoice(fluid=fluid, backend=self.backend, fallback=self.fallback)
        for phase, value in (self.__pydantic_extra__ or {}).items():
            try:
                out[phase] = MaterialChoice.model_validate(value)
            except ValidationError as exc:
                first = exc.errors()[0]
                raise MaterialError(f"materials.{phase}.{'.'.join(map(str, first['loc']))}: {first['msg']}") from None
        return out


def resolve_materials(section: MaterialsSection, backends: dict[str, tuple[Backend, str]]) -> dict[str, Material]:
    """Every phase of the section through its backend, with errors that name the fix."""
    T_grid = saturation_grid(*section.saturation_range)
    out = {}
    for phase, choice in section.choices().items():
        where = f"materials.{phase}"
        backend = _backend(backends, choice.backend, f"{where}.backend")
        fallback = _backend(backends, choice.fallback, f"{where}.fallback")
        fluid = find_fluid(choice, backend, backends, section.T_ref, section.p_ref, where,
                           used=(choice.backend, choice.fallback))
        if not backend.has(fluid):
            having = [n for n, (b, _) in backends.items() if b.available()[0] and b.has(fluid)]
            raise MaterialError(f"{where}.backend: {choice.backend} has no fluid {fluid.name!r}; "
                                f"backends that have it: {', '.join(having) or 'none'}")
        helper = fallback if fallback is not backend and fallback.has(fluid) else None
        mat = backend.resolve(fluid, section.T_ref, section.p_ref, T_grid, helper)
        if fluid.name not in fluids():
            _note_missing(mat, backend, helper)
        out[phase] = mat
    return out


def find_fluid(choice: MaterialChoice, backend: Backend, backends: dict[str, tuple[Backend, str]],
               T_ref: float, p_ref: float, where: str, used: tuple[str, ...] | None = None) -> FluidFile:
    """The fluid a phase names: its data file, or one the chosen backend knows by name. `used`:
    the backends the phase reads (its names are filled in for those only, so a case on the
    paper's tables never imports CoolProp or Cantera: 3 s of every start)."""
    known = data_file_name(choice.fluid)
    if known is not None:
        chosen = backends if used is None else {n: backends[n] for n in used if n in backends}
        fluid = _named_in_backends(fluids()[known], chosen)
        if choice.state is not None and choice.state != fluid.state:
            raise MaterialError(f"{where}.state: materials/{known}.yaml describes {known} as a "
                                f"{fluid.state}; its constants hold for that state only")
        return fluid
    own = backend.by_name(choice.fluid) if backend.file_key else None
    if own is None:
        raise MaterialError(f"{where}.fluid: {unknown_fluid_message(choice.fluid, backend, backends)}")
    ids = {b.file_key: b.by_name(choice.fluid) for b, _ in backends.values()
           if b.file_key in FluidFile.model_fields and b.available()[0]}
    state = choice.state or _state_from_saturation(backend, own, ids, T_ref, p_ref, where)
    return FluidFile(name=own, aliases=[choice.fluid], state=state, properties={},
                     **{k: v for k, v in ids.items() if v})


def _named_in_backends(fluid: FluidFile, backends) -> FluidFile:
    """A data file with the backend names it leaves out filled in where a backend knows it."""
    update = {}
    for b, _ in backends.values():
        if b.file_key in FluidFile.model_fields and getattr(fluid, b.file_key) is None and b.available()[0]:
            own = next((o for o in map(b.by_name, (fluid.name, *fluid.aliases)) if o), None)
            if own:
                update[b.file_key] = own
    return fluid.model_copy(update=update) if update else fluid


def _state_from_saturation(backend: Backend, own: str, ids: dict, T_ref: float, p_ref: float,
                           where: str) -> str:
    """Liquid if T_ref < T_sat(p_ref) by the backend's saturation curve, else gas."""
    probe = FluidFile(name=own, state="gas", properties={}, **{k: v for k, v in ids.items() if v})
    T_sat = backend.saturation_temperature(probe, p_ref)
    if T_sat is None:
        raise MaterialError(f"{where}.state: {backend.name} finds no saturation temperature of "
                            f"{own} at {p_ref:g} Pa; set {where}.state to liquid or gas")
    return "liquid" if T_ref < T_sat else "gas"


def unknown_fluid_message(name: str, backend: Backend, backends) -> str:
    """Why `name` is not a fluid of `backend`: who else knows it, or the closest names."""
    others = [n for n, (b, _) in sorted(backends.items()) if b.available()[0] and b.by_name(name)]
    if others:
        return (f"{backend.name} has no fluid {name!r} (no data file materials/{name}.yaml, and "
                f"{backend.name} does not know the name); backends that know it: {', '.join(others)}")
    close = close_matches(name, backends)
    hint = f"close matches: {', '.join(close)}" if close else "no close match"
    return (f"unknown fluid {name!r}: no data file and no backend knows the name; {hint} "
            "(`sphkit materials` lists every fluid)")


def _note_missing(mat: Material, backend: Backend, fallback: Backend | None) -> None:
    """Record the properties a fluid without a data file did not get, and why."""
    for key in EXPECTED[mat.state]:
        if key not in mat.properties and key not in mat.missing:
            via = f" or its fallback {fallback.name}" if fallback else ""
            mat.missing[key] = f"{backend.name}{via} does not give it"


def _backend(backends, name: str, where: str) -> Backend:
    if name not in backends:
        raise MaterialError(f"{where}: unknown backend {name!r}; installed: {', '.join(sorted(backends))}")
    backend = backends[name][0]
    ok, why = backend.available()
    if not ok:
        raise MaterialError(f"{where}: backend {name!r} cannot run here: {why}")
    return backend


def phase_properties_from(materials: dict[str, Material], wanted: set[str],
                          given: dict[str, set[str]] | None = None) -> dict[str, dict[str, float]]:
    """Per-phase property values for the case's `phases`, limited to the names plugins declare.

    A gas phase gets `D_vapour`, the diffusivity of the vapour of the section's liquid. A
    wanted property that no backend gave and the case does not set (`given`: phase -> keys
    written in `phases:`) is an error naming the property and the fix.
    """
    given = given or {}
    liquids = [m for m in materials.values() if m.state == "liquid"]
    out: dict[str, dict[str, float]] = {}
    for phase, mat in materials.items():
        props = {k: v for k, v in mat.properties.items() if k in wanted}
        here = given.get(phase, set())
        lacking = sorted(k for k in mat.missing if k in wanted and k not in here)
        if lacking:
            raise MaterialError(missing_message(phase, mat, lacking))
        if mat.state == "gas" and "D_vapour" in wanted and liquids and "D_vapour" not in here:
            value, source = vapour_diffusivity(phase, mat, liquids[0])
            props["D_vapour"] = value
            mat.sources["D_vapour"] = source
        out[phase] = props
    return out


def missing_message(phase: str, mat: Material, keys: list[str]) -> str:
    """The error for properties no backend gives a fluid without a data file."""
    reasons: dict[str, list[str]] = {}
    for k in keys:
        reasons.setdefault(mat.missing[k], []).append(f"{k} [{PROPERTY_UNITS.get(k, '?')}]")
    what = "; ".join(f"{', '.join(ks)}: {why}" for why, ks in reasons.items())
    sets = ", ".join(f"phases.{phase}.{k}" for k in keys)
    return (f"materials.{phase}: {mat.fluid} ({mat.state}, backend {mat.backend}) has no data file "
            f"and no value for {', '.join(keys)} ({what}); set {sets} in the case, name a fallback "
            f"backend that has the fluid (materials.{phase}.fallback), or add a data file "
            f"materials/{_key(mat.fluid)}.yaml (docs/materials.md)")


def vapour_diffusivity(phase: str, gas: Material, liquid: Material) -> tuple[float, str]:
    """D of the liquid's vapour in the gas, from the gas's data (matched by name), or an error."""
    wanted = _liquid_keys(liquid)
    for other, (value, source) in gas.vapour_diffusivity.items():
        if _key(other) in wanted:
            return value, source
    file = (f"materials/{gas.fluid}.yaml" if gas.fluid in fluids()
            else f"a data file materials/{_key(gas.fluid)}.yaml")
    raise MaterialError(f"materials.{phase}: no vapour diffusivity of {liquid.fluid} in {gas.fluid} "
                        f"(neither a data file nor backend {gas.backend} gives it); set "
                        f"phases.{phase}.D_vapour [m^2/s] in the case, or add {liquid.fluid} under "
                        f"vapour_diffusivity in {file}")


def _liquid_keys(liquid: Material) -> set[str]:
    """Normalised names a liquid goes by: its own, its data file's aliases and backend names."""
    keys = {_key(liquid.fluid)}
    f = fluids().get(liquid.fluid)
    if f is not None:
        keys |= {_key(a) for a in f.aliases}
        keys |= {_key(n) for n in (f.coolprop, f.cantera) if n}
    return keys
