"""Fuzzing the input layer: generated --set overrides and case files through `sphkit check`
never give a traceback: either the check succeeds (exit 0) or it fails with exit 2 and a
one-line message that names a place in the case; nothing is written anywhere.

The default budget is small (the suite's time); `pytest -m slow` runs a larger one.
"""
from __future__ import annotations

import contextlib
import io
import math

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import CASES
from sphkit import cli

BASES = ["taylor_green.yaml", "drop_in_gas_rest.yaml", "stefan.yaml", "dam_break.yaml", "heated_wall_2d.yaml"]


def leaf_paths(obj, prefix=()):
    """Dotted paths to every value of a loaded case (list indices included)."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from leaf_paths(v, prefix + (str(k),))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from leaf_paths(v, prefix + (str(i),))
    if prefix:
        yield ".".join(prefix)


PATHS = sorted({p for name in BASES for p in leaf_paths(yaml.safe_load((CASES / name).read_text()))})
#: paths that exist nowhere, sections that are missing, misspellings
PATHS += ["resolution.nxx", "physics.momentm.alpha", "bodies.9.phase", "phases.gas.rho00", "time.t_end.x",
          "domain.lo.7", "materials.pair", "output.color_by", "analysis.drop_check.phase", "physics.heat"]

VALUES = st.one_of(
    st.integers(-10**12, 10**12).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["nan", "inf", "-inf", "1e308", "-1e-308", "0", "-1", "null", "[]", "{}", "[1, 2]",
                     "true", "''", "pressure", "phase", "water/air", "x**2 + y", "sin(x", "1/0",
                     "().__class__.__bases__[0].__subclasses__()", "__import__('os')", "[x for x in ()]",
                     "lambda: 1", "{a: 1}", "[[[]]]", "1e9", "4", "5000000"]),
    st.text(max_size=12),
)
OVERRIDES = st.lists(st.tuples(st.sampled_from(PATHS), VALUES).map(lambda kv: f"{kv[0]}={kv[1]}"),
                     min_size=1, max_size=3)


def check(tmp_path, monkeypatch, case: str, overrides: list[str]) -> tuple[int, str]:
    monkeypatch.chdir(tmp_path)
    args = ["check", str(case)]
    for o in overrides:
        args += ["--set", o]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = cli.main(args)
        except SystemExit as exc:  # argparse
            rc = exc.code
    return rc, err.getvalue()


def assert_clean(rc: int, err: str, tmp_path) -> None:
    assert rc in (0, 2), f"exit {rc}: {err}"
    assert "Traceback" not in err
    if rc == 2:
        assert err.startswith("sphkit:"), err
    assert not any(tmp_path.iterdir()), "check wrote files"


FUZZ = settings(max_examples=40, deadline=None, database=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@FUZZ
@given(base=st.sampled_from(BASES), overrides=OVERRIDES)
def test_overrides_never_give_a_traceback(tmp_path, monkeypatch, base, overrides):
    rc, err = check(tmp_path, monkeypatch, CASES / base, overrides)
    assert_clean(rc, err, tmp_path)


SECTIONS = st.fixed_dictionaries({}, optional={
    "name": st.one_of(st.text(max_size=5), st.integers()),
    "dimension": st.sampled_from([0, 1, 2, 3, 4, "2", None]),
    "domain": st.fixed_dictionaries({"lo": st.lists(st.floats(-1, 1), max_size=3),
                                     "hi": st.lists(st.floats(-1, 1), max_size=3)}),
    "resolution": st.fixed_dictionaries({}, optional={"nx": st.integers(-5, 10**6), "dx": st.floats(0, 1)}),
    "phases": st.dictionaries(st.sampled_from(["water", "gas"]),
                              st.fixed_dictionaries({}, optional={"rho0": st.floats(-1, 2000), "mu": st.floats()})),
    "bodies": st.lists(st.fixed_dictionaries({"shape": st.sampled_from(["box", "circle", "torus"])},
                                             optional={"lo": st.lists(st.floats(-1, 1), max_size=3),
                                                       "hi": st.lists(st.floats(-1, 1), max_size=3),
                                                       "radius": st.floats(-1, 1), "phase": st.text(max_size=5),
                                                       "center": st.lists(st.floats(-1, 1), max_size=3)}),
                       max_size=3),
    "time": st.fixed_dictionaries({}, optional={"t_end": st.floats()}),
})


@FUZZ
@given(raw=SECTIONS)
def test_generated_case_files_never_give_a_traceback(tmp_path, monkeypatch, raw):
    path = tmp_path.parent / f"{tmp_path.name}_case.yaml"
    path.write_text(yaml.safe_dump(raw))
    try:
        rc, err = check(tmp_path, monkeypatch, path, [])
    finally:
        path.unlink()
    assert_clean(rc, err, tmp_path)


@pytest.mark.slow
@settings(max_examples=600, deadline=None, database=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(base=st.sampled_from(BASES), overrides=OVERRIDES)
def test_overrides_never_give_a_traceback_long(tmp_path, monkeypatch, base, overrides):
    rc, err = check(tmp_path, monkeypatch, CASES / base, overrides)
    assert_clean(rc, err, tmp_path)


def test_an_absurd_sound_speed_is_refused_by_name(tmp_path, monkeypatch):
    """Found by the long fuzz (December 2026): phases.gas.sound_speed=1e308 overflowed the plan's
    step estimate (a traceback); now the field's bound refuses it."""
    rc, err = check(tmp_path, monkeypatch, CASES / "drop_in_gas_rest.yaml", ["phases.gas.sound_speed=1e308"])
    assert rc == 2 and "phases.gas.sound_speed" in err, err
    assert_clean(rc, err, tmp_path)


def test_known_escapes_are_rejected(tmp_path, monkeypatch):
    for expr in ("().__class__.__bases__[0].__subclasses__()", "__import__('os').system('true')",
                 "(lambda: 1)()", "[x for x in (1, 2)]"):
        rc, err = check(tmp_path, monkeypatch, CASES / "drop_in_gas_rest.yaml", [f"bodies.1.pressure={expr}"])
        assert rc == 2 and "bodies.1" in err, err
    assert math.isfinite(1.0)


@pytest.mark.slow
@settings(max_examples=600, deadline=None, database=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(raw=SECTIONS)
def test_generated_case_files_never_give_a_traceback_long(tmp_path, monkeypatch, raw):
    test_generated_case_files_never_give_a_traceback.hypothesis.inner_test(tmp_path, monkeypatch, raw)


def test_a_probe_phase_and_a_missing_output_are_rejected_at_check_time(tmp_path, monkeypatch):
    """Found at `sphkit run` before (after particles existed); now `sphkit check` names them."""
    rc, err = check(tmp_path, monkeypatch, CASES / "drop_in_gas_rest.yaml", ["analysis.drop_check.phase=nope"])
    assert rc == 2 and "analysis.drop_check.phase: 'nope' is not a phase" in err
    rc, err = check(tmp_path, monkeypatch, CASES / "stefan.yaml", ["physics.phase_change.enabled=false"])
    assert rc == 2 and "analysis.stefan_flux reads the particle field 'Y_s'" in err and "phase_change" in err


def test_an_infinite_domain_corner_is_refused_by_name(tmp_path, monkeypatch):
    """Found by the fuzz (December 21): domain.lo.1=-inf overflowed the lattice's index (a
    traceback); the domain's corners must be finite numbers."""
    for override in ("domain.lo.1=-inf", "domain.hi.0=nan"):
        rc, err = check(tmp_path, monkeypatch, CASES / "drop_in_gas_rest.yaml", [override])
        assert rc == 2 and override.split("=")[0] in err, err
        assert_clean(rc, err, tmp_path)
