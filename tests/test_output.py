"""Run outputs: HDF5 snapshots and attributes, the XDMF sidecar, summary.json, pictures,
and the stability guard that stops a blow-up and keeps what was written."""
import json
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


def test_summary_contract(run_dir):
    s = json.loads((run_dir / "summary.json").read_text())
    for key in ("case", "particles", "steps", "wall_s", "compile_s", "time_per_plugin_s", "metrics"):
        assert key in s
    for m in s["metrics"].values():
        assert set(m) == {"value", "reference", "error", "tolerance"}
    assert s["status"] == "completed" and s["particles"] == 144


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
