"""Revolve an axisymmetric run's section about its axis with VTK, the recipe of docs/axisymmetric.md.

ParaView's filters are VTK's: this script runs the same pipeline as the ParaView recipe
(XDMF reader -> Threshold on mobile = 1 -> Threshold on phase -> Delaunay 2D -> Extract Cells By Type (triangles) -> Transform, Rotate (90, 0, 0) ->
Rotational Extrusion, 360 deg) from Python, so the recipe is checked on this machine without
ParaView. It checks the result by two numbers that must agree: the volume enclosed by the
revolved surface (vtkMassProperties) and Pappus's volume 2 pi sum(r_c A) of the Delaunay section
it was swept from; and it reports the liquid's own ring volume sum(m/rho) beside them (the
Delaunay section joins particle centres, so it lies about dx/2 inside the drop's surface).

    python3 -m pip install vtk
    python3 benchmarks/revolve_axisymmetric.py RUN_DIR [--phase liquid] [--out revolved.png]
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import h5py
import numpy as np


def _threshold(vtk, source, array: str, value: int):
    """ParaView's Threshold: the points whose integer `array` equals value."""
    threshold = vtk.vtkThreshold()
    threshold.SetInputConnection(source.GetOutputPort())
    threshold.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, array)
    threshold.SetLowerThreshold(value - 0.5)
    threshold.SetUpperThreshold(value + 0.5)
    threshold.SetThresholdFunction(vtk.vtkThreshold.THRESHOLD_BETWEEN)
    return threshold


def revolve(run: Path, phase: str, resolution: int = 72):
    """The revolved surface of the phase's Delaunay section at the last snapshot, and the numbers."""
    import vtk

    summary = json.loads((run / "summary.json").read_text())
    if summary["dimension"] != "axisymmetric":
        raise SystemExit(f"{run}: dimension {summary['dimension']}, not axisymmetric")
    index = summary["phase_names"].index(phase)
    dx = summary["dx"]

    reader = vtk.vtkXdmfReader()
    reader.SetFileName(str(run / "result.xdmf"))
    reader.UpdateInformation()
    times = reader.GetOutputInformation(0).Get(vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    reader.UpdateTimeStep(times[-1])
    fluid = _threshold(vtk, reader, "mobile", 1)  # wall particles carry a phase number too
    phase_only = _threshold(vtk, fluid, "phase", index)
    points = vtk.vtkGeometryFilter()
    points.SetInputConnection(phase_only.GetOutputPort())
    section = vtk.vtkDelaunay2D()
    section.SetInputConnection(points.GetOutputPort())
    section.SetAlpha(2.0 * dx)  # follow the outline, not the convex hull
    only_triangles = vtk.vtkExtractCellsByType()  # Delaunay's alpha also gives stray edges
    only_triangles.SetInputConnection(section.GetOutputPort())
    only_triangles.AddCellType(vtk.VTK_TRIANGLE)
    surface_of_section = vtk.vtkGeometryFilter()
    surface_of_section.SetInputConnection(only_triangles.GetOutputPort())
    rotate = vtk.vtkTransform()
    rotate.RotateX(90.0)  # the run's z (VTK's y) becomes VTK's z, the extrusion axis
    transform = vtk.vtkTransformFilter()
    transform.SetTransform(rotate)
    transform.SetInputConnection(surface_of_section.GetOutputPort())
    extrude = vtk.vtkRotationalExtrusionFilter()
    extrude.SetInputConnection(transform.GetOutputPort())
    extrude.SetResolution(resolution)
    extrude.SetAngle(360.0)
    extrude.CappingOff()
    triangles = vtk.vtkTriangleFilter()
    triangles.SetInputConnection(extrude.GetOutputPort())
    clean = vtk.vtkCleanPolyData()
    clean.SetInputConnection(triangles.GetOutputPort())
    orient = vtk.vtkPolyDataNormals()  # consistent outward normals for the enclosed volume
    orient.SetInputConnection(clean.GetOutputPort())
    orient.ConsistencyOn()
    orient.AutoOrientNormalsOn()
    orient.SplittingOff()
    mass = vtk.vtkMassProperties()
    mass.SetInputConnection(orient.GetOutputPort())
    mass.Update()

    sec = surface_of_section.GetOutput()
    pts = np.array([sec.GetPoint(i) for i in range(sec.GetNumberOfPoints())])
    pappus = 0.0
    area = 0.0
    for c in range(sec.GetNumberOfCells()):
        cell = sec.GetCell(c)
        if cell.GetNumberOfPoints() != 3:
            continue
        p = pts[[cell.GetPointId(k) for k in range(3)], :2]
        e1, e2 = p[1] - p[0], p[2] - p[0]
        a = 0.5 * abs(e1[0] * e2[1] - e1[1] * e2[0])
        area += a
        pappus += 2.0 * math.pi * p[:, 0].mean() * a
    with h5py.File(run / "result.h5", "r") as f:
        last = sorted(f["snapshots"])[-1]
        g = f["snapshots"][last]
        sel = (g["phase"][:] == index) & (g["mobile"][:] == 1)
        ring_volume = float(np.sum(g["m"][:][sel] / g["rho"][:][sel]))
    surface = orient.GetOutput()
    numbers = {"time": times[-1], "particles": int(points.GetOutput().GetNumberOfPoints()),
               "section_triangles": int(sec.GetNumberOfCells()), "section_area": area,
               "surface_triangles": int(surface.GetNumberOfCells()),
               "bounds": surface.GetBounds(), "revolved_volume": mass.GetVolume(),
               "pappus_volume": pappus, "ring_volume": ring_volume, "dx": dx}
    return surface, numbers


def picture(surface, path: Path, title: str) -> None:
    """The revolved surface (matplotlib; the dark seam is the thin tube the first column of
    particles sweeps about the axis)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pts = np.array([surface.GetPoint(i) for i in range(surface.GetNumberOfPoints())]) * 1e6
    tri = [[surface.GetCell(c).GetPointId(k) for k in range(3)] for c in range(surface.GetNumberOfCells())]
    tri = np.array(tri)
    fig = plt.figure(figsize=(5, 5))
    ax = fig.add_subplot(projection="3d")
    ax.plot_trisurf(pts[:, 0], pts[:, 1], pts[:, 2], triangles=tri, color="tab:blue",
                    edgecolor="none", alpha=0.9, shade=True)
    lim = np.abs(pts).max()
    ax.set(xlim=(-lim, lim), ylim=(-lim, lim), zlim=(pts[:, 2].min(), pts[:, 2].max()),
           xlabel="x [um]", ylabel="y [um]", zlabel="z [um]", title=title)
    ax.view_init(elev=20, azim=60)
    ax.set_box_aspect((1, 1, (pts[:, 2].max() - pts[:, 2].min()) / (2 * lim)))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--phase", default="liquid")
    ap.add_argument("--out", type=Path, default=None, help="picture of the revolved surface (PNG)")
    args = ap.parse_args()
    surface, n = revolve(args.run, args.phase)
    for key, value in n.items():
        print(f"{key}: {value}")
    print(f"revolved / Pappus volume - 1: {n['revolved_volume'] / n['pappus_volume'] - 1:+.2e}")
    print(f"revolved / ring volume - 1: {n['revolved_volume'] / n['ring_volume'] - 1:+.3f}")
    if args.out:
        picture(surface, args.out, f"{args.run.name}: {args.phase}, revolved about the axis")
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
