"""Dam break: surge front against Koshizuka & Oka, walls never crossed, hydrostatics."""
import numpy as np
import pytest

from conftest import pair_list, run_case_file, run_raw, still_water


@pytest.fixture(scope="module")
def dam(tmp_path_factory):
    return run_case_file("dam_break.yaml", tmp_path_factory.mktemp("dam"), "resolution.dx=0.0073",
                         "time.t_end=0.27", "output.snapshots=2")


def test_front_matches_koshizuka_oka(dam):
    m = dam.metrics
    assert m["front_mean_error"]["error"] < 0.10  # measured 0.076 at a/20
    assert m["front_max_error"]["error"] < 0.20


def test_no_fluid_particle_crosses_a_wall(dam):
    P = dam.sim.particles
    x = P["x"][P["mobile"] == 1]
    assert x[:, 0].min() > 0.0 and x[:, 0].max() < 0.584
    assert x[:, 1].min() > 0.0


def test_still_water_stays_hydrostatic(tmp_path):
    raw = still_water(n=20)
    raw["time"]["t_end"] = 0.1
    res = run_raw(raw, tmp_path / "out")
    P = res.sim.particles
    fluid = P["mobile"] == 1
    depth = 0.05 - P["x"][fluid, 1]
    p_exact = 1000 * 9.81 * depth
    deep = depth > 0.02
    rel = np.abs(P["p"][fluid][deep] - p_exact[deep]) / p_exact[deep]
    assert rel.mean() < 0.05
    u_free_fall = np.sqrt(2 * 9.81 * 0.05)
    assert np.linalg.norm(P["u"][fluid], axis=1).max() < 0.05 * u_free_fall


def test_front_is_the_main_pieces_not_a_thrown_particle():
    """A lattice column and a single particle 10 dx ahead of it: the front is the column's edge
    (the plausible wrong answer, the stray particle's x, is what the probe read before)."""
    from sphkit_plugins.probes.dam_break_front import column_fluid, main_piece_front

    dx = 0.01
    i, j = np.meshgrid(np.arange(10), np.arange(20), indexing="ij")
    column = np.column_stack([(i.ravel() + 0.5) * dx, (j.ravel() + 0.5) * dx])
    x = np.vstack([column, [[column[:, 0].max() + 10 * dx, 0.5 * dx]]])
    offsets, idx, r = pair_list(x, 2.6 * dx)
    sel = column_fluid(np.ones(len(x), np.int8), np.zeros(len(x), np.int8), 0)
    z = main_piece_front(x, sel, np.ones(len(x)), offsets, idx, r, 1.5 * dx)
    assert z == pytest.approx(9.5 * dx)
    assert x[sel, 0].max() == pytest.approx(19.5 * dx)
