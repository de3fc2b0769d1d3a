"""`sphkit sweep SWEEP.yaml`: validate every point, run the unfinished ones on Dask, write the
table and plots. Exit 0: every point finished; 2: invalid sweep or point (nothing run);
3: some points failed or went unstable (the table says which); 1: Dask could not run it."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT, EXIT_SOME_FAILED = 0, 1, 2, 3


def add_parser(sub) -> None:
    s = sub.add_parser("sweep", help="run a parameter sweep on Dask (a LocalCluster or a scheduler)")
    s.add_argument("sweep", help="sweep YAML file (base case, set, grid and/or points)")
    s.add_argument("--out", help="output directory (default runs/sweeps/<sweep name>)")
    s.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler, e.g. tcp://host:8786 "
                                                           "(default: a LocalCluster on this machine)")
    s.add_argument("--workers", type=int, default=1, help="LocalCluster worker processes (default 1)")
    s.add_argument("--threads", type=int, default=1, help="numba threads per point (default 1)")
    s.add_argument("--retry-failed", action="store_true", help="rerun points whose run failed or went unstable")
    s.add_argument("--check", action="store_true", help="validate the sweep and every point, list them, run nothing")
    s.add_argument("--collect-only", action="store_true", help="rebuild the table and plots from OUT, run nothing")
    s.add_argument("--map-x", help="swept key on the regime map's x axis (default: plots.map.x or the first)")
    s.add_argument("--map-y", help="swept key on the regime map's y axis (default: plots.map.y or the second)")
    s.add_argument("--dashboard-address", default=":8787", help="LocalCluster dashboard address (default :8787)")
    s.add_argument("--quiet", action="store_true", help="no progress lines")
    s.set_defaults(func=cmd_sweep)


def cmd_sweep(args) -> int:
    from .execute import Options, run_sweep
    from .report import report
    from .spec import SweepError, check_points, load_sweep
    from .execute import stale_points
    from .state import Busy
    try:
        sweep = load_sweep(args.sweep)
        out = Path(args.out or Path("runs") / "sweeps" / sweep.name)
        if not args.collect_only:
            stale = stale_points(sweep, out, check_points(sweep))
            if stale:
                raise SweepError(f"{len(stale)} finished points were run for a different case than the sweep "
                                 "gives now (the base case changed since); delete their directories to rerun "
                                 "them, or choose another --out:\n  " + "\n  ".join(stale))
    except SweepError as exc:
        print(f"sphkit: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.check:
        print(f"sweep {sweep.name}: {len(sweep.points)} points, all valid (base {sweep.base})")
        for p in sweep.points:
            print(f"  {p.index:4d}  {p.id:<52} {p.label()}")
        return EXIT_OK
    if args.workers < 1 or args.threads < 1:
        print("sphkit: --workers and --threads must be at least 1", file=sys.stderr)
        return EXIT_BAD_INPUT
    if not args.collect_only:
        opts = Options(scheduler=args.scheduler, workers=args.workers, threads=args.threads,
                       retry_failed=args.retry_failed, dashboard_address=args.dashboard_address,
                       quiet=args.quiet)
        try:
            run_sweep(sweep, out, opts)
        except Busy as exc:
            print(f"sphkit: {exc}", file=sys.stderr)
            return EXIT_BAD_INPUT
        except KeyboardInterrupt:
            print("sphkit: sweep interrupted; the same command resumes it (finished points are kept)",
                  file=sys.stderr)
            return EXIT_FAIL
        except (OSError, RuntimeError) as exc:  # no scheduler at that address, a cluster that did not start
            print(f"sphkit: the sweep could not run on Dask: {type(exc).__name__}: {exc}", file=sys.stderr)
            return EXIT_FAIL
    elif not (out / "points").is_dir():
        print(f"sphkit: --collect-only: {out}/points/ does not exist (no sweep ran there)", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        written = report(sweep, out, args.map_x, args.map_y)
    except SweepError as exc:
        print(f"sphkit: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    from .table import read_csv
    rows = read_csv(out / "results.csv")
    ok = sum(r["status"] in ("completed", "stopped") for r in rows)
    print(f"{ok}/{len(rows)} points finished -> " + ", ".join(str(p) for p in written[:2])
          + (f" and {len(written) - 2} plots in {out}/plots/" if len(written) > 2 else ""))
    return EXIT_OK if ok == len(rows) else EXIT_SOME_FAILED
