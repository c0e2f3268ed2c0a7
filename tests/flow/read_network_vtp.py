#!/usr/bin/python3
"""usage: read_network_vtp.py OUT_DIR

Reads the network.vtp of an `hfdem flow` run with VTK's own reader
(python3-vtk9) and checks it against flow_summary.json and nodes.csv:
point and line counts, the arrays, the coordinates, the pressures and the
segment flows. Exit 0 when all agree."""
import csv
import json
import os
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

out = sys.argv[1]
summary = json.load(open(os.path.join(out, "flow_summary.json")))
r = vtk.vtkXMLPolyDataReader()
r.SetFileName(os.path.join(out, "network.vtp"))
r.Update()
net = r.GetOutput()
errors = []
if net.GetNumberOfPoints() != summary["nodes"]:
    errors.append(f"points {net.GetNumberOfPoints()} != nodes {summary['nodes']}")
if net.GetNumberOfLines() != summary["segments"]:
    errors.append(f"lines {net.GetNumberOfLines()} != segments {summary['segments']}")
for name in ("pressure", "head", "aperture", "cluster", "fixed", "sides", "boundary_flow"):
    if net.GetPointData().GetArray(name) is None:
        errors.append(f"point array {name} missing")
need = ["flow", "aperture", "length", "conductance", "fracture"]
if summary.get("dimension") == 3:
    need += ["width", "area"]
for name in need:
    if net.GetCellData().GetArray(name) is None:
        errors.append(f"cell array {name} missing")
if not errors:
    xyz = vtk_to_numpy(net.GetPoints().GetData())
    rows = list(csv.DictReader(open(os.path.join(out, "nodes.csv"))))
    ref = np.array([[float(x["x"]), float(x["y"]), float(x["z"])] for x in rows])
    if xyz.shape != ref.shape or np.max(np.abs(xyz - ref)) > 1e-12 * max(1.0, np.max(np.abs(ref))):
        errors.append("point coordinates differ from nodes.csv")
    p = vtk_to_numpy(net.GetPointData().GetArray("pressure"))
    pref = np.array([float(x["pressure"]) for x in rows])
    if np.nanmax(np.abs(p - pref)) > 1e-12 * max(1.0, np.nanmax(np.abs(pref))):
        errors.append("pressures differ from nodes.csv")
    if summary.get("dimension") == 3 and np.ptp(xyz[:, 2]) <= 0:
        errors.append("a 3-D network with all nodes at one z")
    # Each line's flow is its conductance times the pressure drop.
    lines = vtk_to_numpy(net.GetLines().GetConnectivityArray()).reshape(-1, 2)
    q = vtk_to_numpy(net.GetCellData().GetArray("flow"))
    c = vtk_to_numpy(net.GetCellData().GetArray("conductance"))
    qref = c * (p[lines[:, 0]] - p[lines[:, 1]])
    ok = np.isfinite(qref)
    if np.max(np.abs(q[ok] - qref[ok])) > 1e-9 * max(np.max(np.abs(q[ok])), 1e-300):
        errors.append("segment flows are not C (p_a - p_b)")
# 3-D cases: the clipped fracture polygons, one per fracture inside the box.
if summary.get("dimension") == 3:
    fr = vtk.vtkXMLPolyDataReader()
    fr.SetFileName(os.path.join(out, "fractures.vtp"))
    fr.Update()
    poly = fr.GetOutput()
    inside = summary["fractures"] - len(summary["fractures_outside"])
    if poly.GetNumberOfPolys() != inside:
        errors.append(f"fracture polygons {poly.GetNumberOfPolys()} != fractures inside {inside}")
    else:
        iso = vtk_to_numpy(poly.GetCellData().GetArray("isolated"))
        ids = vtk_to_numpy(poly.GetCellData().GetArray("fracture"))
        if sorted(ids[iso == 1].tolist()) != sorted(summary["fractures_isolated"]):
            errors.append("isolated fractures in fractures.vtp differ from the summary")
        area = vtk_to_numpy(poly.GetCellData().GetArray("area"))
        # VTK's own polygon areas against ours
        cells = vtk.vtkCellSizeFilter()
        cells.SetInputData(poly)
        cells.SetComputeArea(True)
        cells.Update()
        va = vtk_to_numpy(cells.GetOutput().GetCellData().GetArray("Area"))
        if np.max(np.abs(va - area) / area) > 1e-9:
            errors.append("fracture areas differ from VTK's")
if errors:
    print("\n".join(errors))
    sys.exit(1)
extra = f", {poly.GetNumberOfPolys()} fracture polygons" if summary.get("dimension") == 3 else ""
print(f"ok: {net.GetNumberOfPoints()} nodes, {net.GetNumberOfLines()} segments{extra}")
