#!/usr/bin/python3
"""usage: read_vtk.py RUN_DIR R_MIN R_MAX [P_WELL]

Reads an hfdem run's VTK output with VTK's own reader (python3-vtk9) and
checks it against what hfdem wrote in summary.json. Exit 0 when all agree."""
import json
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

run = sys.argv[1]
summary = json.load(open(os.path.join(run, "summary.json")))


def last_file(pvd):
    root = ET.parse(os.path.join(run, pvd)).getroot()
    sets = root.find("Collection").findall("DataSet")
    return os.path.join(run, sets[-1].get("file")), float(sets[-1].get("timestep")), len(sets)


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


errors = []
pfile, ptime, nsnap = last_file("particles.pvd")
g = read(pfile)
if g.GetNumberOfPoints() != summary["particles"]:
    errors.append(f"points {g.GetNumberOfPoints()} != particles {summary['particles']}")
if abs(ptime - summary["time"]) > 1e-9 * max(1.0, summary["time"]):
    errors.append(f"last snapshot time {ptime} != final time {summary['time']}")
pd = g.GetPointData()
for name in ("id", "radius", "displacement", "velocity", "broken_bonds"):
    if pd.GetArray(name) is None:
        errors.append(f"particle array {name} missing")
radius = vtk_to_numpy(pd.GetArray("radius"))
lo, hi = float(sys.argv[2]), float(sys.argv[3])  # radius bounds of the case
if radius.min() < lo - 1e-12 or radius.max() > hi + 1e-12:
    errors.append(f"radius outside [{lo}, {hi}]: {radius.min()} .. {radius.max()}")
ids = vtk_to_numpy(pd.GetArray("id"))
if sorted(ids.tolist()) != list(range(summary["particles"])):
    errors.append("ids are not 0..n-1")

bfile, _, _ = last_file("bonds.pvd")
b = read(bfile)
if b.GetNumberOfCells() != summary["bonds_total"]:
    errors.append(f"bond cells {b.GetNumberOfCells()} != bonds_total {summary['bonds_total']}")
status = vtk_to_numpy(b.GetCellData().GetArray("status"))
broken = int((status > 0).sum())
expect = int(summary["final"]["bonds_broken_tension"] + summary["final"]["bonds_broken_shear"])
if broken != expect:
    errors.append(f"broken bonds in VTK {broken} != summary {expect}")
tension = int((status == 1).sum())
if tension != int(summary["final"]["bonds_broken_tension"]):
    errors.append(f"tension breaks in VTK {tension} != summary")
# the broken-bond count per particle adds up to twice the broken bonds
if int(vtk_to_numpy(pd.GetArray("broken_bonds")).sum()) != 2 * broken:
    errors.append("broken_bonds per particle does not add up")

# Coupled runs: the network's PolyData against nodes.csv-free facts of the summary.
if os.path.exists(os.path.join(run, "network.pvd")):
    nfile, _, _ = last_file("network.pvd")
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(nfile)
    r.Update()
    net = r.GetOutput()
    if net.GetNumberOfPoints() != summary["flow"]["nodes"]:
        errors.append(f"network points {net.GetNumberOfPoints()} != nodes {summary['flow']['nodes']}")
    if net.GetNumberOfLines() != summary["flow"]["segments"]:
        errors.append(f"network lines {net.GetNumberOfLines()} != segments {summary['flow']['segments']}")
    for name in ("pressure", "aperture"):
        if net.GetPointData().GetArray(name) is None:
            errors.append(f"network point array {name} missing")
    if net.GetCellData().GetArray("flow") is None:
        errors.append("network cell array flow missing")
    else:
        p = vtk_to_numpy(net.GetPointData().GetArray("pressure"))
        # heads between the boundary's 0 and the well's pressure
        if not (np.nanmin(p) >= -1e-12 and np.nanmax(p) <= float(sys.argv[4]) + 1e-12):
            errors.append(f"network pressure outside [0, {sys.argv[4]}]: {np.nanmin(p)} .. {np.nanmax(p)}")

if errors:
    print("\n".join(errors))
    sys.exit(1)
print(f"ok: {g.GetNumberOfPoints()} particles, {b.GetNumberOfCells()} bonds ({broken} broken), {nsnap} snapshots")
