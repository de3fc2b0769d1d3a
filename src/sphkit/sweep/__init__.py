"""Parameter sweeps on Dask: a sweep file of points over a base case, each point one run
directory, restartable, collected into one table with plots (`sphkit sweep`)."""
from __future__ import annotations

from .spec import Point, Sweep, SweepError, check_points, load_sweep

__all__ = ["Point", "Sweep", "SweepError", "check_points", "load_sweep"]
