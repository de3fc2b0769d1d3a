"""The core writes the loops: pair terms of the active physics fused into generated passes.

For each hook (prepare, rates, after_step) the terms of all active physics are ordered by
stage and layered into passes: a term goes into a later pass than any earlier term that writes
what it reads, reads what it writes, or writes what it writes (program order = stage order).
Each pass is one ``prange`` over particles that visits each particle's neighbours once,
computes r_ab, W and F on the fly (no stored pair geometry to stream), tests the relation and
calls every term of the pass: one parallel region and one read of the pair list for what were
several hand-written loops.

The pass is written as a small Python module into the cache directory (``$SPHKIT_CACHE_DIR``,
default ``~/.cache/sphkit/loops``) and compiled with ``numba.njit(parallel=True,
cache=True)``: a module's name is the hash of its text and of the source files of the term
functions it imports, so numba's cache keeps it between runs and any edit of a term compiles
anew. (A term function handed to one generic loop as an argument would recompile in every
new process, 0.6-0.9 s per loop, measured.)
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numba

from .terms import BoundTerm, Namespace, Source

def cache_dir() -> Path:
    base = os.environ.get("SPHKIT_CACHE_DIR")
    if base:
        return Path(base)
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(xdg) / "sphkit" / "loops"


@dataclass
class TermUse:
    """A term with every name it reads resolved, and what it writes."""

    bound: BoundTerm
    pair_sources: list[Source]
    finish_sources: list[Source]
    only_sources: list[Source]
    reads: set[str]
    writes: set[str]       # fields assigned (by finish)
    adds: set[str]         # "rate:<field>" added to (commutative: no ordering between adders)
    widths: list[tuple[str, int]]  # into target -> number of values


def resolve(bound: BoundTerm, ns: Namespace, field_width) -> TermUse:
    t = bound.term
    ps = [ns.resolve(bound, name, False) for name in t.pair_params()]
    fs = [ns.resolve(bound, name, True) for name in t.finish_params()]
    os_ = [ns.resolve(bound, name, True) for name in t.only_params()]
    if any(s.kind in ("acc", "rate") for s in os_):
        raise ValueError(f"physics.{bound.plugin}: pair term {t.name!r}: its `only` reads particle fields, "
                         "constants and args, not acc or a rate")
    reads = {s.name for s in ps + fs + os_ if s.kind in ("field", "phase")}
    if t.pair is not None:  # the loop itself reads positions, phases and mobility
        reads |= {"x", "mobile", "phase"}
    writes, adds = set(), set()
    for wname in t.writes:
        if wname.startswith("rate:"):
            adds.add(wname)
        elif wname in ns.fields:
            writes.add(wname)
        else:
            raise ValueError(f"physics.{bound.plugin}: pair term {t.name!r} writes {wname!r}, "
                             f"which is not a particle field of this run")
    for s in fs:
        if s.kind == "rate" and f"rate:{s.name}" not in adds:
            raise ValueError(f"physics.{bound.plugin}: pair term {t.name!r} takes rate_{s.name} "
                             f"but does not declare writes=('rate:{s.name}', ...)")
    widths = []
    for target in t.into:
        name = target[5:]
        if name not in ns.integrated:
            raise ValueError(f"physics.{bound.plugin}: pair term {t.name!r} adds to {target!r}, "
                             f"but {name!r} is not an integrated field of this run")
        adds.add(target)
        widths.append((name, field_width(name)))
    return TermUse(bound, ps, fs, os_, reads, writes, adds, widths)


def layer(uses: list[TermUse]) -> list[list[TermUse]]:
    """Passes in program order: a term runs after every earlier term it conflicts with."""
    level: list[int] = []
    for j, u in enumerate(uses):
        lv = 0
        for i in range(j):
            v = uses[i]
            if (v.writes & u.reads) or (v.reads & u.writes) or (v.writes & u.writes) \
                    or (v.adds & u.reads) or (v.reads & u.adds):
                lv = max(lv, level[i] + 1)
        level.append(lv)
    passes: list[list[TermUse]] = [[] for _ in range(max(level) + 1)] if level else []
    for lv, u in zip(level, uses):
        passes[lv].append(u)
    return passes


# ------------------------------------------------------------------------------ code writer

def _expr(s: Source, dim: int, acc: str) -> str:
    if s.kind == "pair":
        return s.name
    if s.kind == "const":
        return str(dim) if s.name == "dim" else s.name
    if s.kind == "acc":
        return acc
    return s.arg


def generate(uses: list[TermUse], dim: int, kernel: int, periodic: tuple[bool, ...],
             label: str) -> tuple[str, list[Source], list[str]]:
    """Source text of one pass, the value sources of its arguments, and the modules it imports."""
    imports: dict[tuple[str, str], str] = {}

    def alias(fn) -> str:
        py = fn.py_func
        key = (py.__module__, py.__qualname__)
        if key not in imports:
            imports[key] = f"T{len(imports)}_{py.__name__}"
        return imports[key]

    args: dict[str, Source] = {}
    for u in uses:
        for s in u.pair_sources + u.finish_sources + u.only_sources:
            if s.kind in ("field", "rate", "phase", "arg"):
                args.setdefault(s.arg, s)
        for name, _ in u.widths:
            s = Source("rate", name)
            args.setdefault(s.arg, s)
    fixed = ["F_mobile", "F_phase"]
    for name in fixed:
        args.pop(name, None)
    arg_names = sorted(args)
    I1, I2, I3 = (" " * (4 * k) for k in range(1, 4))
    lines: list[str] = []
    body: list[str] = []

    def acc_names(j: int, u: TermUse, side: str) -> list[str]:
        if u.widths:
            out = []
            for name, width in u.widths:
                out += [f"S_{side}_{name}_{c}" for c in range(width)]
            return out
        return [f"P{j}_{c}" for c in range(u.bound.term.sums)]

    # accumulators: shared per (side, rate target) for `into` terms, private for finish terms
    all_accs: list[str] = []
    for j, u in enumerate(uses):
        for nm in acc_names(j, u, u.bound.term.side):
            if nm not in all_accs:
                all_accs.append(nm)

    def call_pair(j: int, u: TermUse, indent: str) -> list[str]:
        fn = alias(u.bound.term.pair)
        exprs = ", ".join(_expr(s, dim, "") for s in u.pair_sources)
        names = acc_names(j, u, u.bound.term.side)
        used = _used_components(u, dim)
        out = [f"{indent}# {u.bound.label} ({u.bound.term.relation})"]
        if u.bound.term.only is not None:
            out.append(f"{indent}if G{j}:")
            indent += "    "
        if len(names) == 1:
            out.append(f"{indent}{names[0]} += {fn}({exprs})")
        else:
            out.append(f"{indent}v = {fn}({exprs})")
            for c, nm in enumerate(names):
                if c in used:
                    out.append(f"{indent}{nm} += v[{c}]")
        return out

    def side_block(side: str, indent: str) -> list[str]:
        side_uses = [(j, u) for j, u in enumerate(uses) if u.bound.term.side == side]
        if not side_uses:
            return []
        out: list[str] = []
        by_kind: dict[str, list] = {}
        for j, u in side_uses:
            if u.bound.term.neighbours is not None:
                by_kind.setdefault(u.bound.term.neighbours, []).append((j, u))
        if by_kind:
            paired = [(j, u) for j, u in side_uses if u.bound.term.neighbours is not None]
            for j, u in paired:
                if u.bound.term.only is not None:
                    exprs = ", ".join(_expr(s, dim, "") for s in u.only_sources)
                    out.append(f"{indent}G{j} = {alias(u.bound.term.only)}({exprs})")
            if all(u.bound.term.only is not None for _, u in paired):  # none selected: no neighbour loop
                out.append(f"{indent}if {' or '.join(f'G{j}' for j, _ in paired)}:")
                li = indent + "    "
            else:
                li = indent
            i2, i3 = li + "    ", li + "        "
            out.append(f"{li}for k in range(offsets[a], offsets[a + 1]):")
            out.append(f"{i2}b = idx[k]")
            comps = ["rx", "ry", "rz"]
            for d in range(3):
                if d < dim:
                    out.append(f"{i2}{comps[d]} = x[a, {d}] - x[b, {d}]")
                    if periodic[d]:
                        out.append(f"{i2}if {comps[d]} > 0.5 * box[{d}]:")
                        out.append(f"{i3}{comps[d]} -= box[{d}]")
                        out.append(f"{i2}elif {comps[d]} < -0.5 * box[{d}]:")
                        out.append(f"{i3}{comps[d]} += box[{d}]")
                else:
                    out.append(f"{i2}{comps[d]} = 0.0")
            r2 = " + ".join(f"{comps[d]} * {comps[d]}" for d in range(dim))
            out.append(f"{i2}r2 = {r2}")
            out.append(f"{i2}if r2 >= support2:")
            out.append(f"{i3}continue")
            out.append(f"{i2}r = np.sqrt(r2)")
            out.append(f"{i2}w, f = w_and_f_pair(r, {kernel}, {dim}, sk, inv_h)")
            fluid_terms = by_kind.get("fluid", [])
            same = by_kind.get("same", [])
            other = by_kind.get("other", [])
            wall = by_kind.get("wall", [])
            if fluid_terms or same or other or wall:
                out.append(f"{i2}if F_mobile[b] != 0:")
                for j, u in fluid_terms:
                    out += call_pair(j, u, i3)
                if same or other:
                    out.append(f"{i3}if F_phase[b] == F_phase[a]:")
                    for j, u in same:
                        out += call_pair(j, u, i3 + "    ")
                    if not same:
                        out.append(f"{i3}    pass")
                    if other:
                        out.append(f"{i3}else:")
                        for j, u in other:
                            out += call_pair(j, u, i3 + "    ")
                if not (fluid_terms or same or other):
                    out.append(f"{i3}pass")
                if wall:
                    out.append(f"{i2}else:")
                    for j, u in wall:
                        out += call_pair(j, u, i3)
            for j, u in by_kind.get("any", []):
                out += call_pair(j, u, i2)
        # into targets: added once per particle after its pairs
        done: set[str] = set()
        for j, u in side_uses:
            for name, width in u.widths:
                if name in done:
                    continue
                done.add(name)
                for c in range(width):
                    if c in _used_components(u, dim, name):
                        tgt = f"R_{name}[a, {c}]" if width > 1 else f"R_{name}[a]"
                        out.append(f"{indent}{tgt} += S_{side}_{name}_{c}")
        for j, u in side_uses:
            t = u.bound.term
            if t.finish is None:
                continue
            fn = alias(t.finish)
            acc = "(" + ", ".join(f"P{j}_{c}" for c in range(t.sums)) + ("," if t.sums == 1 else "") + ")"
            exprs = ", ".join(_expr(s, dim, acc) for s in u.finish_sources)
            out.append(f"{indent}{fn}({exprs})  # {u.bound.label} finish")
        return out

    fluid_block = side_block("fluid", I3)
    wall_block = side_block("wall", I3)
    # a pass with no pairs (an equation of state) is too cheap for a parallel region
    parallel = any(u.bound.term.neighbours is not None for u in uses)
    body.append(f"{I1}sk = sigma({kernel}, {dim}, h)")
    body.append(f"{I1}inv_h = 1.0 / h")
    body.append(f"{I1}for a in {'prange' if parallel else 'range'}(n):")
    for nm in all_accs:
        body.append(f"{I2}{nm} = 0.0")
    # a is fluid (1) or wall (0); an axisymmetric run's mirror particles (2) are never a:
    # they take their originals' values between the passes (sphkit.axisymmetric)
    if fluid_block and wall_block:
        body.append(f"{I2}if F_mobile[a] == 1:")
        body += fluid_block
        body.append(f"{I2}elif F_mobile[a] == 0:")
        body += wall_block
    elif fluid_block:
        body.append(f"{I2}if F_mobile[a] == 1:")
        body += fluid_block
    else:
        body.append(f"{I2}if F_mobile[a] == 0:")
        body += wall_block

    lines.append(f'"""Generated by sphkit.loops: pass {label}. Do not edit; delete to recompile."""')
    lines.append("# terms: " + ", ".join(u.bound.label for u in uses))
    lines.append("import numpy as np")
    lines.append("from numba import njit, prange")
    lines.append("from sphkit.kernels import sigma, w_and_f_pair")
    for (mod, qual), al in sorted(imports.items(), key=lambda kv: kv[1]):
        lines.append(f"from {mod} import {qual} as {al}")
    lines.append("")
    lines.append("")
    lines.append("@njit(parallel=True, cache=True)" if parallel else "@njit(cache=True)")
    sig = ", ".join(["n", "offsets", "idx", "x", "box", "h", "support2", *fixed, *arg_names])
    lines.append(f"def run({sig}):")
    lines += body
    lines.append("")
    modules = sorted({mod for mod, _ in imports})
    return "\n".join(lines), [args[nm] for nm in arg_names], modules


def _used_components(u: TermUse, dim: int, only: str | None = None) -> set[int]:
    """Indices of the returned values that the loop keeps (vector parts beyond dim dropped)."""
    if not u.widths:
        return set(range(u.bound.term.sums))
    used, off = set(), 0
    for name, width in u.widths:
        for c in range(width):
            if width == 1 or c < dim:
                if only is None:
                    used.add(off + c)
                elif name == only:
                    used.add(c)
        off += width
    return used


def _write_module(name: str, source: str) -> Path:
    """The module file in the cache folder, written once (write, then rename: concurrent runs
    never see half a file); an unwritable cache folder falls back to one in the temp folder."""
    import tempfile
    for folder in (cache_dir(), Path(tempfile.gettempdir()) / f"sphkit-loops-{os.getuid()}"):
        try:
            folder.mkdir(parents=True, exist_ok=True)
            path = folder / f"{name}.py"
            if not path.exists():
                tmp = folder / f".{name}.{os.getpid()}.tmp"
                tmp.write_text(source)
                os.replace(tmp, path)
            return path
        except OSError:
            continue
    raise OSError(f"cannot write the generated loop {name}.py: set SPHKIT_CACHE_DIR to a writable folder")


def load(source: str, modules: list[str]):
    """Write the pass module under a name hashed from its text and its terms' sources; import it."""
    digest = hashlib.sha256(source.encode())
    digest.update(numba.__version__.encode())
    for mod in modules:
        m = sys.modules.get(mod)
        path = getattr(m, "__file__", None)
        if path and os.path.exists(path):
            digest.update(Path(path).read_bytes())
    import sphkit.kernels as kernels_module
    digest.update(Path(kernels_module.__file__).read_bytes())
    name = f"sphkit_loop_{digest.hexdigest()[:20]}"
    if name in sys.modules:
        return sys.modules[name].run
    path = _write_module(name, source)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module.run


def integrator_update(fields: list[tuple[str, int]]):
    """A generated parallel loop out = base + dt * rate over all integrated fields at once
    (mobile particles; fixed ones keep base): one parallel region per update instead of one
    per field. (A typed list of the arrays instead cost 1 ms per call on 960 particles: every
    item access inside the loop touches the arrays' reference counts from both threads.)"""
    args, body = [], []
    for j, (name, comps) in enumerate(fields):
        o, b, r = f"o{j}", f"b{j}", f"r{j}"
        args += [o, b, r]
        body.append(f"        # {name}")
        for c in range(comps):
            body.append(f"        {o}[i, {c}] = {b}[i, {c}] + dt * {r}[i, {c}] if m else {b}[i, {c}]")
    text = "\n".join([
        '"""Generated by sphkit.loops: integrator update of ' + ", ".join(n for n, _ in fields) + '."""',
        "from numba import njit, prange", "", "",
        "@njit(parallel=True, cache=True)",
        f"def run(dt, mobile, {', '.join(args)}):",
        "    for i in prange(mobile.size):",
        "        m = mobile[i] != 0",
        *body, ""])
    return load(text, [])


@dataclass
class CompiledPass:
    """One generated pass bound to the values it reads."""

    hook: str
    index: int
    uses: list[TermUse]
    function: Any
    sources: list[Source]
    source_text: str
    seconds: float = 0.0
    calls: int = 0

    @property
    def label(self) -> str:
        return f"{self.hook}#{self.index + 1}"

    @property
    def terms(self) -> list[str]:
        return [u.bound.label for u in self.uses]

    @property
    def field_names(self) -> list[str]:
        """The particle fields this pass reads or writes (and the ones every pair loop reads)."""
        return sorted({s.name for s in self.sources if s.kind == "field"} | {"x", "phase"})

    def __call__(self, sim, plugin_args: dict[str, dict[str, Any]]) -> None:
        P, nb = sim.particles, sim.nbrs
        values = []
        for s in self.sources:
            if s.kind == "field":
                values.append(P[s.name])
            elif s.kind == "rate":
                values.append(P.rate(s.name))
            elif s.kind == "phase":
                values.append(sim.phases[s.name])
            else:
                try:
                    values.append(plugin_args[s.plugin][s.name])
                except KeyError:
                    raise ValueError(f"physics.{s.plugin}: pair_args() did not return {s.name!r}, "
                                     f"which its pair terms take") from None
        t0 = time.perf_counter()
        self.function(P.n, nb.offsets, nb.idx, P["x"], nb.box, sim.h, nb.support ** 2,
                      P["mobile"], P["phase"], *values)
        self.seconds += time.perf_counter() - t0
        self.calls += 1


@dataclass
class Loops:
    """All generated passes of one simulation, by hook."""

    passes: dict[str, list[CompiledPass]] = field(default_factory=dict)

    def run(self, hook: str, sim, plugin_args, before=None) -> None:
        """Every pass of a hook in order; `before(pass)` runs ahead of each (the axisymmetric
        mirror particles take their originals' values there)."""
        for p in self.passes.get(hook, ()):
            if before is not None:
                before(p)
            p(sim, plugin_args)

    def has(self, hook: str) -> bool:
        return bool(self.passes.get(hook))

    def describe(self) -> list[str]:
        out = []
        for hook, ps in self.passes.items():
            for p in ps:
                out.append(f"{p.label}: " + ", ".join(p.terms))
        return out


def build_loops(bound: list[BoundTerm], ns: Namespace, field_width, dim: int, kernel: int,
                periodic: tuple[bool, ...], compile: bool = True) -> tuple[Loops, list[tuple[str, list[TermUse]]]]:
    """Resolve, layer and (if compile) generate and load the passes of every hook."""
    per3 = tuple(bool(p) for p in periodic) + (False,) * (3 - len(periodic))
    loops = Loops()
    layout = []
    for hook in ("prepare", "rates", "after_step"):
        uses = [resolve(b, ns, field_width) for b in sorted(bound, key=lambda b: b.order)
                if b.term.hook == hook]
        if not uses:
            continue
        compiled = []
        for i, group in enumerate(layer(uses)):
            layout.append((f"{hook}#{i + 1}", group))
            if compile:
                text, sources, modules = generate(group, dim, kernel, per3, f"{hook}#{i + 1}")
                fn = load(text, modules)
                compiled.append(CompiledPass(hook, i, group, fn, sources, text))
        loops.passes[hook] = compiled
    return loops, layout
