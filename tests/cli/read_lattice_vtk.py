#!/usr/bin/python3
"""usage: read_lattice_vtk.py RUN_DIR

Reads the last lattice-flow snapshot of an hfdem run (vtk/lattice_*.vtp in
2-D, .vtu in 3-D) with
VTK's own reader and checks it against summary.json: one triangle per pore,
the pressures finite, the well's pore at the well pressure, wet pores as
counted, crack lines for the cut and broken bonds. Exit 0 when all agree."""
import json
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

run = sys.argv[1]
summary = json.load(open(os.path.join(run, "summary.json")))
flow = summary["flow"]
root = ET.parse(os.path.join(run, "lattice.pvd")).getroot()
last = root.find("Collection").findall("DataSet")[-1].get("file")
three = last.endswith(".vtu")
r = vtk.vtkXMLUnstructuredGridReader() if three else vtk.vtkXMLPolyDataReader()
r.SetFileName(os.path.join(run, last))
r.Update()
d = r.GetOutput()
fails = []
if d.GetNumberOfPoints() != summary["particles"]:
    fails.append(f"points {d.GetNumberOfPoints()} != particles {summary['particles']}")
if three:
    types = [d.GetCellType(i) for i in range(d.GetNumberOfCells())]
    polys, lines = types.count(vtk.VTK_TETRA), types.count(vtk.VTK_LINE)
    if polys + lines != len(types) or types[:lines] != [vtk.VTK_LINE] * lines:
        fails.append("cells are not lines then tetrahedra")
else:
    polys, lines = d.GetNumberOfPolys(), d.GetNumberOfLines()
if polys != flow["pores"]:
    fails.append(f"polys {polys} != pores {flow['pores']}")
cd = d.GetCellData()
p = vtk_to_numpy(cd.GetArray("pressure"))
wet = vtk_to_numpy(cd.GetArray("wet"))
broken = vtk_to_numpy(cd.GetArray("broken"))
ap = vtk_to_numpy(cd.GetArray("aperture"))
pores_p = p[lines:]
if not np.all(np.isfinite(pores_p)):
    fails.append("non-finite pore pressure")
if int(wet[lines:].sum()) != flow["wet_pores"]:
    fails.append(f"wet pores {int(wet[lines:].sum())} != {flow['wet_pores']}")
pw = flow["wells"][0]["pressure"]
if abs(pores_p.max() - pw) > 1e-9 * max(abs(pw), 1e-300) and pores_p.max() < pw:
    fails.append(f"no pore at the well pressure {pw} (max {pores_p.max()})")
if lines == 0 or not np.all(ap[:lines] >= 0):
    fails.append("no crack lines with apertures")
if int(broken[:lines].sum()) != summary["final"]["bonds_broken_tension"] + summary["final"]["bonds_broken_shear"]:
    fails.append(f"broken crack lines {int(broken[:lines].sum())} != broken bonds")
for f in fails:
    print("read_lattice_vtk:", f)
print("read_lattice_vtk:", "ok" if not fails else "FAILED", f"{polys} pores, {lines} crack lines, well p {pw:.4g}")
sys.exit(1 if fails else 0)
