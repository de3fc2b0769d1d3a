"""sphkit: smoothed particle hydrodynamics of evaporating multiphase flows."""
from __future__ import annotations

__version__ = "0.1.0"

from .api import (  # noqa: E402  (public API re-exported at the package root)
    STAGES, Field, PhaseProperty, Physics, PluginConfig, Scene, hookimpl,
)

from .runs import Case, ProgressInfo, Run, load_case, open_run  # noqa: E402

__all__ = ["__version__", "STAGES", "Field", "PhaseProperty", "Physics", "PluginConfig",
           "Scene", "hookimpl", "load_case", "open_run", "Case", "Run", "ProgressInfo"]
