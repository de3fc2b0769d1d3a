"""Liquid-gas multiphase at density ratios 577-833: surface tension, Laplace pressure, a drop
at rest, sound speeds from the scene, and nothing of it in a single-phase case."""
import math

import numpy as np
import pytest

from conftest import case_from, run_case_file, run_raw, still_water
from sphkit.plan import format_plan


@pytest.fixture(scope="module")
def square(tmp_path_factory):
    return run_case_file("square_drop.yaml", tmp_path_factory.mktemp("square"), "resolution.nx=30",
                         "time.t_end=3.0e-3", "output.snapshots=1")


def test_square_drop_becomes_a_circle_with_the_laplace_jump(square):
    m = square.metrics
    assert m["radius_error"]["error"] < 0.02          # R = L / sqrt(pi)
    assert m["pressure_jump"]["error"] < 0.10         # sigma / R; measured 5 % at 20 per diameter
    assert m["escaped_particles"]["value"] == 0
    assert m["centroid_drift"]["error"] < 0.01


def _momentum_ratio(res) -> float:
    """|sum m u| / sum |m u| over the fluid at the end of a run."""
    mu = res.sim.particles["m"][:, None] * res.sim.particles["u"]
    return float(np.linalg.norm(mu.sum(axis=0)) / np.linalg.norm(mu, axis=1).sum())


def test_a_drop_without_walls_keeps_the_total_momentum(square):
    """The square drop above (periodic box, no walls): the curvature force is a body force on
    both sides of the interface, and its discrete sum over a closed interface is not zero; the
    net removed, |sum m u| / sum |m u| stays at round-off (measured 5.5e-15 at 10 per D, 2 ms).
    Without the correction a run gains momentum (the slow test below)."""
    assert _momentum_ratio(square) < 1e-12


@pytest.mark.slow  # the check of the check, for the suite's five minutes
def test_without_the_correction_the_drop_gains_momentum(tmp_path):
    """10 per D, 2 ms, zero_net_force off: measured 2.7e-8 (4.5e-4 at 4 ms; at 20 per D the whole
    box moves at 1.7 cm/s after 30 ms)."""
    res = run_case_file("square_drop.yaml", tmp_path, "resolution.nx=20", "time.t_end=2e-3",
                        "output.snapshots=1", "physics.surface_tension.zero_net_force=false")
    assert _momentum_ratio(res) > 1e-9


def test_drop_at_rest_stays_put(case_raw, tmp_path):
    """Iso-octane drop, 12 per diameter, 4 capillary times, from a uniform pressure: the
    Laplace jump is found (0 at the start), the start-up kinetic energy decays."""
    raw = case_raw("drop_in_gas_rest.yaml", resolution__nx=24, time__t_end=9.6e-5,
                   output__pictures=0, output__snapshots=1)
    res = run_raw(raw, tmp_path / "rest")
    m = res.metrics
    assert res.summary["status"] == "completed"
    assert m["escaped_particles"]["value"] == 0
    assert m["centroid_drift"]["error"] < 0.01
    assert abs(m["radius_error"]["value"] / 2.5e-5 - 1) < 0.03
    surface_energy = 0.0188 * 2 * math.pi * 2.5e-5  # sigma x perimeter, per unit depth
    ke = m["max_kinetic_energy"]
    assert ke["value"] < 0.1 * surface_energy      # the start-up transient: 2.6 % measured
    assert ke["error"] < 0.25 * ke["value"]        # second half: decayed, not growing (12 %)
    assert m["pressure_jump"]["error"] < 0.05      # second-half mean; measured 1.0 %


def test_sound_speeds_share_one_stiffness(case_raw):
    plan = case_from(case_raw("drop_in_gas_rest.yaml"))
    cont = plan.physics_named("continuity")
    c = cont.sound_speeds(plan.scene)
    rho = {k: v["rho0"] for k, v in plan.scene.phases.items()}
    assert c["liquid"] ** 2 * rho["liquid"] == pytest.approx(c["gas"] ** 2 * rho["gas"])
    sigma, R = 0.0188, 2.5e-5  # capillary speed sqrt(sigma / (rho_l D)) sets c_l = 10 of it
    assert c["liquid"] == pytest.approx(10 * math.sqrt(sigma / (rho["liquid"] * 2 * R)), rel=0.05)
    assert "sound speed: liquid" in format_plan(plan)


def test_single_phase_pays_nothing_for_multiphase():
    plan = case_from(still_water())
    names = {p.name for p in plan.physics}
    assert "surface_tension" not in names
    assert plan.physics_named("momentum").resolved_form(plan.scene) == "seed"
    assert plan.physics_named("continuity").resolved_form(plan.scene) == "mass"
    reasons = {d.name: d.reason for d in plan.decisions}
    assert reasons["surface_tension"] == "no phase has a surface tension"


@pytest.mark.parametrize("theta", [60.0, 90.0, 120.0])
def test_contact_angle_measure_on_a_lattice_cap(theta):
    """The sessile-drop probe recovers the angle of a circular cap cut from a particle lattice."""
    from types import SimpleNamespace

    import numpy as np

    from sphkit_plugins.probes.contact_angle_check import ContactAngleCheck, ContactAngleConfig

    dx, R = 1e-5, 5e-4
    t = math.radians(theta)
    yc = -R * math.cos(t)  # circle centre height for a cap of angle theta on y = 0
    g = (np.arange(-60, 60) + 0.5) * dx
    X, Y = np.meshgrid(g, g + 60 * dx, indexing="ij")
    pts = np.stack([X.ravel(), Y.ravel()], 1)
    pts = pts[(pts[:, 1] > 0) & (np.hypot(pts[:, 0], pts[:, 1] - yc) < R)]
    n = len(pts)
    P = {"x": pts, "phase": np.zeros(n, int), "mobile": np.ones(n, np.int8),
         "m": np.full(n, 1000 * dx * dx), "rho": np.full(n, 1000.0)}
    sim = SimpleNamespace(particles=P, dx=dx, phases=SimpleNamespace(names=["liquid"]))
    probe = ContactAngleCheck(ContactAngleConfig(phase="liquid"))
    measured, _, _ = probe.measure(sim)
    assert measured == pytest.approx(theta, abs=1.5)


@pytest.mark.parametrize("theta", [pytest.param(60.0, marks=pytest.mark.slow), 90.0,
                                   pytest.param(120.0, marks=pytest.mark.slow)])
def test_sessile_drop_settles_to_the_imposed_contact_angle(theta, tmp_path):
    """A half-disc (90 deg; for 90 deg a 126 deg cap) on a free-slip wall, 10 particles per
    radius, 3 ms (2 capillary times): the measured angle is within 6 deg of the imposed one. Measured: 64.6 / 93.9 /
    125.2 at 3 ms and 65.2 / 92.2 / 123.2 at 6 ms. The 6 deg is this resolution's accuracy, not
    a margin: before walls stopped being a phase (gas at the liquid-labelled floor took
    ~2 mu_g) it read 64.8 / 93.9 / 124.3, and that code with the walls labelled gas instead
    gave 118.8 for 120 at 6 ms (121.1 labelled liquid): the gas wedge at the contact line moves
    the angle by 2-4 deg. Reducing the bias is the work of the two-phase convergence issue.
    60 and 120 deg run with `pytest -m slow` (suite time; the 90 deg case starts away from it)."""
    start, sets = 90.0, []
    if theta == 90.0:  # a test must not start at its answer: a 126 deg cap (R 0.4 mm, centre 0.25 mm up)
        start, sets = 125.6, ["bodies.1.center=[0.0, 2.5e-4]", "bodies.1.radius=4.0e-4"]  # measured start
    res = run_case_file("sessile_drop.yaml", tmp_path, f"physics.surface_tension.contact_angle={theta}",
                        "time.t_end=3.0e-3", "output.snapshots=1", *sets)
    assert res.summary["status"] == "completed"
    angle = res.metrics["contact_angle_deg"]
    assert angle["error"] < 6.0, angle   # 90 deg from the 126 deg cap: measured 91.9
    # the drop moved toward the imposed angle from its start, not away from it
    assert abs(angle["value"] - theta) < abs(start - theta) / 2



@pytest.mark.parametrize("dim", [2, 3])
def test_curvature_of_a_lattice_drop_in_2d_and_3d(dim):
    """kappa on the liquid's interface particles of a circle (2D) or sphere (3D) cut from the
    lattice, 8 particles per radius, matches (dim - 1)/R on average: measured +1.4 % (2D) and
    +6.0 % (3D) at the first evaluation, asserted within 10 %. (Particle by particle the jagged
    lattice surface scatters kappa by about 50 %.)"""
    import numpy as np

    from sphkit.simulation import Simulation

    dx, R = 1e-4 / 8, 1e-4
    L = 2.0 * R + 6 * dx
    box = {"lo": [-L] * dim, "hi": [L] * dim}
    raw = {"name": "lattice_drop", "dimension": dim,
           "domain": {**box, "periodic": [True] * dim},
           "resolution": {"dx": dx, "h_over_dx": 1.3, "kernel": "cubic_spline"},
           "materials": {"pair": "water/air"},
           "phases": {"liquid": {"mu": 0.2}, "gas": {}},
           "bodies": [{"shape": "box", **box, "phase": "gas"},
                      {"shape": "circle" if dim == 2 else "sphere", "center": [0.0] * dim, "radius": R,
                       "phase": "liquid"}],
           "time": {"t_end": 1e-6}, "output": {"snapshots": 1, "pictures": 0}}
    sim = Simulation(case_from(raw))
    sim.setup()
    sim.evaluate()
    st = sim.physics["surface_tension"]
    P = sim.particles
    liquid = sim.phases.names.index("liquid")
    r = np.linalg.norm(P["x"], axis=1)
    band = (P["phase"] == liquid) & (P["st_valid"] == 1) & (r > R - 1.5 * dx)
    kappa = P["st_kappa"][band]
    assert band.sum() > 10
    assert np.mean(kappa) == pytest.approx((dim - 1) / R, rel=0.10)


def lattice_circle(n_per_R: int, kernel: str = "cubic_spline", **surface_tension):
    """A water circle of radius R = 0.1 mm cut from a periodic lattice in air, after one evaluation."""
    from sphkit.simulation import Simulation

    R = 1e-4
    dx = R / n_per_R
    L = R + 6 * dx
    box = {"lo": [-L, -L], "hi": [L, L]}
    raw = {"name": "lattice_circle", "dimension": 2, "domain": {**box, "periodic": [True, True]},
           "resolution": {"dx": dx, "h_over_dx": 1.3, "kernel": kernel},
           "materials": {"pair": "water/air"}, "phases": {"liquid": {"mu": 0.2}, "gas": {}},
           "bodies": [{"shape": "box", **box, "phase": "gas"},
                      {"shape": "circle", "center": [0.0, 0.0], "radius": R, "phase": "liquid"}],
           "physics": {"surface_tension": surface_tension},
           "time": {"t_end": 1e-6}, "output": {"snapshots": 1, "pictures": 0}}
    sim = Simulation(case_from(raw))
    sim.setup()
    sim.evaluate()
    return sim


def radial_gradient_integral(sim) -> float:
    """The force-carrying colour gradient integrated along the radius, sum V g.(-r^)/(2 pi r):
    the colour's jump, 1, for an exact gradient (the force integrates to sigma kappa times it)."""
    P = sim.particles
    r = np.linalg.norm(P["x"], axis=1)
    g_r = (P["st_grad"] * P["x"]).sum(axis=1) / r
    return float(-(P["m"] / P["rho"] * g_r / (2 * math.pi * r)).sum())


def test_corrected_colour_gradient_integrates_to_the_jump_at_first_order():
    """Across a lattice circle's interface the corrected gradient (M^-1 times the kernel sum)
    integrates to 1 + O(dx/R): measured 1.0293 / 1.0149 at 10 / 20 particles per radius (the
    rest is the heavy-phase weighting, which puts the force on the liquid side, inside the
    circle). Without the correction it tends to the lattice kernel sum 1.0105 instead of 1
    (measured 1.0402 / 1.0256): the difference is that constant at both resolutions."""
    corrected = [radial_gradient_integral(lattice_circle(n, gradient_correction=True)) for n in (10, 20)]
    plain = [radial_gradient_integral(lattice_circle(n, gradient_correction=False)) for n in (10, 20)]
    assert 0.4 < (corrected[1] - 1) / (corrected[0] - 1) < 0.6        # first order toward 1
    assert abs(corrected[1] - 1) < 0.02
    for c, p in zip(corrected, plain):
        assert p - c == pytest.approx(0.0105, abs=0.002)                # the kernel sum, not resolution


def test_carried_share_of_the_colour_gradient():
    """`surface_force_share` (summary.json): the share of sum V |g| on the particles that carry the
    force. On a lattice circle the thresholded band leaves the second layer out: measured 0.937 /
    0.935 (cubic spline) and 0.960 / 0.959 (Wendland C2) at 10 / 20 per R; the band carries all
    of it. A share that counted every particle with a gradient would read 1 for both."""
    from sphkit_plugins.physics.surface_tension import carried_share

    def share(sim) -> float:
        P = sim.particles
        return carried_share(P["m"], P["rho"], P["mobile"], P["st_grad"], P["st_kappa"])

    for kernel in ("cubic_spline", "wendland_c2"):
        for n in (10, 20):
            assert 0.90 < share(lattice_circle(n, kernel=kernel)) < 0.975
        assert share(lattice_circle(10, kernel=kernel, force_band="band")) == pytest.approx(1.0, abs=1e-12)


def test_redistributed_band_carries_the_whole_colour_gradient():
    """`force_band: redistributed` hands each non-carrier's V |g| to its interface neighbours: the
    carriers' kappa is scaled so that sum V |g| (kappa / kappa_own) over them is the sum over every
    particle with a gradient, exactly (each non-carrier on a lattice circle has a carrier neighbour).
    A scaling by the local ratio of the gradient to its carried part (a Shepard estimate, tried
    first) gives 1.014 of the 1/0.960 = 1.042 needed (Wendland C2, 10 per R), and fails."""
    for kernel in ("cubic_spline", "wendland_c2"):
        own = lattice_circle(10, kernel=kernel).particles
        P = lattice_circle(10, kernel=kernel, force_band="redistributed").particles
        carries = own["st_kappa"] != 0
        assert np.array_equal(carries, P["st_kappa"] != 0)
        weight = P["m"] / P["rho"] * np.linalg.norm(P["st_grad"], axis=1)
        scale = P["st_kappa"][carries] / own["st_kappa"][carries]
        assert scale.min() >= 1.0 and scale.max() > 1.05                 # some carriers take a share
        assert (weight[carries] * scale).sum() == pytest.approx(weight.sum(), rel=1e-12)


def test_interface_depth_of_a_lattice_circle():
    """st_depth = (c~ - 1/2)/|n|, the depth below the smoothed colour's 1/2 level that
    `curvature_at_interface` uses: against R - r on a lattice circle, mean error -0.05 / +0.02 dx
    at 10 / 20 particles per radius, correlation 0.96 (the rms, 0.67 dx, is the jagged lattice
    surface). A depth without the 1/2 or of the wrong sign fails both checks."""
    for n in (10, 20):
        P = lattice_circle(n, curvature_at_interface=True).particles
        R, dx = 1e-4, 1e-4 / n
        on = P["st_valid"] == 1
        true = R - np.linalg.norm(P["x"][on], axis=1)
        assert abs(np.mean(P["st_depth"][on] - true)) < 0.15 * dx
        assert np.corrcoef(P["st_depth"][on], true)[0, 1] > 0.9


def test_impact_spreading_probe_on_a_lattice_film():
    """The spreading probe reads the spread, the wetted width and the apex height of a liquid
    film: 3 D wide and D/4 thick on the wall, built on a lattice, gives beta = 3, wetted width 3
    and height 0.25; the same film lifted 3 dx off the wall (a drop on its vapour film) keeps
    beta = 3 and wets nothing (the wetted width, read as beta before, gives 0 there)."""
    from types import SimpleNamespace

    import numpy as np

    from sphkit.kernels import CUBIC_SPLINE
    from sphkit.neighbors import Grid, NeighborList
    from sphkit_plugins.probes.impact_spreading import ImpactSpreading, ImpactSpreadingConfig

    D, dx = 5e-5, 2.5e-6
    xs = (np.arange(60) + 0.5) * dx - 1.5 * D  # 60 dx = 3 D
    ys = (np.arange(5) + 0.5) * dx               # 5 dx = D/4
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    n = X.size
    P = {"x": np.stack([X.ravel(), Y.ravel()], 1), "phase": np.zeros(n, int),
         "mobile": np.ones(n, np.int8), "m": np.ones(n)}
    h = 1.3 * dx
    nbrs = NeighborList(2, CUBIC_SPLINE, h, Grid.for_domain([-2 * D, -dx], [3 * D, D], [False, False], 2 * h))
    nbrs.update(P["x"])
    sim = SimpleNamespace(particles=P, dx=dx, t=0.0, phases=SimpleNamespace(names=["liquid"]),
                          case=SimpleNamespace(bodies=[]), nbrs=nbrs)
    probe = ImpactSpreading(ImpactSpreadingConfig(phase="liquid", diameter=D, speed=2.0))
    probe.setup(sim)
    assert probe.beta[-1] == pytest.approx(3.0, rel=1e-9)
    assert probe.contact[-1] == pytest.approx(3.0, rel=1e-9)
    assert probe.height[-1] == pytest.approx(0.25, rel=1e-9)
    assert probe.detached[-1] == 0
    P["x"][:, 1] += 3 * dx
    nbrs.invalidate()
    nbrs.update(P["x"])
    probe._sample(sim)
    assert probe.beta[-1] == pytest.approx(3.0, rel=1e-9)
    assert probe.contact[-1] == 0.0
    assert probe.height[-1] == pytest.approx(0.25 + 3 * dx / D, rel=1e-9)
    P["x"][:, 1] -= 3 * dx
    # stray liquid: one particle far out on the wall, one above the apex, a pair in the gas;
    # a probe decided by single particles would read beta 3.75 and height 0.9
    stray = np.array([[2.2 * D, 0.5 * dx], [0.0, 0.9 * D], [-D, 0.6 * D], [-D + dx, 0.6 * D]])
    P["x"] = np.vstack([P["x"], stray])
    for k in ("phase", "mobile", "m"):
        P[k] = np.concatenate([P[k], P[k][:4]])
    nbrs.invalidate()
    nbrs.update(P["x"])
    probe._sample(sim)
    assert probe.beta[-1] == pytest.approx(3.0, rel=1e-9)
    assert probe.height[-1] == pytest.approx(0.25, rel=1e-9)
    assert probe.detached[-1] == 4


def test_impact_spreading_probe_reads_a_3d_film_as_a_disc():
    """In 3D the spread is the mean over 8 sectors of the film's largest radius about its
    centre of mass: a lattice disc 3 D across and D/4 thick reads beta 3 (within the
    lattice's 1.5 dx/D) and wets 3; an elliptic film 3 D by 1.5 D reads its mean diameter,
    well under the 3 that its one farthest particle would give."""
    from types import SimpleNamespace

    import numpy as np

    from sphkit.kernels import CUBIC_SPLINE
    from sphkit.neighbors import Grid, NeighborList
    from sphkit_plugins.probes.impact_spreading import ImpactSpreading, ImpactSpreadingConfig

    D, dx = 5e-5, 2.5e-6
    g = (np.arange(-40, 40) + 0.5) * dx
    X, Y, Z = np.meshgrid(g, g, (np.arange(5) + 0.5) * dx, indexing="ij")
    h = 1.3 * dx

    def film(a, b):
        inside = (X / a) ** 2 + (Y / b) ** 2 <= 1.0
        n = int(inside.sum())
        P = {"x": np.stack([X[inside], Y[inside], Z[inside]], 1), "phase": np.zeros(n, int),
             "mobile": np.ones(n, np.int8), "m": np.ones(n)}
        nbrs = NeighborList(3, CUBIC_SPLINE, h, Grid.for_domain([-2 * D, -2 * D, -dx], [2 * D, 2 * D, D],
                                                              [False, False, False], 2 * h))
        nbrs.update(P["x"])
        sim = SimpleNamespace(particles=P, dx=dx, t=0.0, phases=SimpleNamespace(names=["liquid"]),
                              case=SimpleNamespace(bodies=[]), nbrs=nbrs)
        probe = ImpactSpreading(ImpactSpreadingConfig(phase="liquid", diameter=D, speed=2.0))
        probe.setup(sim)
        return probe

    disc = film(1.5 * D, 1.5 * D)
    assert disc.beta[-1] == pytest.approx(3.0, abs=1.5 * dx / D)
    assert disc.contact[-1] == pytest.approx(disc.beta[-1], rel=1e-12)
    assert disc.height[-1] == pytest.approx(0.25, rel=1e-9)
    ellipse = film(1.5 * D, 0.75 * D)
    assert 2.0 < ellipse.beta[-1] < 2.6


def test_probe_with_an_unknown_phase_names_the_field(case_raw):
    from sphkit.simulation import Simulation

    raw = case_raw("square_drop.yaml", analysis__drop_check__phase="oil")
    with pytest.raises(ValueError, match=r"analysis\.drop_check\.phase: 'oil' is not a phase.*liquid"):
        Simulation(case_from(raw)).setup()


def test_impact_probe_takes_diameter_and_speed_from_the_drop_body(tmp_path):
    """`--set bodies.1.velocity.1=-3` changes the impact speed the probe uses (We, Re, D/U):
    before, the probe kept its own `speed: 2.0` and reported the 2 m/s numbers."""
    runs = {}
    for u in (2.0, 3.0):
        res = run_case_file("drop_impact.yaml", tmp_path / str(u), "resolution.dx=6.25e-6",
                            "time.max_steps=2", f"bodies.1.velocity.1={-u}")
        runs[u] = res.metrics
    assert runs[3.0]["impact_speed"]["value"] == pytest.approx(3.0)
    assert runs[3.0]["drop_diameter"]["value"] == pytest.approx(5.0e-5)
    assert runs[3.0]["weber"]["value"] / runs[2.0]["weber"]["value"] == pytest.approx(2.25, rel=1e-12)
    assert runs[3.0]["reynolds"]["value"] / runs[2.0]["reynolds"]["value"] == pytest.approx(1.5, rel=1e-12)


def test_zero_net_force_is_refused_in_axisymmetric_runs_at_check(case_raw):
    """Not written for ring masses: `sphkit check` names the field instead of running it."""
    raw = case_raw("drop_at_rest_axisymmetric.yaml", physics__surface_tension__zero_net_force=True)
    with pytest.raises(Exception, match=r"physics\.surface_tension\.zero_net_force: not written for axisymmetric"):
        case_from(raw)


def liquid_with_gas(gas_sites: list[tuple[int, int]], bubble_radius: float = 0.0, momentum_carry: int = 4,
                    outer: str = "liquid", **surface_tension):
    """A periodic water box 24 dx wide with gas particles at the given lattice sites (and a gas
    bubble of bubble_radius [dx] at the centre), after one evaluation; returns (sim, dx). With
    outer="gas" the box is air and the inclusions water. (The wrong inputs turn both inclusion rules
    off together, so that the tests compile two sets of loops, not four.)"""
    from sphkit.simulation import Simulation

    dx = 1e-5
    L = 12 * dx
    box = {"lo": [-L, -L], "hi": [L, L]}
    inner = "gas" if outer == "liquid" else "liquid"
    bodies = [{"shape": "box", **box, "phase": outer}]
    if bubble_radius:
        bodies.append({"shape": "circle", "center": [0.0, 0.0], "radius": bubble_radius * dx, "phase": inner})
    for i, j in gas_sites:
        bodies.append({"shape": "circle", "center": [(i + 0.5) * dx, (j + 0.5) * dx], "radius": 0.4 * dx,
                       "phase": inner})
    raw = {"name": "enclosed_gas", "dimension": 2, "domain": {**box, "periodic": [True, True]},
           "resolution": {"dx": dx, "h_over_dx": 1.3, "kernel": "cubic_spline"},
           "materials": {"pair": "water/air"}, "phases": {"liquid": {}, "gas": {}},
           "bodies": bodies, "physics": {"surface_tension": surface_tension,
                                         "momentum": {"carry_inclusions": momentum_carry}},
           "time": {"t_end": 1e-6}, "output": {"snapshots": 1, "pictures": 0}}
    sim = Simulation(case_from(raw))
    sim.setup()
    sim.evaluate()
    sim.evaluate()  # the inclusions found in one evaluation's walk take their colour in the next
    return sim, dx


def test_an_enclosed_gas_particle_or_pair_is_not_an_interface():
    """A gas particle (or a pair) enclosed in the liquid is smaller than the kernel: the colour
    gradient cannot resolve its interface, and with its own colour the liquid around it reads a
    curvature of about 1/dx (measured |kappa| dx 0.85-1.6 here; the drop's own is 0.08 in the
    24-per-D impact), whose unbalanced surface force shook such particles to 30-90 m/s and blew
    the impact film apart (docs/impact.md, 'Gas enclosed in the film'). With `inclusion_size`
    they take their neighbours' colour: no particle has a colour gradient. Wrong input:
    inclusion_size 0 must show the curvature."""
    for sites in ([(-6, -6)], [(4, 3), (5, 3)]):
        sim, dx = liquid_with_gas(sites)
        P = sim.particles
        assert np.abs(P["st_grad"]).max() == 0.0 and np.abs(P["st_kappa"]).max() == 0.0
        wrong, _ = liquid_with_gas(sites, inclusion_size=0, momentum_carry=0)
        kdx = np.abs(wrong.particles["st_kappa"]) * dx
        assert kdx.max() > 0.5 and (kdx > 0.5).sum() >= 3


def test_a_resolved_bubble_keeps_its_curvature_with_inclusions_on():
    """A bubble of radius 4 dx (about 50 gas particles) is resolved: inclusion_size changes none of
    its particles' colours, so its curvature is bit-for-bit that without it, and reads -1/R on the
    liquid side within 30 % (the corrected divergence at 4 dx per R)."""
    on, dx = liquid_with_gas([], bubble_radius=4.0)
    off, _ = liquid_with_gas([], bubble_radius=4.0, inclusion_size=0, momentum_carry=0)
    assert np.array_equal(on.particles["st_kappa"], off.particles["st_kappa"])
    P = on.particles
    r = np.linalg.norm(P["x"], axis=1)
    liquid_band = (P["st_kappa"] != 0) & (P["phase"] == 0)
    R = (np.pi ** -0.5) * np.sqrt((P["phase"] == 1).sum()) * dx       # the bubble's own area
    assert liquid_band.sum() >= 20
    assert np.median(P["st_kappa"][liquid_band]) * R == pytest.approx(-1.0, rel=0.3)
    assert r[liquid_band].min() > R - dx


def test_an_enclosed_gas_particle_moves_with_its_liquid_and_momentum_is_kept():
    """`momentum.carry_inclusions`: after the step a gas particle enclosed in the liquid (fewer
    than N of its phase in its kernel, under half the density around it) takes the mass-weighted
    kernel average of the liquid's velocity, and the momentum it gives up goes to that liquid,
    so the total is conserved to round-off. A lone liquid particle in the gas (heavier than its
    surroundings: a droplet keeps its own momentum) and the gas away from the liquid are left
    alone. Wrong input: carry_inclusions 0 leaves the gas particle at its own velocity."""
    from scipy.spatial import cKDTree

    def stepped(carry: int):
        sim, dx = liquid_with_gas([(-6, -6), (3, 4), (4, 4)], momentum_carry=carry,
                                  inclusion_size=2 if carry else 0)
        P = sim.particles
        rng = np.random.default_rng(3)
        P["u"][:] = rng.normal(0.0, 0.1, P["u"].shape)
        gas = np.nonzero(P["phase"] == 1)[0]
        P["u"][gas] = [2.0, -1.0]
        before = (P["m"][:, None] * P["u"]).sum(axis=0)
        u0 = P["u"].copy()
        sim.after_step()
        return sim, dx, gas, u0, before

    sim, dx, gas, u0, before = stepped(2)
    P = sim.particles
    after = (P["m"][:, None] * P["u"]).sum(axis=0)
    scale = (P["m"][:, None] * np.abs(u0)).sum()
    assert np.abs(after - before).max() < 1e-14 * scale
    liquid = np.nonzero(P["phase"] == 0)[0]
    tree = cKDTree(P["x"][liquid])
    for g in gas:                                          # each is 0.1-0.5 m/s from its liquid's mean
        near = liquid[tree.query_ball_point(P["x"][g], 2 * sim.h)]
        assert np.linalg.norm(P["u"][g] - u0[near].mean(axis=0)) < 0.1
        assert np.linalg.norm(P["u"][g] - [2.0, -1.0]) > 1.5
    moved = np.linalg.norm(P["u"][liquid] - u0[liquid], axis=1) > 0
    assert 10 < moved.sum() < 80                           # only the liquid around the inclusions
    wrong, _, gas0, _, _ = stepped(0)
    assert np.allclose(wrong.particles["u"][gas0], [2.0, -1.0])
    droplet, _ = liquid_with_gas([(0, 0)], momentum_carry=2, outer="gas")
    D = droplet.particles
    D["u"][:] = 0.0
    D["u"][D["phase"] == 0] = [2.0, -1.0]
    droplet.after_step()
    assert np.array_equal(D["u"][D["phase"] == 0], [[2.0, -1.0]]) and not D["u"][D["phase"] == 1].any()


@pytest.mark.slow
def test_gas_enclosed_in_a_sheared_film_stays_with_the_liquid(tmp_path):
    """`cases/enclosed_gas.yaml`: four gas particles inside a film sheared at 2 m/s over a wall.
    With the defaults the liquid's density stays within 1.5 % of rho_0 and the gas particles
    under 10 m/s through the run (measured 688-697 kg/m^3 and 4 m/s at 10 us); with
    carry_inclusions and inclusion_size off (the wrong input) they reach tens of m/s and the
    liquid's density spreads by 6-12 % (measured 635-745 kg/m^3 and 67 m/s in one run, 5.8 % and
    13 m/s at the end of another)."""
    import sphkit

    def worst(name: str, *sets: str):
        """The largest liquid density deviation and enclosed-gas speed over the 10 snapshots."""
        run_case_file("enclosed_gas.yaml", tmp_path / name, *sets)
        run = sphkit.open_run(tmp_path / name)
        dev = speed = 0.0
        for k in range(len(run.snapshots)):
            s = run.snapshot(k)
            liquid = (s["phase"] == run.phase_names.index("liquid")) & (s["mobile"] == 1)
            low_gas = ((s["phase"] == run.phase_names.index("gas")) & (s["mobile"] == 1)
                       & (s["x"][:, 1] < 6 * 2.0833e-6))        # the enclosed ones, near the wall
            dev = max(dev, np.abs(s["rho"][liquid] / 692.0 - 1.0).max())
            speed = max(speed, np.linalg.norm(s["u"][low_gas], axis=1).max())
        return dev, speed

    dev, speed = worst("carried")
    assert dev < 0.015 and speed < 10.0
    dev, speed = worst("wrong", "physics.momentum.carry_inclusions=0", "physics.surface_tension.inclusion_size=0")
    assert dev > 0.03 and speed > 10.0                    # twice the density bound, and faster
