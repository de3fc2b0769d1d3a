"""`sphkit sweep`: validation before anything runs, a LocalCluster sweep killed and restarted
(every point done once), and the same table from a separately started scheduler + worker."""
from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from conftest import ROOT

from sphkit.cli import main
from sphkit.sweep.state import read_log
from sphkit.sweep.table import read_csv

TINY = ROOT / "cases" / "sweeps" / "tiny.yaml"
BIN = Path(sys.executable).parent
ENV = {**os.environ, "NUMBA_NUM_THREADS": "1", "SPHKIT_THREADS": "1"}


def sweep_cmd(out: Path, *extra: str) -> list[str]:
    return [str(BIN / "sphkit"), "sweep", str(TINY), "--out", str(out), "--dashboard-address", ":0", *extra]


def group_alive(pgid: int) -> list[psutil.Process]:
    """Processes of a process group that still run (zombies aside)."""
    alive = []
    for p in psutil.process_iter(["status"]):
        try:
            if os.getpgid(p.pid) == pgid and p.info["status"] != psutil.STATUS_ZOMBIE:
                alive.append(p)
        except (ProcessLookupError, psutil.Error):
            pass
    return alive


def kill_group(proc: subprocess.Popen, timeout: float = 10.0) -> None:
    """SIGKILL a subprocess started in its own session, and wait until its group is gone."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait(timeout=timeout)
    deadline = time.monotonic() + timeout
    while group_alive(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.1)


def write_sweep(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "sweep.yaml"
    path.write_text(text.replace("BASE", str(ROOT / "cases" / "taylor_green.yaml")))
    return path


# --- validation ------------------------------------------------------------------------------

def test_bad_point_exits_2_naming_point_and_field(tmp_path, capsys):
    sweep = write_sweep(tmp_path, "base: BASE\nset: {time.t_end: 0.01}\n"
                                  "grid: {resolution.h_over_dx: [1.3, 5.0], resolution.nx: [16]}\n")
    out = tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "1 of 2 points" in err and "nothing was run" in err
    assert "point 1 (resolution.h_over_dx=5.0, resolution.nx=16)" in err
    assert "resolution.h_over_dx: Input should be less than or equal to 3" in err
    assert "point 0" not in err
    assert not out.exists()                                   # nothing ran, nothing written


def test_bad_sweep_file_and_unknown_key(tmp_path, capsys):
    sweep = write_sweep(tmp_path, "base: BASE\ngird: {resolution.nx: [16]}\n")
    assert main(["sweep", str(sweep), "--check"]) == 2
    err = capsys.readouterr().err
    assert "gird: unknown field; did you mean 'grid'?" in err
    sweep = write_sweep(tmp_path, "base: BASE\npoints: [{resolution.nxx: 16}]\n")
    assert main(["sweep", str(sweep), "--check"]) == 2
    err = capsys.readouterr().err
    assert "point 0 (resolution.nxx=16)" in err and "did you mean 'resolution.nx'" in err


def test_points_times_grid_and_stable_ids(tmp_path, capsys):
    from sphkit.sweep import load_sweep
    text = ("base: BASE\nset: {time.t_end: 0.01}\npoints: [{resolution.nx: 16}, {resolution.nx: 20}]\n"
            "grid: {phases.fluid.mu: [0.01, 0.02, 0.03]}\n")
    a = load_sweep(write_sweep(tmp_path, text))
    assert len(a.points) == 6 and a.keys == ["resolution.nx", "phases.fluid.mu"]
    assert a.points[4].swept == {"resolution.nx": 20, "phases.fluid.mu": 0.02}
    b = load_sweep(write_sweep(tmp_path, text.replace("0.01, 0.02, 0.03", "0.02")))
    assert {p.id for p in b.points} <= {p.id for p in a.points}     # ids do not depend on the index
    c = load_sweep(write_sweep(tmp_path, text.replace("t_end: 0.01", "t_end: 0.02")))
    assert not {p.id for p in c.points} & {p.id for p in a.points}  # a changed common set: new ids
    assert main(["sweep", str(tmp_path / "sweep.yaml"), "--check"]) == 0
    assert a.points[0].id.startswith("nx16-mu0.01-")


# --- LocalCluster: kill after the first point, restart -----------------------------------------

@pytest.fixture(scope="module")
def killed_and_restarted(tmp_path_factory):
    """Run the tiny sweep on one worker, SIGKILL the whole process group as soon as the first
    point has finished, then run the same command again. Returns what was seen."""
    out = tmp_path_factory.mktemp("sweep") / "out"
    bare = {k: v for k, v in ENV.items() if k not in ("NUMBA_NUM_THREADS", "SPHKIT_THREADS")}
    proc = subprocess.Popen(sweep_cmd(out, "--workers", "1"), env=bare, start_new_session=True,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        deadline = time.monotonic() + 120
        while not any(e["event"] == "finish" for e in read_log(out)):
            assert proc.poll() is None, proc.stdout.read().decode()
            assert time.monotonic() < deadline, "no point finished in 120 s"
            time.sleep(0.02)
        deadline = time.monotonic() + 10  # and, to test resuming, until the next has a checkpoint
        while time.monotonic() < deadline and proc.poll() is None and not any(
                (d / "checkpoint.pkl").exists() and not (d / "summary.json").exists()
                for d in (out / "points").iterdir()):
            time.sleep(0.02)
        workers = [c.pid for c in psutil.Process(proc.pid).children(recursive=True)]
    finally:
        kill_group(proc)
    left = group_alive(proc.pid)
    assert not left, f"processes of the killed sweep still run: {left}"
    assert workers and not any(psutil.pid_exists(p) and psutil.Process(p).status() != psutil.STATUS_ZOMBIE
                               for p in workers)
    points = sorted((out / "points").iterdir())
    before = {}
    for d in points:
        s = d / "summary.json"
        before[d.name] = {"finished": s.exists(), "checkpoint": (d / "checkpoint.pkl").exists(),
                          "mtime": s.stat().st_mtime_ns if s.exists() else None,
                          "summary": s.read_text() if s.exists() else None}
    t0 = time.monotonic()
    again = subprocess.run(sweep_cmd(out, "--workers", "1"), env=bare, capture_output=True, text=True,
                           timeout=180)
    return {"out": out, "before": before, "rc": again.returncode, "log": again.stderr + again.stdout,
            "restart_s": time.monotonic() - t0}


def test_killed_sweep_restarts_and_runs_every_point_once(killed_and_restarted):
    r = killed_and_restarted
    assert r["rc"] == 0, r["log"]
    before, out = r["before"], r["out"]
    finished = [k for k, v in before.items() if v["finished"]]
    assert finished, "the kill came before any point had finished"
    assert any(v["checkpoint"] and not v["finished"] for v in before.values()), \
        "the kill found no interrupted point with a checkpoint: resuming was not tested"
    manifest = json.loads((out / "sweep.json").read_text())
    ids = [p["id"] for p in manifest["points"]]
    assert len(ids) == 4
    events = read_log(out)
    sessions = list(dict.fromkeys(e["session"] for e in events))
    assert len(sessions) == 2
    second = [e for e in events if e["session"] == sessions[1]]
    for pid in ids:
        summary = out / "points" / pid / "summary.json"
        assert json.loads(summary.read_text())["status"] == "completed"
        submits = [e for e in second if e["event"] == "submit" and e["point"] == pid]
        finishes = [e for e in second if e["event"] == "finish" and e["point"] == pid]
        if pid in finished:  # done before the kill: skipped, not rerun
            assert not submits and not finishes
            assert any(e["event"] == "skip" and e["point"] == pid for e in second)
            assert summary.stat().st_mtime_ns == before[pid]["mtime"]
            assert summary.read_text() == before[pid]["summary"]
        else:                # run (or resumed) exactly once after the restart
            assert len(submits) == 1 and len(finishes) == 1, second
            expected = "resume" if before.get(pid, {}).get("checkpoint") else "fresh"
            assert submits[0]["action"] == expected
            assert finishes[0]["status"] == "completed"
    # the sweep made its workers single-threaded by itself (its own environment had no setting)
    assert {(e["threads"], e["numba_threads"]) for e in events if e["event"] == "finish"} == {(1, 1)}
    rows = read_csv(out / "results.csv")
    assert [r["point"] for r in rows] == ids
    assert all(r["status"] == "completed" and float(r["metric.l1_speed"]) > 0 for r in rows)
    assert (out / "plots" / "regime_map.png").stat().st_size > 1000


def test_rerun_of_a_finished_sweep_runs_nothing(killed_and_restarted, capsys):
    out = killed_and_restarted["out"]
    n = len(read_log(out))
    assert main(["sweep", str(TINY), "--out", str(out)]) == 0      # no cluster is started
    assert "4 finished (skipped)" in capsys.readouterr().err
    assert not any(e["event"] in ("submit", "finish") for e in read_log(out)[n:])
    import sphkit.sweep
    rows = sphkit.sweep.run(TINY, out)                             # the Python API: the same
    assert [r["status"] for r in rows] == ["completed"] * 4
    assert [r["point"] for r in rows] == [r["point"] for r in read_csv(out / "results.csv")]


def test_finished_points_of_a_changed_base_case_stop_the_sweep(killed_and_restarted, tmp_path, capsys):
    """The same sweep file next to an edited copy of its base case: the same point ids, but the
    finished runs were made for the old case, so the sweep refuses (exit 2) before running."""
    (tmp_path / "sweeps").mkdir()
    (tmp_path / "sweeps" / "tiny.yaml").write_text(TINY.read_text())
    base = (ROOT / "cases" / "taylor_green.yaml").read_text()
    (tmp_path / "taylor_green.yaml").write_text(base.replace("coefficient: 2.0", "coefficient: 1.5"))
    out = killed_and_restarted["out"]
    n = len(read_log(out))
    assert main(["sweep", str(tmp_path / "sweeps" / "tiny.yaml"), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "4 finished points were run for a different case" in err and "point 0 (resolution.nx=24" in err
    assert len(read_log(out)) == n                              # nothing ran


def test_second_sweep_into_the_same_out_is_refused(tmp_path):
    from sphkit.sweep.state import Busy, sweep_lock
    with sweep_lock(tmp_path):
        with pytest.raises(Busy, match=f"pid {os.getpid()}"):
            with sweep_lock(tmp_path):
                pass
    with sweep_lock(tmp_path):                                   # released after the session
        pass


# --- a separately started scheduler and worker -----------------------------------------------

def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def scheduler(tmp_path):
    """`dask scheduler` + one `dask worker --nthreads 1` on this machine; both killed after."""
    from distributed import Client
    address = f"tcp://127.0.0.1:{free_port()}"
    procs = [subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port",
                               address.rsplit(":", 1)[1], "--no-dashboard"], env=ENV, cwd=tmp_path,
                              start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        procs.append(subprocess.Popen([str(BIN / "dask"), "worker", address, "--nthreads", "1",
                                       "--nworkers", "1", "--no-dashboard"], env=ENV, cwd=tmp_path,
                                      start_new_session=True, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL))
        with Client(address, timeout="60s") as client:
            client.wait_for_workers(1, timeout=60)
        yield address
    finally:
        for p in reversed(procs):
            kill_group(p)


def test_sweep_on_a_running_scheduler_gives_the_same_table(scheduler, killed_and_restarted, tmp_path):
    out = tmp_path / "on_scheduler"
    run = subprocess.run(sweep_cmd(out, "--scheduler", scheduler), env=ENV, capture_output=True,
                         text=True, timeout=180)
    assert run.returncode == 0, run.stderr
    assert f"scheduler {scheduler} (1 workers)" in run.stderr
    local = read_csv(killed_and_restarted["out"] / "results.csv")
    remote = read_csv(out / "results.csv")
    assert list(remote[0]) == list(local[0])                     # same columns
    timing = {"wall_s", "compile_s"}
    for a, b in zip(local, remote, strict=True):
        assert {k: v for k, v in a.items() if k not in timing} == {k: v for k, v in b.items() if k not in timing}
    assert all(float(r["wall_s"]) > 0 for r in remote)


# --- the table and plots from run directories --------------------------------------------------

def test_table_takes_string_metrics_and_outcome(tmp_path):
    """An `outcome` metric and a metric that is a number in one run and a string in another:
    CSV and Parquet both hold them (the mixed column as text), and the map marks each outcome."""
    pd = pytest.importorskip("pandas")
    pytest.importorskip("pyarrow")
    from sphkit.sweep import load_sweep
    from sphkit.sweep.report import report
    sweep = load_sweep(write_sweep(tmp_path, "base: BASE\ngrid: {resolution.nx: [16, 20, 24]}\n"
                                             "plots: {map: {x: resolution.nx, y: metric.beta}}\n"))
    out = tmp_path / "out"
    summaries = [
        {"status": "completed", "particles": 10, "steps": 3, "wall_s": 1.0,
         "metrics": {"outcome": {"value": "deposition"}, "beta": {"value": 1.5}, "mixed": {"value": 2.0}}},
        {"status": "completed", "particles": 10, "steps": 4, "wall_s": 2.0,
         "metrics": {"outcome": {"value": "splash"}, "beta": {"value": 2.5}, "mixed": {"value": "n/a"}}},
        {"status": "failed", "message": "RuntimeError: boom"},
    ]
    for p, s in zip(sweep.points, summaries):
        d = out / "points" / p.id
        d.mkdir(parents=True)
        (d / "summary.json").write_text(json.dumps(s))
    written = report(sweep, out)
    assert main(["sweep", str(tmp_path / "sweep.yaml"), "--out", str(out), "--collect-only"]) == 3  # one failed
    assert out / "plots" / "regime_map.png" in written and out / "plots" / "metric_beta.png" in written
    rows = read_csv(out / "results.csv")
    assert [r["outcome"] for r in rows] == ["deposition", "splash", ""]
    assert [r["status"] for r in rows] == ["completed", "completed", "failed"]
    assert [r["particle_steps"] for r in rows] == ["30", "40", ""]
    assert rows[2]["message"] == "RuntimeError: boom" and "metric.outcome" not in rows[0]
    frame = pd.read_parquet(out / "results.parquet")
    assert list(frame["metric.mixed"][:2]) == ["2.0", "n/a"]
    assert list(frame["metric.beta"][:2]) == [1.5, 2.5] and frame["resolution.nx"].tolist() == [16, 20, 24]


@pytest.mark.slow  # about 15 s alone, 37 s on a busy machine: the suite keeps under five minutes
def test_unstable_point_is_recorded_and_rerun_only_with_retry_failed(tmp_path):
    """A point that goes unstable (a fixed dt far too large) is in the table as such, exit 3;
    the same command leaves it alone; --retry-failed runs it again."""
    sweep = write_sweep(tmp_path, "base: BASE\nset: {time.t_end: 0.2, resolution.nx: 16, output.pictures: 0}\n"
                                  "points: [{time.dt: 0.002}, {time.dt: 0.05}]\n")
    out = tmp_path / "out"
    cmd = [str(BIN / "sphkit"), "sweep", str(sweep), "--out", str(out), "--dashboard-address", ":0"]
    first = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=120)
    assert first.returncode == 3, first.stderr
    rows = read_csv(out / "results.csv")
    assert [r["status"] for r in rows] == ["completed", "unstable"]
    assert "non-finite" in rows[1]["message"]
    again = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=120)
    assert again.returncode == 3 and "1 failed before (kept; --retry-failed reruns them)" in again.stderr
    retry = subprocess.run(cmd + ["--retry-failed"], env=ENV, capture_output=True, text=True, timeout=120)
    assert retry.returncode == 3
    sessions = {}
    for e in read_log(out):
        if e["event"] == "submit":
            sessions.setdefault(e["session"], []).append(e["point"])
    runs = list(sessions.values())
    assert len(runs) == 2 and len(runs[0]) == 2 and runs[1] == [rows[1]["point"]]   # the retry ran only it
