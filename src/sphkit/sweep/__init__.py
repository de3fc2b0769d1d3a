"""Parameter sweeps on Dask: a sweep file of points over a base case, each point one run
directory, restartable, collected into one table with plots (`sphkit sweep`).

From Python (a notebook; in a script, call it under `if __name__ == "__main__":`, as Dask's
worker processes re-import the main module):

    import sphkit.sweep
    rows = sphkit.sweep.run("cases/sweeps/tiny.yaml", "runs/sweeps/tiny", workers=2)
"""
from __future__ import annotations

from pathlib import Path

from .spec import Point, Sweep, SweepError, check_points, load_sweep

__all__ = ["Point", "Sweep", "SweepError", "check_points", "load_sweep", "run"]


def run(path: str | Path, out: str | Path | None = None, *, workers: int = 1, scheduler: str | None = None,
        retry_failed: bool = False, quiet: bool = True) -> list[dict]:
    """What `sphkit sweep` does: validate every point, run the unfinished ones, write the table
    and plots into `out` (default runs/sweeps/<name>); returns the table's rows."""
    from .execute import Options, run_sweep, stale_points
    from .report import report
    from .table import collect
    sweep = load_sweep(path)
    out = Path(out or Path("runs") / "sweeps" / sweep.name)
    stale = stale_points(sweep, out, check_points(sweep))
    if stale:
        raise SweepError("finished points were run for a different case:\n  " + "\n  ".join(stale))
    run_sweep(sweep, out, Options(scheduler=scheduler, workers=workers, retry_failed=retry_failed, quiet=quiet))
    report(sweep, out)
    return collect(sweep, out)[1]
