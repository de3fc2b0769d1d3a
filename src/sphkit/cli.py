"""The `sphkit` command line: run, check, plugins, materials, schema, sweep."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from .case import CaseError, case_model, load_case
from .plan import format_plan, make_plan
from .plugins import discover

EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT, EXIT_UNSTABLE = 0, 1, 2, 3


def _load(args):
    case, offers, _ = load_case(args.case, args.set or [])
    return case, make_plan(case, offers)


def cmd_check(args) -> int:
    _, plan = _load(args)
    print(format_plan(plan))
    return EXIT_OK


def cmd_run(args) -> int:
    from .checkpoint import CheckpointError
    from .runner import OutputExists, run_plan
    case, plan = _load(args)
    out = Path(args.resume or args.out or Path("runs") / case.name)
    if not args.quiet:
        print(format_plan(plan), file=sys.stderr)
        print(f"writing to {out}/", file=sys.stderr)
    try:
        res = run_plan(plan, out, overwrite=args.overwrite, quiet=args.quiet, resume=bool(args.resume))
    except (OutputExists, CheckpointError) as exc:
        print(f"sphkit: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:  # a failure during the run: its directory is marked failed
        print(f"sphkit: the run failed: {type(exc).__name__}: {exc}; {out}/summary.json marks it "
              "failed, and running the same command again replaces it", file=sys.stderr)
        return EXIT_FAIL
    s = res.summary
    print(f"{s['status']}: {s['steps']} steps, {s['particles']} particles, wall {s['wall_s']:.1f} s "
          f"(compile {s['compile_s']:.1f} s) -> {out}/summary.json")
    for name, m in s["metrics"].items():
        print(f"  {name}: " + ", ".join(f"{k} {_number(m.get(k))}" for k in ("value", "reference", "error"))
              + f" (tolerance {_number(m.get('tolerance'))})")
    return EXIT_OK if s["status"] in ("completed", "stopped") else EXIT_UNSTABLE


def _number(v) -> str:
    """A metric entry for the console: numbers to 5 digits, none as '-'."""
    return "-" if v is None else f"{v:.5g}" if isinstance(v, (int, float)) else str(v)


def cmd_plugins(args) -> int:
    _, offers = discover()
    print(f"{len(offers)} physics found (entry-point group 'sphkit'):")
    for name, o in sorted(offers.items()):
        print(f"  {o.cls.section}.{name:<18} stage {o.cls.stage:<11} {o.cls.summary}")
        print(f"      from {o.source}")
    return EXIT_OK


def cmd_schema(args) -> int:
    _, offers = discover()
    schema = case_model(offers).model_json_schema()
    schema["title"] = "sphkit case"
    text = json.dumps(schema, indent=2)
    if args.output:
        Path(args.output).write_text(text + "\n")
    else:
        print(text)
    return EXIT_OK


def _backends():
    from .materials import fluids
    from .plugins import material_backends
    pm, _ = discover()
    return material_backends(pm), fluids()


def _wrapped(names: list[str], indent: int = 10, width: int = 96) -> str:
    """Names joined by commas, wrapped under an indent (the by-name listings are long)."""
    import textwrap
    return textwrap.fill(", ".join(names), width=width, initial_indent=" " * indent,
                         subsequent_indent=" " * indent)


def _list_backends(backends, known) -> int:
    """What `sphkit materials` prints: each backend, its data-file fluids and those it knows by name."""
    print(f"data files (materials/): {', '.join(known)}")
    print("material backends (hook sphkit_material_backends):")
    for name, (b, source) in sorted(backends.items()):
        ok, why = b.available()
        state = "" if ok else f"  [unavailable: {why}]"
        print(f"  {name:<9} {b.summary}{state}\n      from {source}")
        if not ok:
            continue
        have = [f for f, ff in known.items() if b.has(ff)]
        print(f"      data-file fluids: {', '.join(have) or 'none'}")
        by_name = b.known_fluids()
        if by_name:
            print(f"      by name, no data file needed ({len(by_name)}):\n{_wrapped(by_name)}")
    return EXIT_OK


def _show_backends(fluid: str, backends, known) -> list[str]:
    """Backends that have a fluid: by its data file, or by name."""
    from .materials import _named_in_backends, data_file_name
    file = data_file_name(fluid)
    out = []
    for name, (b, _) in sorted(backends.items()):
        if not b.available()[0]:
            continue
        if file is not None and b.has(_named_in_backends(known[file], backends)):
            out.append(name)
        elif file is None and b.file_key and b.by_name(fluid):
            out.append(name)
    return out


def cmd_materials(args) -> int:
    from .materials import MaterialError, MaterialsSection, close_matches, data_file_name, resolve_materials
    backends, known = _backends()
    if args.action is None:
        return _list_backends(backends, known)
    if args.action != "show" or not args.fluid:
        print("sphkit: usage: sphkit materials [show FLUID [--backend B ...] [--state S] [--plot FILE.png]]",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    fluid = data_file_name(args.fluid) or args.fluid
    chosen = args.backend or _show_backends(args.fluid, backends, known)
    if not chosen:
        close = ", ".join(close_matches(args.fluid, backends)) or "none"
        print(f"sphkit: unknown fluid {args.fluid!r}: no data file and no backend knows the name; "
              f"close matches: {close}", file=sys.stderr)
        return EXIT_BAD_INPUT
    curves = {}
    for name in chosen:
        phase = {"fluid": fluid, "backend": name}
        if args.state:
            phase["state"] = args.state
        section = MaterialsSection.model_validate({"phase": phase, "saturation_range": tuple(args.range)})
        try:
            mat = resolve_materials(section, backends)["phase"]
        except MaterialError as exc:
            print(f"sphkit: {str(exc).replace('materials.phase.', '')}", file=sys.stderr)
            return EXIT_BAD_INPUT
        _print_material(mat, name)
        if mat.saturation is not None:
            curves[name] = mat.saturation
    if args.plot and curves:
        from .output.pictures import saturation_plot
        saturation_plot(Path(args.plot), mat.fluid, curves)
        print(f"wrote {args.plot}")
    return EXIT_OK


def _print_material(mat, backend: str) -> None:
    """One resolved fluid: constants with sources, what is missing, a few saturation points."""
    print(f"{mat.fluid} ({mat.state}) from backend {backend}:")
    for key, value in mat.properties.items():
        print(f"  {key:<6} = {value:<12.6g} {mat.sources[key]}")
    for key, why in mat.missing.items():
        print(f"  {key:<6}   missing: {why} (set phases.<phase>.{key} in a case)")
    for other, (value, src) in mat.vapour_diffusivity.items():
        print(f"  D_vapour[{other}] = {value:g} m^2/s  {src}")
    if mat.saturation is not None:
        sat = mat.saturation
        T = np.linspace(max(sat.T0, 280.0), min(sat.T_max, 380.0), 6)
        p, h = sat.at(T)
        print("  saturation curve:  T [K]   p_sat [Pa]   h_v [J/kg]")
        for t, pp, hh in zip(T, p, h):
            print(f"                   {t:7.2f}  {pp:11.5g}  {hh:11.5g}")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="sphkit", description="SPH of evaporating multiphase flows")
    sub = p.add_subparsers(dest="command", required=True)

    def with_case(sp):
        sp.add_argument("case", help="case YAML file")
        sp.add_argument("--set", action="append", metavar="KEY=VALUE",
                        help="override a case field, e.g. --set resolution.nx=50 (repeatable)")
        return sp

    r = with_case(sub.add_parser("run", help="run a case"))
    r.add_argument("--out", help="output directory (default runs/<case name>)")
    r.add_argument("--overwrite", action="store_true", help="replace an existing output directory")
    r.add_argument("--quiet", action="store_true", help="no plan or progress lines")
    r.add_argument("--resume", metavar="DIR", help="continue the run in DIR from its last checkpoint "
                                                   "(the same case and --set overrides)")
    r.set_defaults(func=cmd_run)
    c = with_case(sub.add_parser("check", help="validate a case and print its plan"))
    c.set_defaults(func=cmd_check)
    sub.add_parser("plugins", help="list the physics found and where from").set_defaults(func=cmd_plugins)
    m = sub.add_parser("materials", help="list material backends, or show a fluid")
    m.add_argument("action", nargs="?", choices=["show"], help="show FLUID")
    m.add_argument("fluid", nargs="?", help="fluid name or alias: a data file's, or one a backend knows")
    m.add_argument("--backend", action="append", help="backend(s) to show (default: all that have it)")
    m.add_argument("--state", choices=["liquid", "gas"],
                   help="state of a fluid without a data file (default: liquid if T_ref < T_sat(p_ref))")
    m.add_argument("--plot", help="PNG file: p_sat(T) of the chosen backends on one figure")
    m.add_argument("--range", nargs=2, type=float, default=[250.0, 450.0], metavar=("T_LO", "T_HI"),
                   help="saturation table range [K]")
    m.set_defaults(func=cmd_materials)
    s = sub.add_parser("schema", help="JSON Schema of case files with the installed plugins")
    s.add_argument("--output", "-o", help="write to a file instead of stdout")
    s.set_defaults(func=cmd_schema)
    from .sweep.cli import add_parser as add_sweep
    add_sweep(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except CaseError as exc:
        print(f"sphkit: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ValueError as exc:  # a plugin's setup found an unusable parameter
        print(f"sphkit: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
