"""First-party plugins of sphkit, each module registered through the entry-point group `sphkit`:

* `physics/`  — the equations (continuity, momentum, walls, surface tension, heat, species, ...);
* `probes/`   — validation probes that measure a run against a reference (no effect on the flow);
* `backends/` — material property backends (table, CoolProp, Cantera).

Every module here uses only the public API (`sphkit.api`), so each is also a worked example
of a user plugin.
"""
