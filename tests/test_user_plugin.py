"""A plugin written in a test file, named in a case, is loaded and runs."""
import textwrap

import numpy as np
import yaml

from conftest import periodic_box, run_raw
from sphkit.cli import main

PLUGIN = textwrap.dedent('''
    import numpy as np
    from pydantic import Field as F
    from sphkit.api import Physics, PluginConfig, hookimpl

    class PushConfig(PluginConfig):
        acceleration: float = F(2.0, description="extra x acceleration [m/s^2]")

    class Push(Physics):
        name = "push"
        stage = "forces"
        summary = "a uniform push along x (test plugin)"
        Config = PushConfig

        @classmethod
        def needed(cls, scene, config):
            return "physics.push" in scene.sections, "requested"

        def rates(self, sim):
            P = sim.particles
            P.rate("u")[P["mobile"] == 1, 0] += self.config.acceleration

    @hookimpl
    def sphkit_physics():
        return [Push]
''')


def test_case_plugin_from_file_is_loaded_and_runs(tmp_path):
    (tmp_path / "push_plugin.py").write_text(PLUGIN)
    res = run_raw(periodic_box(), tmp_path / "out", base_dir=tmp_path)
    assert "push" in res.summary["active_physics"]
    u = res.sim.particles["u"]
    # a uniform push on a uniform periodic fluid: every particle gains a t exactly
    assert np.allclose(u[:, 0], 3.0 * 0.05, rtol=1e-9)
    assert np.allclose(u[:, 1], 0.0, atol=1e-12)


def test_case_plugin_shows_in_check(tmp_path, capsys):
    (tmp_path / "push_plugin.py").write_text(PLUGIN)
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(periodic_box()))
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "[ON ] physics.push" in out


def test_missing_plugin_file_is_a_clear_error(tmp_path, capsys):
    raw = periodic_box()
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(raw))
    assert main(["check", str(path)]) == 2
    assert "push_plugin.py" in capsys.readouterr().err
