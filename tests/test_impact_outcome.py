"""The impact classifier on synthetic particle sets whose outcome is known by construction.

Each set is a lattice of liquid particles (spacing dx) shaped as a cap on the wall, a drop
lifted off it, or a body with detached pieces; the pair list comes from a k-d tree, as the
simulation's would list every pair within its search radius.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import pair_list
from sphkit_plugins.probes.impact_outcome import ImpactOutcomeConfig, classify, measure
from sphkit_plugins.probes.liquid_clusters import pieces

DX = 1.0e-6
D = 20 * DX
U = 2.0
CFG = ImpactOutcomeConfig(phase="liquid")


def disc(center, radius) -> np.ndarray:
    """Lattice points (spacing DX, offset DX/2) inside a disc."""
    n = int(radius / DX) + 2
    g = (np.arange(-n, n) + 0.5) * DX
    X, Y = np.meshgrid(g + center[0], g + center[1])
    pts = np.column_stack([X.ravel(), Y.ravel()])
    return pts[np.linalg.norm(pts - center, axis=1) < radius]


def cap(width_d: float = 2.0, height_d: float = 0.25) -> np.ndarray:
    """A film on the wall (y = 0): rows of particles from DX/2 up."""
    nx, ny = int(width_d * D / DX), max(int(height_d * D / DX), 1)
    X, Y = np.meshgrid((np.arange(nx) - nx / 2 + 0.5) * DX, (np.arange(ny) + 0.5) * DX)
    return np.column_stack([X.ravel(), Y.ravel()])


def state(t: float, x: np.ndarray, vy: float | np.ndarray = 0.0, m0: float | None = None):
    """The probe's sample of liquid at x (unit masses) moving with normal velocity vy."""
    m = np.ones(len(x))
    u = np.zeros_like(x)
    u[:, 1] = vy
    offsets, idx, r = pair_list(x, 2.6 * DX)
    parts = pieces(offsets, idx, r, np.ones(len(x), bool), m, CFG.link * DX)
    return measure(t, x, u, m, parts, m0 if m0 is not None else m.sum(), CFG, DX, D, U)


def falling_drop(gap_dx: float = 3.0) -> np.ndarray:
    return disc(np.array([0.0, 0.5 * D + (0.5 + gap_dx) * DX]), 0.5 * D)


def droplets(count: int, size: int, y: float) -> list[np.ndarray]:
    """`count` compact droplets of `size` particles, far from each other and from the body."""
    out = []
    for i in range(count):
        x0 = (3.0 + 2.0 * i) * D
        out.append(np.column_stack([x0 + DX * (np.arange(size) % 3), y + DX * (np.arange(size) // 3)]))
    return out


def test_pieces_split_disjoint_sets_and_order_by_mass():
    a, b = disc(np.zeros(2), 5 * DX), disc(np.array([30 * DX, 0.0]), 3 * DX)
    x = np.vstack([b, a])
    offsets, idx, r = pair_list(x, 2.6 * DX)
    parts = pieces(offsets, idx, r, np.ones(len(x), bool), np.ones(len(x)), 1.5 * DX)
    assert len(parts.members) == 2
    assert parts.members[0].size == len(a) and parts.members[1].size == len(b)
    assert set(parts.members[0]) == set(range(len(b), len(x)))


def test_cap_on_the_wall_is_a_deposition():
    history = [state(0.0, falling_drop(3.0), -U), state(1e-5, cap(), 0.0)]
    outcome, numbers = classify(history, CFG)
    assert outcome == "deposition"
    assert numbers["family"] == "contact" and numbers["main_fraction"] == 1.0
    assert numbers["contact_max"] >= 10  # the whole bottom row touches


def test_a_stray_particle_does_not_splash_the_drop():
    film = cap()
    strays = np.array([[4 * D, 5 * D], [-4 * D, 3 * D]])  # two single particles far away
    history = [state(0.0, falling_drop(), -U), state(1e-5, np.vstack([film, strays]))]
    outcome, numbers = classify(history, CFG)
    assert outcome == "deposition", numbers
    assert numbers["fragments"] == 0 and numbers["stray_fraction"] > 0


def test_detached_droplets_make_a_contact_splash():
    film = cap()
    x = np.vstack([film, *droplets(3, 6, 2 * D)])
    outcome, numbers = classify([state(0.0, falling_drop(), -U), state(1e-5, x)], CFG)
    assert outcome == "contact-splash"
    assert numbers["fragments"] == 3 and 0.0 < numbers["fragment_fraction"] < 0.5


def test_many_comparable_pieces_are_a_breakup():
    x = np.vstack(droplets(6, 12, 0.5 * DX))  # six equal pieces lying on the wall
    outcome, numbers = classify([state(0.0, falling_drop(), -U), state(1e-5, x)], CFG)
    assert outcome == "contact-breakup"
    assert numbers["main_fraction"] < 0.5


def test_a_drop_held_off_the_wall_and_leaving_it_rebounds():
    near = falling_drop(gap_dx=1.0)  # held one spacing above the wall: impacts, never touches
    away = falling_drop(gap_dx=4.0)
    history = [state(0.0, falling_drop(), -U), state(1e-5, near, 0.0), state(2e-5, away, 0.5 * U)]
    outcome, numbers = classify(history, CFG)
    assert outcome == "rebound"
    assert numbers["family"] == "film" and numbers["contact_max"] == 0
    # the same drop still falling at the end has not rebounded
    falling = history[:2] + [state(2e-5, away, -0.5 * U)]
    assert classify(falling, CFG)[0] == "deposition"


def test_film_family_splash_and_breakup():
    held = falling_drop(gap_dx=1.0)
    splash = np.vstack([held, *droplets(2, 6, 2 * D)])
    history = [state(0.0, falling_drop(), -U), state(1e-5, held), state(2e-5, splash)]
    assert classify(history, CFG)[0] == "film-splash"
    broken = np.vstack(droplets(5, 12, 1.5 * DX))
    assert classify(history[:2] + [state(2e-5, broken)], CFG)[0] == "film-breakup"


def test_a_drop_that_never_reached_the_wall_is_not_classified_as_an_impact():
    history = [state(0.0, falling_drop(6.0), -U), state(1e-5, falling_drop(4.0), -U)]
    assert classify(history, CFG)[0] == "not-impacted"


def test_a_drop_stopped_above_the_impact_gap_and_leaving_rebounds():
    """A drop whose fall stops 3 dx above the wall (held off by its film at the kernel's reach)
    and that leaves has hit the wall: rebound, though its gap never fell below impact_gap (the
    gap alone reads not-impacted); the same stop 10 dx up, or a fall that never stops, is not an
    impact."""
    history = [state(0.0, falling_drop(8.0), -U), state(1e-5, falling_drop(3.0), 0.0),
               state(2e-5, falling_drop(6.0), 0.3 * U)]
    outcome, numbers = classify(history, CFG)
    assert outcome == "rebound" and numbers["gap_min"] > CFG.impact_gap
    assert numbers["t_impact"] == 1e-5 and numbers["family"] == "film"
    far = [state(0.0, falling_drop(14.0), -U), state(1e-5, falling_drop(10.0), 0.0),
           state(2e-5, falling_drop(12.0), 0.3 * U)]
    assert classify(far, CFG)[0] == "not-impacted"
    falling = [state(0.0, falling_drop(8.0), -U), state(1e-5, falling_drop(3.0), -0.2 * U)]
    assert classify(falling, CFG)[0] == "not-impacted"


def test_evaporated_fraction_from_the_mass_lost():
    x = cap()
    s = state(0.0, x, m0=1.25 * len(x))
    assert s.evaporated == pytest.approx(0.2)


def test_compression_is_the_main_piece_s_not_a_detached_particle_s():
    """The main piece compressed 3 % (one particle 6 %) with a lone detached particle 20 %
    under: the sample reads p99 within the body's 3-6 % and max 6 %; the detached particle
    (what decided the all-liquid p99 of the hot 50 m/s run) does not enter. A wrong input, the
    lone particle joined to the body, must then read 20 %."""
    from sphkit_plugins.probes.impact_outcome import compression
    body = cap()
    lone = np.array([[0.0, 0.5 * D]])
    x = np.vstack([body, lone])
    m = np.ones(len(x))
    rho = np.full(len(x), 1030.0)
    rho[0] = 1060.0
    rho[-1] = 800.0
    p = np.full(len(x), 1.0e5)

    def sample(points):
        offsets, idx, r = pair_list(points, 2.6 * DX)
        parts = pieces(offsets, idx, r, np.ones(len(points), bool), m, CFG.link * DX)
        return measure(0.0, points, np.zeros_like(points), m, parts, m.sum(), CFG, DX, D, U,
                       rho=rho, p=p, rho0=1000.0)

    s = sample(x)
    assert 0.03 <= s.rho_p99 <= 0.06 and s.rho_max == pytest.approx(0.06), s
    assert s.below_zero == 0.0
    worst = compression([s, sample(x)])
    assert worst["liquid_rho_max"]["value"] == pytest.approx(0.06)
    joined = x.copy()
    joined[-1] = body[-1] + [DX, 0.0]  # next to the body's last particle
    assert sample(joined).rho_max == pytest.approx(0.2)


@pytest.mark.slow
def test_impact_scene_keeps_its_liquid_out_of_tension(tmp_path):
    """The 2 m/s cold impact (8 per D, to 1.5 D/U) with the shipped acoustic setting (c_l = 20 U,
    p_b = 1.5e4 U^2 Pa): no liquid below zero absolute pressure in any snapshot and its density
    within 5 %. The former setting (c_l = 10 U, 1 kPa) fails the same check (docs/impact.md)."""
    import sphkit
    from conftest import run_case_file
    sets = ["resolution.dx=6.25e-6", "time.t_end=3.75e-5", "output.snapshots=15"]
    run_case_file("drop_impact/cold_2ms.yaml", tmp_path / "now", *sets)
    now = sphkit.open_run(tmp_path / "now").compression("liquid")
    assert now["below_zero"] < 0.005 and now["rho_p99"] < 0.05, now
    former = ["phases.liquid.sound_speed=null", "phases.liquid.p_background=1000.0",
              "phases.gas.p_background=1000.0", "bodies.1.pressure=1752.0"]
    run_case_file("drop_impact/cold_2ms.yaml", tmp_path / "former", *sets, *former)
    former = sphkit.open_run(tmp_path / "former").compression("liquid")
    assert former["below_zero"] > 0.05, former
