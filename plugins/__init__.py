"""First-party physics of sphkit, each module registered through the entry-point group `sphkit`.

Every module here uses only the public API (`sphkit.api`), so each is also a worked example
of a user plugin.
"""
