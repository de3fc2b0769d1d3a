"""Case validation, --set overrides, the CLI's exit codes and messages, output safety."""
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from conftest import CASES, still_water
from sphkit.case import CaseError, validate_case
from sphkit.cli import main


def test_shipped_cases_validate(case_raw):
    """Every case file, those in subfolders (the six impacts) included; sweep files are not cases."""
    paths = sorted(p for p in CASES.rglob("*.yaml") if p.parent.name != "sweeps")
    assert len(paths) >= 15 and any(p.parent.name == "drop_impact" for p in paths)
    names = set()
    for path in paths:
        rel = path.relative_to(CASES)
        case, _, _ = validate_case(case_raw(str(rel)))
        # outputs default to runs/<name>: keep them distinct (drop_impact/cold_2ms -> drop_impact_cold_2ms)
        assert case.name == "_".join(rel.with_suffix("").parts)
        names.add(case.name)
    assert len(names) == len(paths)


def test_out_of_range_value_names_field_and_range():
    raw = still_water()
    raw["resolution"]["h_over_dx"] = 5.0
    with pytest.raises(CaseError) as err:
        validate_case(raw)
    msg = str(err.value)
    assert "resolution.h_over_dx" in msg and "le 3.0" in msg


def test_unknown_plugin_section_and_misspelled_field():
    raw = still_water(momentm={"alpha": 0.1})
    with pytest.raises(CaseError, match=r"physics\.momentm: unknown field"):
        validate_case(raw)
    raw = still_water(momentum={"alpah": 0.1})
    with pytest.raises(CaseError, match=r"physics\.momentum\.alpah: unknown field"):
        validate_case(raw)


def test_body_with_unknown_phase():
    raw = still_water()
    raw["bodies"][0]["phase"] = "oil"
    with pytest.raises(CaseError, match="phase 'oil' is not in phases"):
        validate_case(raw)


def test_set_override_changes_resolution(tmp_path, capsys):
    code = main(["check", str(CASES / "taylor_green.yaml"), "--set", "resolution.nx=20"])
    assert code == 0
    out = capsys.readouterr().out
    assert "particles: 400 (400 fluid" in out


def test_invalid_case_exits_2_with_message(tmp_path):
    raw = still_water()
    raw["time"]["t_end"] = -1
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(raw))
    proc = subprocess.run([sys.executable, "-m", "sphkit.cli", "check", str(path)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "time.t_end" in proc.stderr and "greater than 0" in proc.stderr


def test_existing_output_is_not_overwritten(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.txt").write_text("keep me")
    code = main(["run", str(CASES / "taylor_green.yaml"), "--out", str(out),
                 "--set", "resolution.nx=8", "--set", "time.t_end=0.01", "--quiet"])
    assert code == 2
    assert (out / "mine.txt").read_text() == "keep me"
    assert "--overwrite" in capsys.readouterr().err


def test_plugins_command_lists_first_party_entry_points(capsys):
    assert main(["plugins"]) == 0
    out = capsys.readouterr().out
    for name in ("continuity", "momentum", "walls", "periodic", "shifting"):
        assert f"physics.{name}" in out
    assert "entry point of sphkit" in out


def test_schema_has_plugin_sections(tmp_path):
    path = tmp_path / "schema.json"
    assert main(["schema", "-o", str(path)]) == 0
    schema = json.loads(path.read_text())
    defs = json.dumps(schema)
    assert "pressure_form" in defs and "no_slip" in defs and "column_width" in defs


ESCAPES = [
    "().__class__.__bases__[0].__subclasses__().__len__()",
    "(lambda: 1)()",
    "[y for y in (1, 2)][0]",
    "__import__('os').getcwd()",
    "sin.__globals__",
    "where(x < 0, 1, 2)[0]",
    "maximum(x, 1, out=x)",
    "'a' * 3",
]


@pytest.mark.parametrize("expr", ESCAPES)
def test_case_expressions_cannot_reach_python(expr, tmp_path, capsys):
    """Case values are arithmetic over a whitelisted syntax tree: the known escapes (attribute
    access, subscripts, lambdas, comprehensions, keyword arguments, strings) exit 2 naming the
    field, before anything runs."""
    from sphkit.cli import main
    code = main(["check", str(CASES / "drop_impact.yaml"), "--set", f'bodies.1.pressure="{expr}"'])
    assert code == 2
    err = capsys.readouterr().err
    assert "bodies.1.p: cannot evaluate" in err, err  # the pressure field of body 1
    assert any(word in err for word in ("not allowed", "only", "unknown name")), err


def test_case_expressions_still_compute():
    from sphkit.expressions import evaluate_expression
    x = np.array([-1.0, 0.5, 2.0])
    v = evaluate_expression("where(x < 0, 300.0, 400.0) + 2**3 - -1 + rho*g*(2*a - x) % 7 // 1",
                            {"x": x, "rho": 1000.0, "g": 9.81, "a": 0.146})
    assert np.allclose(v, np.where(x < 0, 300.0, 400.0) + 9 + (1000.0 * 9.81 * (0.292 - x)) % 7 // 1)
    assert evaluate_expression("pi * sqrt(4)", {}) == pytest.approx(2 * np.pi)


def test_an_unknown_picture_field_fails_at_check_not_in_the_run(capsys):
    """`output.color_by=pressure` used to pass check and kill the run at its first picture."""
    assert main(["check", str(CASES / "dam_break.yaml"), "--set", "output.color_by=pressure"]) == 2
    err = capsys.readouterr().err
    assert "output.color_by: 'pressure' is not a field of this run (did you mean 'p'?)" in err
    assert main(["check", str(CASES / "dam_break.yaml"), "--set", "output.color_by=p"]) == 0
    assert main(["check", str(CASES / "heated_wall_2d.yaml"), "--set", "output.fields=[T, rhoo]"]) == 2
    assert "output.fields: 'rhoo' is not a field of this run (did you mean 'rho'?)" in capsys.readouterr().err


@pytest.mark.parametrize("key, suggestion", [("resolution.nxx=20", "resolution.nx"),
                                             ("bodies.1.raduis=1.0e-5", "bodies.1.radius"),
                                             ("physics.momentum.alpa=0.1", "physics.momentum.alpha")])
def test_unknown_keys_get_the_close_match(key, suggestion, capsys):
    assert main(["check", str(CASES / "drop_impact.yaml"), "--set", key]) == 2
    assert f"unknown field; did you mean {suggestion!r}?" in capsys.readouterr().err
