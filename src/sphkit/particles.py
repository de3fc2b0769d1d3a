"""Structure-of-arrays particle storage with fields declared by the active plugins."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit


@dataclass(frozen=True)
class Field:
    """A per-particle array a plugin needs.

    components: 1 for a scalar, "dim" for a vector of the run's dimension, or an int.
    integrated: the integrator advances it with the rate array `particles.rate(name)`.
    keep_2d: an int number of components keeps the shape (n, components) even when it is 1
    (a per-phase table with one phase).
    """

    name: str
    dtype: str = "float64"
    components: int | str = 1
    default: float = 0.0
    integrated: bool = False
    doc: str = ""
    keep_2d: bool = False

    def shape(self, n: int, dim: int) -> tuple[int, ...]:
        if self.components == "dim":
            return (n, dim)  # vectors stay 2D arrays, also in 1D
        c = int(self.components)
        return (n,) if c == 1 and not self.keep_2d else (n, c)


#: Fields every run has; everything else is declared by plugins.
CORE_FIELDS = (
    Field("x", components="dim", integrated=True, doc="position [m]"),
    Field("u", components="dim", doc="velocity [m/s]"),
    Field("m", doc="mass [kg]"),
    Field("rho", doc="density [kg/m^3]"),
    Field("phase", dtype="int32", doc="index into the phase table"),
    Field("mobile", dtype="int8", default=1, doc="1: moves with the flow; 0: fixed (walls)"),
    Field("id", dtype="int64", doc="particle identity, stable under reordering"),
)


@njit(cache=True)
def _permute_rows(a, perm, scratch):
    n = perm.size
    for i in range(n):
        scratch[i] = a[perm[i]]
    for i in range(n):
        a[i] = scratch[i]


class Particles:
    """One contiguous numpy array per field; rates live beside integrated fields."""

    def __init__(self, dim: int, n: int, fields: list[Field]):
        self.dim = dim
        self.n = n
        self.fields: dict[str, Field] = {}
        self.arrays: dict[str, np.ndarray] = {}
        self.rates: dict[str, np.ndarray] = {}
        self._scratch: dict[tuple, np.ndarray] = {}
        for f in list(CORE_FIELDS) + list(fields):
            self.add_field(f)

    def add_field(self, f: Field) -> None:
        """Allocate a field (idempotent when the same field is declared twice)."""
        if f.name in self.fields:
            old = self.fields[f.name]
            if old.shape(1, self.dim) != f.shape(1, self.dim) or old.dtype != f.dtype:
                raise ValueError(f"field {f.name!r} declared twice with different shapes/dtypes")
            if f.integrated and f.name not in self.rates:
                self.fields[f.name] = f
                self.rates[f.name] = np.zeros(f.shape(self.n, self.dim))
            return
        self.fields[f.name] = f
        self.arrays[f.name] = np.full(f.shape(self.n, self.dim), f.default, dtype=f.dtype)
        if f.integrated:
            self.rates[f.name] = np.zeros(f.shape(self.n, self.dim))

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.arrays[name]
        except KeyError:
            raise KeyError(f"no particle field {name!r}; allocated: {sorted(self.arrays)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.arrays

    def rate(self, name: str) -> np.ndarray:
        """The time-derivative array of an integrated field."""
        return self.rates[name]

    def zero_rates(self) -> None:
        for r in self.rates.values():
            r.fill(0.0)

    def reorder(self, perm: np.ndarray) -> None:
        """Apply a permutation to every array in place (locality after a cell sort)."""
        for store in (self.arrays, self.rates):
            for a in store.values():
                key = (a.dtype.str, a.shape)
                buf = self._scratch.get(key)
                if buf is None:  # one buffer per shape and dtype, kept for later reorders
                    buf = self._scratch[key] = np.empty_like(a)
                _permute_rows(a, perm, buf)

    def resize(self, keep: np.ndarray, new: dict[str, np.ndarray] | None = None) -> None:
        """Keep the particles where `keep` is True and append `new` rows (split/merge)."""
        add = 0 if not new else len(next(iter(new.values())))
        for store, is_rate in ((self.arrays, False), (self.rates, True)):
            for name, a in list(store.items()):
                kept = a[keep]
                if add:
                    f = self.fields[name]
                    extra = new.get(name) if not is_rate else None
                    if extra is None:
                        extra = np.full((add,) + a.shape[1:], 0.0 if is_rate else f.default,
                                        dtype=a.dtype)
                    kept = np.concatenate([kept, np.asarray(extra, dtype=a.dtype)])
                store[name] = np.ascontiguousarray(kept)
        self.n = int(keep.sum()) + add

    def nbytes(self) -> int:
        return sum(a.nbytes for a in self.arrays.values()) + sum(a.nbytes for a in self.rates.values())
