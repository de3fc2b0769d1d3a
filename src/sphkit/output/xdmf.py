"""XDMF sidecar so ParaView (and VisIt) open result.h5 as a time series of point clouds."""
from __future__ import annotations

from pathlib import Path

_NUMBER = {"f": "Float", "i": "Int", "u": "UInt"}


def write_xdmf(path: Path, h5_name: str, snapshots, dim: int) -> None:
    """One Polyvertex grid per snapshot; vectors as Vector (3D) or Matrix (1D/2D) attributes."""
    geo = {1: "X", 2: "XY", 3: "XYZ"}[dim]
    out = ['<?xml version="1.0" ?>', '<Xdmf Version="3.0">', "<Domain>",
           '<Grid Name="particles" GridType="Collection" CollectionType="Temporal">']
    for name, t, step, shapes in snapshots:
        n = shapes["x"][0][0]
        base = f"{h5_name}:/snapshots/{name}"
        out.append(f'<Grid Name="step{step}" GridType="Uniform">')
        out.append(f'<Time Value="{t:.10g}"/>')
        out.append(f'<Topology TopologyType="Polyvertex" NumberOfElements="{n}"/>')
        out.append(f'<Geometry GeometryType="{geo}">')
        out.append(f'<DataItem Dimensions="{n} {dim}" NumberType="Float" Precision="8" '
                   f'Format="HDF">{base}/x</DataItem></Geometry>')
        for key, (shape, dtype) in shapes.items():
            if key == "x":
                continue
            kind = _NUMBER.get(dtype.kind, "Float")
            if len(shape) == 1:
                atype, dims = "Scalar", f"{n}"
            else:
                atype, dims = ("Vector" if shape[1] == 3 else "Matrix"), f"{n} {shape[1]}"
            out.append(f'<Attribute Name="{key}" AttributeType="{atype}" Center="Node">')
            out.append(f'<DataItem Dimensions="{dims}" NumberType="{kind}" '
                       f'Precision="{dtype.itemsize}" Format="HDF">{base}/{key}</DataItem>')
            out.append("</Attribute>")
        out.append("</Grid>")
    out += ["</Grid>", "</Domain>", "</Xdmf>"]
    Path(path).write_text("\n".join(out) + "\n")
