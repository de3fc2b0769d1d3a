"""HDF5 result file (h5py): one group per snapshot, the resolved case and versions as attributes."""
from __future__ import annotations

import json
import platform
from datetime import datetime, timezone
from pathlib import Path

import h5py
import numpy as np

from .. import __version__
from ..axisymmetric import GHOST


def versions() -> dict[str, str]:
    import numba
    import pluggy
    import pydantic
    return {"sphkit": __version__, "python": platform.python_version(), "numpy": np.__version__,
            "numba": numba.__version__, "h5py": h5py.__version__, "pydantic": pydantic.__version__,
            "pluggy": pluggy.__version__}


def open_for_writing(path: Path, mode: str) -> h5py.File:
    """The run is the file's only writer, so it takes no HDF5 file lock: with the lock, any
    reader holding the file open (a script, ParaView) made the next append fail and the run die."""
    return h5py.File(path, mode, locking=False)


class ResultFile:
    """Appends snapshots to DIR/result.h5 and keeps the list for the XDMF sidecar."""

    def __init__(self, path: Path, case_json: str, fields: list[str] | None, phase_names: list[str] = ()):
        self.path = Path(path)
        self.fields = fields
        #: (group, t, step, {field: (shape, dtype, is a spatial vector)}) for the XDMF sidecar
        self.snapshots: list[tuple[str, float, int, dict[str, tuple]]] = []
        with open_for_writing(self.path, "w") as f:
            f.attrs["case"] = case_json
            f.attrs["versions"] = json.dumps(versions())
            f.attrs["created"] = datetime.now(timezone.utc).isoformat()
            f.attrs["phase_names"] = json.dumps(list(phase_names))  # the field `phase` indexes these
            f.create_group("snapshots")

    @classmethod
    def reopen(cls, path: Path, fields: list[str] | None, upto_step: int) -> "ResultFile":
        """Continue a file after a resume: snapshots written after `upto_step` (by the run that
        was killed after its last checkpoint) are removed and will be written again."""
        self = cls.__new__(cls)
        self.path, self.fields, self.snapshots = Path(path), fields, []
        with open_for_writing(self.path, "a") as f:
            for name in sorted(f["snapshots"]):
                g = f["snapshots"][name]
                if "step" not in g.attrs or "x" not in g or int(g.attrs["step"]) > upto_step:
                    del f["snapshots"][name]
                    continue
                shapes = {k: (g[k].shape, g[k].dtype, bool(g[k].attrs.get("vector", k == "u"))) for k in g}
                self.snapshots.append((name, float(g.attrs["time"]), int(g.attrs["step"]), shapes))
        return self

    def write(self, particles, t: float, step: int) -> str:
        """Write every (or the chosen) field of the current state; return the group name."""
        name = f"{len(self.snapshots):06d}"
        shapes = {}
        with open_for_writing(self.path, "a") as f:
            g = f["snapshots"].create_group(name)
            g.attrs["time"] = t
            g.attrs["step"] = step
            order = np.argsort(particles["id"], kind="stable")  # stable ids across snapshots
            order = order[particles["mobile"][order] != GHOST]  # an axisymmetric run's mirrors are not written
            g.attrs["n"] = order.size
            for key, arr in particles.arrays.items():
                if self.fields is not None and key not in self.fields and key not in ("x", "id", "phase"):
                    continue
                data = g.create_dataset(key, data=arr[order], compression="gzip", compression_opts=1)
                vector = particles.fields[key].components == "dim" if key in particles.fields else False
                data.attrs["vector"] = vector  # a spatial vector (the XDMF sidecar's Vector attributes)
                shapes[key] = ((order.size,) + arr.shape[1:], arr.dtype, vector)
        self.snapshots.append((name, t, step, shapes))
        return name

    def write_series(self, group: str, series: dict[str, np.ndarray]) -> None:
        with open_for_writing(self.path, "a") as f:
            g = f.require_group("series").require_group(group)
            for key, arr in series.items():
                if key in g:
                    del g[key]
                g.create_dataset(key, data=np.asarray(arr))

    def write_attrs(self, **attrs) -> None:
        with open_for_writing(self.path, "a") as f:
            for k, v in attrs.items():
                f.attrs[k] = v
