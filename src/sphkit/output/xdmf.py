"""XDMF sidecar so ParaView (and VisIt) open result.h5 as a time series of point clouds."""
from __future__ import annotations

from pathlib import Path

_NUMBER = {"f": "Float", "i": "Int", "u": "UInt"}


def _item(dims: str, kind: str, precision: int, source: str) -> str:
    return (f'<DataItem Dimensions="{dims}" NumberType="{kind}" Precision="{precision}" '
            f'Format="HDF">{source}</DataItem>')


def _attribute(name: str, atype: str, body: str) -> list[str]:
    return [f'<Attribute Name="{name}" AttributeType="{atype}" Center="Node">', body, "</Attribute>"]


def _column(n: int, ncol: int, k: int, kind: str, precision: int, source: str) -> str:
    """Column k of an (n, ncol) dataset as an (n, 1) hyperslab (start, stride, count rows)."""
    return (f'<DataItem ItemType="HyperSlab" Dimensions="{n} 1" Type="HyperSlab">'
            f'<DataItem Dimensions="3 2" Format="XML">0 {k} 1 1 {n} 1</DataItem>'
            f"{_item(f'{n} {ncol}', kind, precision, source)}</DataItem>")


def write_xdmf(path: Path, h5_name: str, snapshots, dim: int) -> None:
    """One Polyvertex grid per snapshot. A spatial vector field (declared with components
    "dim": u, the interface normal) is a Vector (readers pad 2D vectors to three components);
    any other multi-column field (rho_wall, one column per phase) is one Scalar per column,
    `name_k`. (Until December 2026 those were
    "Matrix" attributes, which ParaView's XDMF reader reads as a single tuple of n*k values:
    the velocity of a 2D run could not be coloured by or glyphed.)"""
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
        out.append(_item(f"{n} {dim}", "Float", 8, f"{base}/x") + "</Geometry>")
        for key, (shape, dtype, vector) in shapes.items():
            if key == "x":
                continue
            kind, precision, source = _NUMBER.get(dtype.kind, "Float"), dtype.itemsize, f"{base}/{key}"
            if len(shape) == 1:
                out += _attribute(key, "Scalar", _item(f"{n}", kind, precision, source))
            elif vector and dim > 1:
                out += _attribute(key, "Vector", _item(f"{n} {dim}", kind, precision, source))
            else:
                for k in range(shape[1]):
                    label = key if shape[1] == 1 else f"{key}_{k}"
                    out += _attribute(label, "Scalar", _column(n, shape[1], k, kind, precision, source))
        out.append("</Grid>")
    out += ["</Grid>", "</Domain>", "</Xdmf>"]
    Path(path).write_text("\n".join(out) + "\n")
