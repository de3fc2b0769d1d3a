"""Pair terms over named relations: the unit of physics a plugin author writes.

A physics declares its pair interactions as `PairTerm`s. Each is a small
``@njit(inline="always")`` function of one pair (a, b) whose *parameter names say what it
reads*; the core generates one loop per pass that evaluates every term of that pass
(`sphkit.loops`), so a plugin never writes the loop, the neighbour iteration, the kernel
evaluation or the relation test::

    @njit(inline="always")
    def volume_continuity(a, b, f, rx, ry, rz, u, m, rho):
        dot = (u[a, 0] - u[b, 0]) * rx + ...
        return rho[a] * m[b] / rho[b] * dot * f

    PairTerm("volume", relation="fluid-fluid", pair=volume_continuity, into=("rate:rho",))

Names a pair function may take:

* the pair: ``a``, ``b`` (particle indices), ``r`` (|r_ab|), ``w`` (W_ab), ``f`` (F_ab =
  W'(r)/r, so grad_a W_ab = f r_ab), ``rx, ry, rz`` (r_ab = x_a - x_b; 0 beyond the run's
  dimension), ``h``, ``dim``;
* any particle field of the run (``u``, ``rho``, ``p``, ``T``, ...) as the whole array;
* any per-phase constant (``rho0``, ``mu``, the ``c`` that continuity provides, ...) as an
  array indexed by phase;
* the term's own ``args``, which its physics returns from ``pair_args(sim)``.

The pair function returns one float per accumulated value: ``into`` names where they go
(``"rate:<field>"``, added to that field's rate after the loop; a vector field takes three
values x, y, z), or, for a term with a ``finish``, ``sums`` says how many there are and they
are handed to ``finish`` as the tuple ``acc``. ``finish(a, acc, ...)`` runs once per particle
of the relation's side after its pairs (also with no pair function: a per-particle term); it
may write the fields listed in ``writes`` at index a, and add to a rate array, which it takes
as ``rate_<field>``.

``only(a, ...) -> bool`` (same names as a finish, without ``acc``) limits the pairs to the
particles a where it is true: elsewhere the pair function is not called and the sums stay 0
(the finish still runs). Where every pair term of a pass has one, particles that none of them
selects skip the neighbour loop altogether (the curvature of a thin interface band: 163 s of a
540 s square-drop run before, when every particle visited its neighbours to add zeros).

Relations (a is the particle whose sums are gathered; pairs beyond the kernel support are
never visited):

====================  ===============================================
``fluid-fluid``       a and b fluid (any phases)
``same-phase``        a and b fluid of one phase
``other-phase``       a and b fluid of different phases
``fluid-wall``        a fluid, b a wall particle
``fluid-any``         a fluid, b anything
``wall-fluid``        a a wall particle, b fluid
``fluid`` / ``wall``  per particle, no pairs (finish only)
====================  ===============================================
"""
from __future__ import annotations

import inspect
from dataclasses import dataclass
from typing import Any, Callable, Literal

#: relation name -> (side of particle a, which neighbours b; None: no pair loop)
RELATIONS: dict[str, tuple[str, str | None]] = {
    "fluid-fluid": ("fluid", "fluid"),
    "same-phase": ("fluid", "same"),
    "other-phase": ("fluid", "other"),
    "fluid-wall": ("fluid", "wall"),
    "fluid-any": ("fluid", "any"),
    "wall-fluid": ("wall", "fluid"),
    "fluid": ("fluid", None),
    "wall": ("wall", None),
}
#: names of the pair itself, supplied by the generated loop
PAIR_NAMES = ("a", "b", "r", "w", "f", "rx", "ry", "rz")
#: run constants supplied by the loop (dim is a compile-time literal)
CONST_NAMES = ("h", "dim")
HOOKS = ("prepare", "rates", "after_step")


@dataclass(frozen=True)
class PairTerm:
    """One interaction of a physics over a relation (see the module docstring)."""

    name: str
    relation: str
    pair: Callable | None = None
    into: tuple[str, ...] = ()
    sums: int = 0
    finish: Callable | None = None
    only: Callable | None = None
    writes: tuple[str, ...] = ()
    args: tuple[str, ...] = ()
    hook: Literal["prepare", "rates", "after_step"] = "rates"
    doc: str = ""

    def __post_init__(self):
        where = f"pair term {self.name!r}"
        if self.relation not in RELATIONS:
            raise ValueError(f"{where}: relation {self.relation!r}; choose one of {sorted(RELATIONS)}")
        if self.hook not in HOOKS:
            raise ValueError(f"{where}: hook {self.hook!r}; choose one of {HOOKS}")
        has_pairs = RELATIONS[self.relation][1] is not None
        if has_pairs and self.pair is None:
            raise ValueError(f"{where}: relation {self.relation!r} needs a pair function")
        if not has_pairs and (self.pair is not None or self.finish is None):
            raise ValueError(f"{where}: a per-particle relation takes a finish function and no pair function")
        if self.pair is not None and self.finish is None and not self.into:
            raise ValueError(f"{where}: say where the pair values go (into=...) or give a finish")
        if self.finish is not None and self.into:
            raise ValueError(f"{where}: with a finish, the pair values go to finish as acc (use sums=N)")
        for target in self.into:
            if not target.startswith("rate:"):
                raise ValueError(f"{where}: into target {target!r} must be 'rate:<field>' (rates only add)")
        if self.only is not None and self.pair is None:
            raise ValueError(f"{where}: `only` selects the particles whose pairs are visited; a per-particle "
                             "term has no pairs (test in its finish instead)")
        for fn in (self.pair, self.finish, self.only):
            if fn is not None:
                _python_function(fn, where)

    @property
    def side(self) -> str:
        return RELATIONS[self.relation][0]

    @property
    def neighbours(self) -> str | None:
        return RELATIONS[self.relation][1]

    def pair_params(self) -> list[str]:
        return parameters(self.pair) if self.pair is not None else []

    def finish_params(self) -> list[str]:
        return parameters(self.finish) if self.finish is not None else []

    def only_params(self) -> list[str]:
        return parameters(self.only) if self.only is not None else []


def _python_function(fn, where: str):
    py = getattr(fn, "py_func", None)
    if py is None or not hasattr(fn, "targetoptions"):
        raise TypeError(f"{where}: {fn!r} is not a numba @njit(inline='always') function")
    if "<locals>" in py.__qualname__ or py.__name__ == "<lambda>":
        raise TypeError(f"{where}: {py.__qualname__} must be defined at module level "
                        "(the generated loop imports it by name)")
    return py


def parameters(fn) -> list[str]:
    """Parameter names of a numba function, in order."""
    return list(inspect.signature(fn.py_func).parameters)


@dataclass(frozen=True)
class BoundTerm:
    """A term with the physics that declared it (its args come from that physics)."""

    plugin: str
    term: PairTerm
    order: int  # position in stage order: the program order of the passes

    @property
    def label(self) -> str:
        return f"{self.plugin}.{self.term.name}"


@dataclass(frozen=True)
class Source:
    """Where the loop takes one named value from."""

    kind: Literal["pair", "const", "acc", "field", "rate", "phase", "arg"]
    name: str
    plugin: str = ""

    @property
    def arg(self) -> str:
        """Argument name of the value in the generated function."""
        if self.kind == "arg":
            return f"A_{self.plugin}__{self.name}"
        return {"field": "F_", "rate": "R_", "phase": "C_"}.get(self.kind, "") + self.name


class Namespace:
    """What a term may read: the run's fields, rates, per-phase constants and its own args."""

    def __init__(self, fields: dict[str, Any], integrated: set[str], phase_constants: set[str],
                 providers: dict[str, list[str]] | None = None, aliases: dict[str, str] | None = None):
        self.fields = fields
        self.integrated = integrated
        self.phase_constants = phase_constants
        self.providers = providers or {}
        #: a field name a term reads -> the field it gets (axisymmetric runs: m -> m_planar)
        self.aliases = aliases or {}

    def resolve(self, bound: BoundTerm, name: str, in_finish: bool) -> Source:
        t = bound.term
        if not in_finish and name in PAIR_NAMES:
            return Source("pair", name)
        if in_finish and name == "a":
            return Source("pair", "a")
        if in_finish and name == "acc" and t.pair is not None:
            return Source("acc", name)
        if name in CONST_NAMES:
            return Source("const", name)
        if name in t.args:
            return Source("arg", name, bound.plugin)
        if name in self.aliases and self.aliases[name] in self.fields:
            return Source("field", self.aliases[name])
        if name in self.fields:
            return Source("field", name)
        if in_finish and name.startswith("rate_") and name[5:] in self.integrated:
            return Source("rate", name[5:])
        if name in self.phase_constants:
            return Source("phase", name)
        fn = t.finish if in_finish else t.pair
        where = "finish" if in_finish else "pair function"
        key = name[5:] if name.startswith("rate_") else name
        who = [p for p in self.providers.get(key, []) if p != bound.plugin]
        if who:
            raise ValueError(
                f"physics.{bound.plugin}: pair term {t.name!r} needs {key!r}, which physics "
                f"{' or '.join(who)} provides, but it is not active in this case; enable it "
                f"(physics.{who[0]}.enabled: true) or disable {bound.plugin}")
        hint = f"; {key!r} is not an integrated field of this run" if name.startswith("rate_") else ""
        raise ValueError(
            f"physics.{bound.plugin}: pair term {t.name!r} ({where} {fn.py_func.__name__}) reads "
            f"{name!r}, which is not a pair quantity, a particle field of this run, a per-phase "
            f"constant, nor one of its args {list(t.args)}{hint}. Fields here: {sorted(self.fields)}; "
            f"per-phase constants: {sorted(self.phase_constants)}")
