"""Materials: fluid data files, swappable backends, and the saturation table the kernels read.

Every backend hands the simulation the same thing: constant per-phase properties, each with
the name of what supplied it, and a `SaturationTable` (T -> p_sat, h_v on a uniform grid)
that numba code interpolates in a few arithmetic operations. CoolProp and Cantera are only
called here, at set-up, never inside the time loop.
"""
from __future__ import annotations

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


def canonical(name: str) -> str:
    """Resolve a fluid name or alias (case, '-' and spaces ignored) to its canonical name."""
    wanted = _key(name)
    for f in fluids().values():
        if wanted in {_key(f.name), *(_key(a) for a in f.aliases)}:
            return f.name
    raise MaterialError(f"unknown fluid {name!r}; known: {', '.join(sorted(fluids()))}")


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
            out_p[i], out_h[i] = interpolate(self.T0, self.dT, self.p_sat, self.h_v, t)
        return out_p, out_h


@njit(cache=True, inline="always")
def interpolate(T0, dT, p_sat, h_v, T):
    """Linear interpolation on the uniform grid; NaN outside it (the caller reports)."""
    s = (T - T0) / dT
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


class Backend:
    """A material backend: a name, the fluids it has, and how it resolves one."""

    name = ""
    summary = ""

    def available(self) -> tuple[bool, str]:
        """Whether it can run here (its library imports), and why not."""
        return True, ""

    def has(self, fluid: FluidFile) -> bool:
        raise NotImplementedError

    def resolve(self, fluid: FluidFile, T_ref: float, p_ref: float, T_grid: np.ndarray,
                fallback: "Backend | None") -> Material:
        raise NotImplementedError


def saturation_grid(T_lo: float, T_hi: float, n: int = 2001) -> np.ndarray:
    return np.linspace(T_lo, T_hi, n)


def table_from(T: np.ndarray, p: np.ndarray, h: np.ndarray, source: str) -> SaturationTable:
    return SaturationTable(float(T[0]), float(T[1] - T[0]), np.ascontiguousarray(p, float),
                           np.ascontiguousarray(h, float), source)
