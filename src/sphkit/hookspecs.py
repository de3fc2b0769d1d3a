"""The pluggy hook specifications of sphkit (marker: ``sphkit``).

Two kinds of hooks:

* discovery hooks, called on the global plugin manager that holds the installed modules
  (entry-point group ``sphkit``) and the modules a case names;
* stage hooks, called on each simulation's own plugin manager, which holds only the physics
  that the case needs. They are called in the explicit stage order of
  :data:`sphkit.plugins.STAGES`, never per particle: inside a stage the work is a numba loop.
"""
from __future__ import annotations

import pluggy

hookspec = pluggy.HookspecMarker("sphkit")
hookimpl = pluggy.HookimplMarker("sphkit")


@hookspec
def sphkit_physics():
    """Return a list of physics classes this module offers (see :class:`sphkit.api.Physics`)."""


@hookspec
def sphkit_material_backends():
    """Return a list of material backends this module offers."""


# --- stage hooks: one simulation, active physics only -------------------------------------

@hookspec
def sphkit_setup(sim):
    """Once, after particles exist: resolve parameters, set initial values."""


@hookspec
def sphkit_prepare(sim):
    """Before each rate evaluation: derived quantities (equation of state, wall values)."""


@hookspec
def sphkit_rates(sim):
    """Add this physics' contribution to the rate arrays (rates were zeroed before)."""


@hookspec
def sphkit_dt_limit(sim):
    """Return the largest stable time step this physics allows [s], or None."""


@hookspec
def sphkit_after_step(sim):
    """After a complete step: corrections, boundaries, particle topology changes."""


@hookspec
def sphkit_diagnostics(sim):
    """Return {metric: {value, reference, error, tolerance}} or {name: number} at the end."""
