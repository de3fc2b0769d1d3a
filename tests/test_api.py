"""The README's Python API example runs as written (paths resolved against the repository)."""
import re

import pytest

from conftest import ROOT

import sphkit


def readme_example() -> str:
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Python API"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_readme_example_runs(tmp_path, monkeypatch, capsys):
    code = readme_example().replace('"cases/', f'"{ROOT}/cases/')
    assert len([l for l in code.splitlines() if l.strip()]) <= 12
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    out = capsys.readouterr().out
    assert "completed" in out
    run = sphkit.open_run(tmp_path / "runs" / "stefan_api")
    assert run.metrics["stefan_flux"]["error"] < 0.2         # a short run, far from steady
    assert run.snapshot(-1)["step"] == run.summary["steps"]
    assert run.case["resolution"]["nx"] == 35


def test_api_errors_name_the_field(tmp_path):
    with pytest.raises(sphkit.case.CaseError, match="resolution.nxx"):
        sphkit.load_case(ROOT / "cases" / "stefan.yaml", ["resolution.nxx=3"])
    with pytest.raises(FileNotFoundError, match="holds no sphkit run"):
        sphkit.open_run(tmp_path)
    run_dir = tmp_path / "r"
    run = sphkit.load_case(ROOT / "cases" / "stefan.yaml", {"resolution.nx": 35, "time.t_end": 0.002}).run(run_dir)
    with pytest.raises(KeyError, match="no series 'nope'"):
        run.series("nope")
