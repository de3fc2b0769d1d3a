"""The `sphkit` command line: run, check, plugins, schema."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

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
    from .runner import OutputExists, run_plan
    case, plan = _load(args)
    out = Path(args.out) if args.out else Path("runs") / case.name
    if not args.quiet:
        print(format_plan(plan), file=sys.stderr)
        print(f"writing to {out}/", file=sys.stderr)
    try:
        res = run_plan(plan, out, overwrite=args.overwrite, quiet=args.quiet)
    except OutputExists as exc:
        print(f"sphkit: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    s = res.summary
    print(f"{s['status']}: {s['steps']} steps, {s['particles']} particles, wall {s['wall_s']:.1f} s "
          f"(compile {s['compile_s']:.1f} s) -> {out}/summary.json")
    for name, m in s["metrics"].items():
        print(f"  {name}: value {m['value']:.5g}, reference {m['reference']:.5g}, "
              f"error {m['error']:.4g} (tolerance {m['tolerance']:.3g})")
    return EXIT_OK if s["status"] in ("completed", "stopped") else EXIT_UNSTABLE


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
    r.set_defaults(func=cmd_run)
    c = with_case(sub.add_parser("check", help="validate a case and print its plan"))
    c.set_defaults(func=cmd_check)
    sub.add_parser("plugins", help="list the physics found and where from").set_defaults(func=cmd_plugins)
    s = sub.add_parser("schema", help="JSON Schema of case files with the installed plugins")
    s.add_argument("--output", "-o", help="write to a file instead of stdout")
    s.set_defaults(func=cmd_schema)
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
