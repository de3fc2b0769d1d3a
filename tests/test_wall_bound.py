"""The walls' surface and the bound that keeps fluid particles off it (plugins/physics/walls.py)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from sphkit.simulation import Simulation

from conftest import case_from, run_case_file, still_water


def started(**walls) -> Simulation:
    raw = still_water(n=12, walls=walls)
    sim = Simulation(case_from(raw))
    sim.setup()
    sim.reorder()
    sim.evaluate()
    return sim


def test_a_containers_faces_get_outward_normals_and_depths_by_layer():
    """Three layers: the outer two point away from the wall's middle, which has no normal."""
    sim = started()
    P, dx = sim.particles, sim.dx
    wall = P["mobile"] == 0
    x, n, d = P["x"][wall], P["wall_normal"][wall], P["wall_depth"][wall]
    L = 0.1
    floor = (x[:, 1] < 0) & (x[:, 0] > 3 * dx) & (x[:, 0] < L - 3 * dx)
    first, middle, outer = (floor & np.isclose(x[:, 1], -k * dx) for k in (0.5, 1.5, 2.5))
    assert first.sum() > 5 and middle.sum() > 5 and outer.sum() > 5
    np.testing.assert_allclose(n[first], [[0.0, 1.0]] * first.sum(), atol=1e-9)
    np.testing.assert_allclose(d[first], 0.5 * dx, rtol=1e-9)
    assert np.all(n[middle] == 0.0) and np.all(d[middle] == 0.0)
    np.testing.assert_allclose(n[outer], [[0.0, -1.0]] * outer.sum(), atol=1e-9)
    left = (x[:, 0] < 0) & np.isclose(x[:, 0], -0.5 * dx) & (x[:, 1] > 3 * dx) & (x[:, 1] < L - 3 * dx)
    np.testing.assert_allclose(n[left], [[1.0, 0.0]] * left.sum(), atol=1e-9)


def test_the_initial_lattice_is_not_touched_corners_included():
    sim = started()
    x0, u0 = sim.particles["x"].copy(), sim.particles["u"].copy()
    sim.after_step()
    assert np.count_nonzero(sim.particles["wall_bounded"]) == 0
    np.testing.assert_array_equal(sim.particles["x"], x0)
    np.testing.assert_array_equal(sim.particles["u"], u0)


def _lowest_row(sim, columns):
    """Fluid particles of the lowest row, counted from the left wall (0: in the corner)."""
    P = sim.particles
    fluid = np.flatnonzero(P["mobile"] == 1)
    row = fluid[np.isclose(P["x"][fluid, 1], 0.5 * sim.dx)]
    return row[np.argsort(P["x"][row, 0])][list(columns)]


@pytest.mark.parametrize("bound", [0.25, None])
def test_a_particle_driven_into_the_floor_loses_its_approach(bound):
    """A particle moved to 0.1 dx above the floor, moving down and along: with the bound its
    downward speed is gone, its tangential speed and its position kept; a neighbour at 0.4 dx
    moving down is left alone. Without the bound (the wrong answer) it keeps moving down."""
    sim = started(bound=bound)
    P, dx = sim.particles, sim.dx
    deep, shallow = _lowest_row(sim, (4, 7))  # beyond the kernel's reach from the side walls
    P["x"][deep, 1], P["u"][deep] = 0.1 * dx, (0.3, -1.0)
    P["x"][shallow, 1], P["u"][shallow] = 0.4 * dx, (0.0, -1.0)
    sim.after_step()
    assert P["x"][deep, 1] == pytest.approx(0.1 * dx, rel=1e-12)
    if bound is None:
        assert P["u"][deep, 1] == -1.0
        return
    assert P["u"][deep, 1] == pytest.approx(0.0, abs=1e-12)
    assert P["u"][deep, 0] == pytest.approx(0.3, rel=1e-12)
    assert P["u"][shallow, 1] == -1.0
    assert np.count_nonzero(P["wall_bounded"]) == 1


def test_a_particle_leaving_the_wall_keeps_its_velocity():
    sim = started()
    P, dx = sim.particles, sim.dx
    deep = _lowest_row(sim, (4,))[0]
    P["x"][deep, 1], P["u"][deep] = 0.1 * dx, (0.0, 0.5)
    sim.after_step()
    assert P["u"][deep, 1] == 0.5 and np.count_nonzero(P["wall_bounded"]) == 0


def test_in_a_corner_the_nearer_face_decides():
    """The second particle of the lowest row, 1.5 dx from the side wall, driven to 0.1 dx above
    the floor and moving down and toward the side wall: the floor's normal decides, so only
    the downward speed goes, to 2 deg (measured 1.0 deg: the floor's own wall particles next to
    the corner lean toward it, the first by 17 deg). A plain mean over the faces (the soft
    minimum's sharpness 0) counts the side wall, 1.5 dx away, and tilts it 6.8 deg."""
    sim = started()
    P, dx = sim.particles, sim.dx
    near = _lowest_row(sim, (1,))[0]
    P["x"][near, 1], P["u"][near] = 0.1 * dx, (-1.0, -1.0)
    sim.after_step()
    tan_2deg = 0.035
    assert abs(P["u"][near, 1]) < tan_2deg and abs(P["u"][near, 0] + 1.0) < tan_2deg


@pytest.mark.slow  # two impacts at 12 per D to 30 us: about three minutes each
@pytest.mark.parametrize("bound", [0.25, None])
def test_the_cold_impacts_film_edge_stays_out_of_the_floor(tmp_path, bound):
    """The cold 2 m/s impact at 12 per D to 30 us (0.8 D/U): with the bound no fluid particle
    comes within 0.5 dx of a wall particle; without it (the check of the check) the film's
    edge sinks in (measured: the first at 17.9 us, two by 30 us)."""
    run_case_file("drop_impact/cold_2ms.yaml", tmp_path, "resolution.dx=4.1667e-6", "time.t_end=3e-5",
                  "output.snapshots=2", f"physics.walls.bound={'null' if bound is None else bound}")
    guards = json.loads((tmp_path / "summary.json").read_text())["guards"]
    if bound is None:
        assert guards["fluid_in_walls_max"] >= 1
    else:
        assert guards["fluid_in_walls_max"] == 0 and guards["fluid_outside_domain_max"] == 0
