"""Run outputs: HDF5 snapshots and attributes, the XDMF sidecar, summary.json, pictures,
and the stability guard that stops a blow-up and keeps what was written."""
import json
from pathlib import Path
import xml.etree.ElementTree as ET

import h5py
import pytest
import yaml

from conftest import CASES, still_water
from sphkit.cli import main


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("tg") / "out"
    code = main(["run", str(CASES / "taylor_green.yaml"), "--out", str(out), "--quiet",
                 "--set", "resolution.nx=12", "--set", "time.t_end=0.05",
                 "--set", "output.snapshots=3", "--set", "output.pictures=1"])
    assert code == 0
    return out


def test_result_file(run_dir):
    with h5py.File(run_dir / "result.h5") as f:
        snaps = f["snapshots"]
        assert list(snaps) == ["000000", "000001", "000002", "000003"]
        last = snaps["000003"]
        assert last.attrs["time"] == pytest.approx(0.05)
        assert last["x"].shape == (144, 2) and "rho" in last and "p" in last
        case = json.loads(f.attrs["case"])
        assert case["resolution"]["nx"] == 12  # the resolved case, overrides included
        assert "numba" in json.loads(f.attrs["versions"])
        assert "taylor_green" in f["series"]


def test_xdmf_sidecar_points_at_the_datasets(run_dir):
    root = ET.parse(run_dir / "result.xdmf").getroot()
    grids = root.findall(".//Grid[@GridType='Uniform']")
    assert len(grids) == 4
    items = [d.text for d in grids[-1].iter("DataItem")]
    assert "result.h5:/snapshots/000003/x" in items
    with h5py.File(run_dir / "result.h5") as f:
        for item in items:
            assert item.split(":", 1)[1] in f


def _tuples(item, f):
    """(tuples, components) a reader gets from an attribute's DataItem, hyperslabs resolved."""
    if item.get("ItemType") == "HyperSlab":
        start, stride, count = (list(map(int, r)) for r in
                                zip(*[iter(item.find("DataItem").text.split())] * 2))
        source = item.findall("DataItem")[1].text.split(":", 1)[1]
        data = f[source][start[0]::stride[0], start[1]::stride[1]][:count[0], :count[1]]
    else:
        data = f[item.text.split(":", 1)[1]][()]
    assert [int(d) for d in item.get("Dimensions").split()] == list(data.shape)
    return data.shape[0], (data.shape[1] if data.ndim > 1 else 1), data


def test_xdmf_attributes_have_one_tuple_per_particle(tmp_path):
    """Every attribute reads as one tuple per particle: a 2D vector as a Vector, a per-phase
    table (rho_wall, 2 columns in 2D like a vector) as one Scalar per column. Fails with the
    "Matrix" attributes written before December 2026, which ParaView's XDMF reader took as one
    tuple of n*k values (checked with VTK 9.7's vtkXdmfReader: u read as 1 tuple of 520)."""
    import numpy as np

    from sphkit.output.hdf5 import ResultFile
    from sphkit.output.xdmf import write_xdmf
    from sphkit.particles import CORE_FIELDS, Field, Particles

    n = 5
    P = Particles(2, n, list(CORE_FIELDS) + [Field("rho_wall", components=2)])
    P["u"][:] = np.arange(2 * n).reshape(n, 2)
    P["rho_wall"][:] = 100 + np.arange(2 * n).reshape(n, 2)
    P["id"][:] = np.arange(n)
    P["mobile"][:] = 1
    result = ResultFile(tmp_path / "result.h5", "{}", None)
    result.write(P, 0.0, 0)
    write_xdmf(tmp_path / "result.xdmf", "result.h5", result.snapshots, 2)
    grid = ET.parse(tmp_path / "result.xdmf").getroot().find(".//Grid[@GridType='Uniform']")
    attrs = {a.get("Name"): a for a in grid.iter("Attribute")}
    with h5py.File(tmp_path / "result.h5") as f:
        for name, a in attrs.items():
            tuples, comps, data = _tuples(a.find("DataItem"), f)
            assert tuples == n, name
            assert a.get("AttributeType") in ("Scalar", "Vector"), name
            assert comps == (2 if a.get("AttributeType") == "Vector" else 1), name
        assert attrs["u"].get("AttributeType") == "Vector"
        assert "rho_wall" not in attrs
        for k in range(2):
            assert _tuples(attrs[f"rho_wall_{k}"].find("DataItem"), f)[2].ravel() == pytest.approx(
                P["rho_wall"][:, k])


def test_summary_contract(run_dir):
    s = json.loads((run_dir / "summary.json").read_text())
    for key in ("case", "particles", "steps", "wall_s", "compile_s", "time_per_plugin_s", "metrics"):
        assert key in s
    for m in s["metrics"].values():
        assert set(m) == {"value", "reference", "error", "tolerance"}
    assert s["status"] == "completed" and s["particles"] == 144
    assert s["guards"]["fluid_paired_max"] < 0.1  # the still-water box does not pair


@pytest.mark.parametrize("value, table, unit", [
    (3e-4, "length", "µm"), (1.6e-3, "length", "mm"), (4.0, "length", "m"),
    (2.75e-3, "time", "ms"), (2.4e-6, "time", "µs"), (0.5, "time", "s"), (0.0, "time", "µs")])
def test_pictures_show_lengths_and_times_without_powers_of_ten(value, table, unit):
    """A 300 um scene's axes in um (in metres its ticks, -0.00015 to 0.00015, overlapped)."""
    from sphkit.output.pictures import _LENGTHS, _TIMES, unit_for

    scale, label = unit_for(value, _LENGTHS if table == "length" else _TIMES)
    assert label == unit
    assert value == 0.0 or 1.0 <= value * scale < 1000.0 or label in ("m", "s")


def test_a_picture_frames_the_view_and_a_bad_view_names_the_field(tmp_path, monkeypatch):
    """output.view frames a region (the axes' limits, in the picture's unit) and only the
    particles in it are drawn; a view with hi below lo is refused naming output.view."""
    import matplotlib.pyplot as plt

    from sphkit.case import CaseError

    raw = still_water()
    bad = dict(raw, output={"view": [[0.5, 0.0], [0.1, 1.0]]})
    with pytest.raises(CaseError, match="output.view"):
        from conftest import case_from
        case_from(bad)
    seen = {}
    real_savefig = plt.Figure.savefig

    def savefig(fig, path, *a, **k):
        ax = fig.axes[0]
        seen[Path(path).name] = (ax.get_xlim(), sum(len(c.get_offsets()) for c in ax.collections[1:]))  # [0]: walls
        return real_savefig(fig, path, *a, **k)

    monkeypatch.setattr(plt.Figure, "savefig", savefig)
    lo, hi = raw["domain"]["lo"], raw["domain"]["hi"]
    view = [[lo[0], lo[1]], [0.5 * (lo[0] + hi[0]), hi[1]]]
    for name, extra in (("all", []), ("half", ["--set", f"output.view={view}"])):
        path = tmp_path / "case.yaml"
        path.write_text(yaml.safe_dump(raw))
        assert main(["run", str(path), "--out", str(tmp_path / name), "--quiet", "--set", "time.t_end=1e-4",
                     "--set", "output.pictures=1", *extra]) == 0
        seen[name] = seen.pop("t0000.png")
    from sphkit.output.pictures import unit_for
    scale, _ = unit_for(view[1][1] - view[0][1])
    assert seen["half"][0] == pytest.approx((view[0][0] * scale, view[1][0] * scale))
    assert 0.4 < seen["half"][1] / seen["all"][1] < 0.6   # about half the fluid drawn


def test_series_share_a_panel_per_unit_and_the_time_takes_the_probes_scale(tmp_path):
    """A probe's SeriesAxes: series of one unit share a panel labelled with it, the time is drawn
    in t U/D; without it the time is in µs (not 1e-5 s) and all series share one panel."""
    import numpy as np
    from sphkit.api import SeriesAxes
    from sphkit.output.pictures import series_plot
    t = np.linspace(0.0, 7.5e-5, 20)
    data = {"t": t, "beta": 1 + t, "height": 1 - t, "apex": 2 - t, "heat": 3 + t}
    axes = SeriesAxes(2.5e-5, "t U/D [-]", units={"beta": "-", "height": "D", "apex": "D", "heat": "W/m"},
                      labels={"beta": "spreading factor"})
    labels = series_plot(tmp_path / "a.png", "impact", data, axes)
    assert labels == ["spreading factor [-]", "[D]", "heat [W/m]", "t U/D [-]"]
    assert series_plot(tmp_path / "b.png", "impact", data) == ["", "t [µs]"]
    assert (tmp_path / "a.png").stat().st_size > 0


def test_pictures(run_dir):
    pics = sorted(p.name for p in (run_dir / "pictures").glob("*.png"))
    assert "t0000.png" in pics and "final.png" in pics and "series_taylor_green.png" in pics


def test_blow_up_stops_with_message_and_keeps_snapshots(tmp_path, capsys):
    raw = still_water()
    raw["time"].update({"dt": 1e-2, "t_end": 2.0})  # 40x the acoustic limit
    path = tmp_path / "unstable.yaml"
    path.write_text(yaml.safe_dump(raw))
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--quiet"])
    assert code == 3
    assert "non-finite" in capsys.readouterr().err
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "unstable" and "non-finite" in s["message"]
    with h5py.File(out / "result.h5") as f:
        assert "000000" in f["snapshots"]


def test_progress_rate_and_eta_leave_out_compilation():
    """A first step of 100 s (compilation), then 1 s per step of 1e-3 s simulated: the ETA is
    that of the steady pace, not of the average since the start (which read 693 186 s once)."""
    import io
    from types import SimpleNamespace

    from sphkit.runner import Progress
    clock = SimpleNamespace(now=0.0)
    p = Progress(t_end=1.0, every_s=0.0, stream=io.StringIO(), clock=lambda: clock.now)
    sim = SimpleNamespace(t=1e-3, step=1, dt=1e-3, particles=SimpleNamespace(n=10))
    clock.now = 100.0
    p.first_step_done(sim)
    for k in range(2, 12):
        clock.now += 1.0
        sim.t, sim.step = k * 1e-3, k
        p.update(sim)
    steps_per_s, eta = p.rate_and_eta(sim.t, sim.step, clock.now)
    assert steps_per_s == pytest.approx(1.0)
    assert eta == pytest.approx((1.0 - 11e-3) / 1e-3, rel=1e-9)  # 989 s, not ~9000 s
    assert "ETA  989.0 s" in p.stream.getvalue().splitlines()[-1]


def test_guards_measure_density_deviation_and_particles_out_of_the_domain():
    import numpy as np

    from sphkit.guards import measure
    x = np.array([[0.5, 0.5], [1.2, 0.5], [0.5, -0.1], [-3.0, 0.5], [0.5, 0.5]])
    rho = np.array([1000.0, 1010.0, 1.2, 1.26, 2000.0])
    phase = np.array([0, 0, 1, 1, 0], dtype=np.int32)
    mobile = np.array([1, 1, 1, 1, 0], dtype=np.int8)  # the last, a wall, counts for nothing
    u = np.array([[0.0, 1.0], [0.0, 0.0], [30.0, 40.0], [0.0, 0.0], [99.0, 0.0]])
    c = np.array([10.0, 100.0])
    dev, out, mach = measure(rho, phase, mobile, np.array([1000.0, 1.2]), x, np.zeros(2), np.ones(2),
                             np.array([0, 1], np.int8), u, c)  # x periodic: only y bounds the domain
    assert dev == pytest.approx(0.05) and out == 1
    assert mach == pytest.approx(0.5)  # the gas particle's 50 m/s against its own c; the wall's 99 ignored


def test_a_too_soft_fluid_warns_and_the_summary_says_so(tmp_path):
    """Water at rest 5 cm deep with c = 2 m/s: hydrostatic compression rho g H / (rho c^2)
    ~ 12 %, far above the 3 % warning level; the default sound speed stays below 1 %."""
    from conftest import run_raw
    raw = still_water()
    raw["time"] = {"t_end": 1.0, "max_steps": 200}
    ok = run_raw(raw, tmp_path / "ok").summary["guards"]
    assert ok["max_density_deviation"] < 0.01 and not ok["warnings"]
    raw["phases"]["water"]["sound_speed"] = 2.0
    soft = run_raw(raw, tmp_path / "soft").summary["guards"]
    assert soft["max_density_deviation"] > 0.03
    assert "density deviates" in soft["warnings"][0]
    assert soft["fluid_outside_domain_max"] == 0


def test_a_failed_run_is_marked_and_never_blocks_its_rerun(tmp_path, monkeypatch, capsys):
    """An error during the run leaves summary.json with status 'failed' and exit 1 without a
    traceback; the same command then replaces it. A completed run is still never replaced
    without --overwrite."""
    import json

    import yaml

    from sphkit import cli
    from sphkit.simulation import Simulation

    case = tmp_path / "water.yaml"
    raw = still_water(8)
    raw["time"] = {"t_end": 2e-3}
    raw["output"] = {"snapshots": 1, "pictures": 0}
    case.write_text(yaml.safe_dump(raw))
    out = tmp_path / "run"
    argv = ["run", str(case), "--out", str(out), "--quiet"]

    def broken(self, t_stop):
        raise RuntimeError("disk full (simulated)")

    with monkeypatch.context() as m:
        m.setattr(Simulation, "advance", broken)
        assert cli.main(argv) == cli.EXIT_FAIL
    err = capsys.readouterr().err
    assert "the run failed: RuntimeError: disk full (simulated)" in err and "Traceback" not in err
    assert json.loads((out / "summary.json").read_text())["status"] == "failed"

    assert cli.main(argv) == cli.EXIT_OK                      # replaces the failed run
    assert "replacing the failed run" in capsys.readouterr().err
    assert json.loads((out / "summary.json").read_text())["status"] == "completed"
    assert cli.main(argv) == cli.EXIT_BAD_INPUT               # a completed run is kept
    assert "pass --overwrite" in capsys.readouterr().err


def test_sound_speed_from_the_fall_and_a_mach_warning(tmp_path):
    """A box of water 4 cm tall held 6 cm above the floor of its tank: the automatic sound
    speed comes from the 10 cm it can fall (10 sqrt(2 g 0.1) = 14.0 m/s), not its own 4 cm
    (8.9 m/s); and a sound speed set too low for that fall warns of the Mach number."""
    from conftest import case_from, run_raw
    raw = still_water()
    raw["bodies"][0].update({"lo": [0.03, 0.06], "hi": [0.07, 0.1]})
    raw["bodies"][0].pop("pressure")
    plan = case_from(raw)
    c = plan.physics_named("continuity").sound_speeds(plan.scene)["water"]
    assert c == pytest.approx(10 * (2 * 9.81 * 0.1) ** 0.5, rel=0.01)
    raw["phases"]["water"]["sound_speed"] = 3.0
    raw["time"] = {"t_end": 0.12, "max_steps": 3000}
    guards = run_raw(raw, tmp_path / "fall").summary["guards"]
    assert guards["max_mach"] > 0.3  # about sqrt(2 g 0.06) / 3 = 0.36 at the floor
    assert any("Mach number" in w for w in guards["warnings"])


def test_particles_in_pairs_are_counted_and_a_lattice_has_none():
    """The pairing guard: a square lattice has no pairs; the same lattice with every second
    column moved half a spacing towards its neighbour is all pairs; a pair of split daughters
    (half mass, 0.45 dx apart) is a pair only of its own spacing (0.71 dx), not of dx."""
    import numpy as np
    from scipy.spatial import cKDTree
    from sphkit.guards import PAIR_DISTANCE, paired_share

    def share(x, m):
        pairs = cKDTree(x).query_pairs(2.6, output_type="ndarray")
        a = np.concatenate([pairs[:, 0], pairs[:, 1]])
        b = np.concatenate([pairs[:, 1], pairs[:, 0]])
        order = np.argsort(a, kind="stable")
        a, b = a[order], b[order]
        offsets = np.searchsorted(a, np.arange(len(x) + 1)).astype(np.int64)
        r = np.linalg.norm(x[a] - x[b], axis=1)
        return paired_share(offsets, b.astype(np.int64), r, np.ones(len(x), np.int8), m, np.ones(len(x)),
                            2, PAIR_DISTANCE)

    g = np.stack(np.meshgrid(np.arange(10.0), np.arange(10.0), indexing="ij"), -1).reshape(-1, 2)
    ones = np.ones(len(g))
    assert share(g, ones) == 0.0
    moved = g.copy()
    moved[moved[:, 0] % 2 == 1, 0] -= 0.5
    assert share(moved, ones) == 1.0
    split = np.vstack([g, [[4.5, 4.5], [4.95, 4.5]]])  # two daughters in an open cell
    m = np.concatenate([ones, [0.5, 0.5]])
    assert share(split, m) == 0.0  # 0.45 > 0.6 x 0.71 = 0.42
    split[-1, 0] = 4.8  # 0.3 apart
    assert share(split, m) == pytest.approx(2 / len(split))


def test_a_particle_inside_a_wall_is_counted():
    """A fluid particle pushed into the floor (a wall inside the domain's bounds) is reported;
    the particles at rest above it are not (a false positive would flag every wall case)."""
    import numpy as np
    from conftest import case_from, still_water
    from sphkit.guards import Guards
    from sphkit.simulation import Simulation
    sim = Simulation(case_from(still_water(12)))
    sim.setup()
    guards = Guards.for_case(sim.case, stream=None)
    sim.evaluate()
    guards.check(sim)
    assert guards.in_walls == 0
    P = sim.particles
    fluid = np.flatnonzero(P["mobile"] == 1)
    wall = np.flatnonzero(P["mobile"] == 0)
    a = fluid[np.argmin(P["x"][fluid, 1])]
    below = wall[np.argmin(np.linalg.norm(P["x"][wall] - P["x"][a], axis=1))]
    P["x"][a] = P["x"][below] + 0.2 * sim.dx  # into the wall's lattice
    sim.evaluate()
    guards.check(sim)
    assert guards.in_walls == 1 and guards.summary()["fluid_in_walls_max"] == 1
    assert any("crossed a wall" in w for w in guards.warnings)


def test_fluid_in_tension_is_counted_and_warned_with_two_phases():
    """The share of fluid below zero absolute pressure goes into the guards; with two fluid
    phases (no free surface to excuse it) above 1 % it warns and names the background
    pressure. A drop at rest at its background pressure has none."""
    import numpy as np
    from conftest import case_from
    from sphkit.guards import Guards
    from sphkit.simulation import Simulation
    from sphkit.case import load_raw
    raw = load_raw(CASES / "drop_in_gas_rest.yaml", ["resolution.nx=16"])
    sim = Simulation(case_from(raw))
    sim.setup()
    assert len(sim.scene.fluid_phases) == 2
    guards = Guards.for_case(sim.case, stream=None)
    sim.evaluate()
    guards.check(sim)
    assert guards.tension == 0.0 and not guards.warnings
    P = sim.particles
    fluid = np.flatnonzero(P["mobile"] == 1)
    P["p"][fluid[::20]] = -1.0  # 5 % of the fluid in tension
    guards.check(sim)
    assert guards.tension == pytest.approx(fluid[::20].size / fluid.size)
    assert guards.summary()["fluid_below_zero_pressure_max"] == guards.tension
    assert any("below zero absolute pressure" in w and "p_background" in w for w in guards.warnings)
    # one fluid phase: a free surface dips below zero as a matter of course; counted, no warning
    sim = Simulation(case_from(still_water(12)))
    sim.setup()
    guards = Guards.for_case(sim.case, stream=None)
    sim.evaluate()
    P = sim.particles
    P["p"][np.flatnonzero(P["mobile"] == 1)[::10]] = -1.0
    guards.check(sim)
    assert guards.tension > 0.05 and not guards.warnings


def test_a_reader_holding_the_result_open_does_not_stop_the_run(tmp_path):
    """A user (a script, ParaView) reading result.h5 while the run appends: HDF5's file lock
    made the writer's next open fail with BlockingIOError, and the run died with it (seen on
    the 50 m/s impact, December 2026). The writer does not take the lock: it is the file's
    only writer."""
    import subprocess
    import sys

    import numpy as np

    from sphkit.output.hdf5 import ResultFile
    from sphkit.particles import CORE_FIELDS, Particles

    n = 4
    P = Particles(2, n, list(CORE_FIELDS))
    P["id"][:] = np.arange(n)
    P["mobile"][:] = 1
    result = ResultFile(tmp_path / "result.h5", "{}", None)
    result.write(P, 0.0, 0)
    # another process reads with h5py's default lock and holds the file until told to stop
    hold = ("import sys, h5py\n"
            f"f = h5py.File({str(tmp_path / 'result.h5')!r}, 'r')\n"
            "print(len(f['snapshots']), flush=True)\n"
            "sys.stdin.readline()\n")
    reader = subprocess.Popen([sys.executable, "-c", hold], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert reader.stdout.readline().strip() == "1"
        result.write(P, 1.0, 1)
        result.write_series("probe", {"t": np.arange(3.0)})
        result.write_attrs(status="completed")
    finally:
        reader.communicate("\n", timeout=30)
    with h5py.File(tmp_path / "result.h5", "r") as f:
        assert sorted(f["snapshots"]) == ["000000", "000001"]
        assert f.attrs["status"] == "completed"
