"""Figures of a lattice-flow run (the conjugate-lattice mode), for plot.py.

  breakdown.png        well pressure and injected volume against time, the
                       breakdown point (the peak well pressure) marked
  lattice_NNNNNN.png   at the output times (at most MAX_MAPS of them, evenly
                       chosen, the last always): the pore pressure of the
                       wet pores (dry pores grey), the cracks (pipes across
                       broken bonds and natural fractures) coloured by
                       opening, and the wet front (the outline of the wet
                       pores) in black
The maps read vtk/lattice_*.vtp with VTK's Python reader (2-D runs; a 3-D
run gets the breakdown curve only).
"""
import json
import os
import xml.etree.ElementTree as ET
from collections import Counter

import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection, PolyCollection

MAX_MAPS = 6


def breakdown_point(cols, wells):
    """(time, pressure, how) of the breakdown of well 0, or None.

    Rate control: the peak well pressure, when the pressure falls after it
    by more than 5 % (the classic breakdown of a rate-driven test). Pressure
    control (or a peak at the end): the well pressure at the first bond
    break, as docs/verification.md reads the Hubbert-Willis case."""
    t, p = cols["time"], cols["injection_pressure"]
    if not t:
        return None
    if wells and wells[0].get("peak_pressure", 0) > 0:
        pk, tp = wells[0]["peak_pressure"], wells[0]["peak_time"]
        after = [q for ti, q in zip(t, p) if ti > tp]
        if after and min(after) < 0.95 * pk:
            return tp, pk, "peak pressure"
    broken = [a + b for a, b in zip(cols.get("bonds_broken_tension", [0] * len(t)),
                                    cols.get("bonds_broken_shear", [0] * len(t)))]
    for k in range(1, len(t)):
        if broken[k] > broken[0]:
            return t[k], p[k], "first bond break"
    return None


def plot_breakdown(run, out, cols, units, label):
    if "injection_pressure" not in cols:
        return
    summary = json.load(open(os.path.join(run, "summary.json")))
    wells = summary.get("flow", {}).get("wells", [])
    t = cols["time"]
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    ax.plot(t, cols["injection_pressure"], color="tab:blue", label="well pressure")
    ax.set_xlabel(label("time", units))
    ax.set_ylabel(label("injection_pressure", units).replace("injection pressure", "well pressure"), color="tab:blue")
    ax.tick_params(axis="y", labelcolor="tab:blue")
    ax2 = ax.twinx()
    ax2.plot(t, cols["injected_volume"], color="tab:orange", label="injected volume")
    ax2.set_ylabel(label("injected_volume", units), color="tab:orange")
    ax2.tick_params(axis="y", labelcolor="tab:orange")
    point = breakdown_point(cols, wells)
    if point:
        tp, pk, how = point
        pu = units.get("injection_pressure", "")
        ax.plot([tp], [pk], "o", color="tab:red", ms=8, zorder=5)
        right = tp > 0.6 * (t[-1] if t else 1)
        ax.annotate(f"breakdown ({how}):\np = {pk:.4g} [{pu}] at t = {tp:.4g}", (tp, pk), textcoords="offset points",
                    xytext=(-12 if right else 12, -34), ha="right" if right else "left", fontsize=9, color="tab:red")
        ax.axvline(tp, color="tab:red", lw=0.8, ls="--")
    ax.set_title("breakdown curve (well 0)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "breakdown.png"), dpi=120)
    plt.close(fig)


def snapshots(run):
    path = os.path.join(run, "lattice.pvd")
    if not os.path.exists(path):
        return []
    sets = ET.parse(path).getroot().find("Collection").findall("DataSet")
    items = [(float(d.get("timestep")), d.get("file")) for d in sets]
    items = [i for i in items if i[1].endswith(".vtp")]  # 2-D only
    if len(items) <= MAX_MAPS:
        return items
    step = (len(items) - 1) / (MAX_MAPS - 1)
    return [items[round(k * step)] for k in range(MAX_MAPS)]


def read_lattice(path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    d = r.GetOutput()
    pts = vtk_to_numpy(d.GetPoints().GetData())[:, :2]
    cd = d.GetCellData()
    arr = {cd.GetArrayName(i): vtk_to_numpy(cd.GetArray(i)) for i in range(cd.GetNumberOfArrays())}

    def cells(ca):
        conn = vtk_to_numpy(ca.GetConnectivityArray())
        off = vtk_to_numpy(ca.GetOffsetsArray())
        return [conn[off[k]:off[k + 1]] for k in range(len(off) - 1)]

    lines, polys = cells(d.GetLines()), cells(d.GetPolys())
    nl = len(lines)  # cell arrays: the lines first, then the polys
    split = {k: (v[:nl], v[nl:]) for k, v in arr.items()}
    return pts, lines, polys, split


def plot_lattice_maps(run, out, units):
    items = snapshots(run)
    if not items:
        return
    try:
        import vtk  # noqa: F401
    except ImportError:
        print("note: no VTK Python module: lattice maps skipped (the breakdown curve is drawn)")
        return
    read = [(t, f, read_lattice(os.path.join(run, f))) for t, f in items]
    # One colour scale for all maps, so that they compare.
    pmax = max((max((p for p, w in zip(s[3]["pressure"][1], s[3]["wet"][1]) if w), default=0) for _, _, s in read),
               default=0)
    pmin = min((min((p for p, w in zip(s[3]["pressure"][1], s[3]["wet"][1]) if w), default=0) for _, _, s in read),
               default=0)
    amax = max((max(s[3]["aperture"][0], default=0) for _, _, s in read), default=0)
    if pmax <= pmin:
        pmax = pmin + 1e-30
    if amax <= 0:
        amax = 1e-30
    pu = units.get("injection_pressure", "")
    summary = json.load(open(os.path.join(run, "summary.json")))
    lu = "m" if summary.get("units") == "SI" else "d"
    for t, f, (pts, lines, polys, a) in read:
        fig, ax = plt.subplots(figsize=(7, 7), layout="constrained")
        wet = a["wet"][1]
        # Thinner lines on larger lattices, so that narrow wet bands stay visible.
        lw = min(2.0, max(0.5, 2.0 * (1300.0 / max(len(polys), 1)) ** 0.5))
        tri = [pts[c] for c in polys]
        dry = [p for p, w in zip(tri, wet) if not w]
        wet_tri = [p for p, w in zip(tri, wet) if w]
        ax.add_collection(PolyCollection(dry, facecolors="0.9", edgecolors="0.8", linewidths=0.2))
        pc = PolyCollection(wet_tri, array=[p for p, w in zip(a["pressure"][1], wet) if w], cmap="Blues",
                            edgecolors="none", clim=(pmin, pmax))
        ax.add_collection(pc)
        fig.colorbar(pc, ax=ax, fraction=0.046, pad=0.02, label=f"pore pressure (wet pores) [{pu}]")
        if lines:
            segs = [pts[c] for c in lines]
            lc = LineCollection(segs, array=a["aperture"][0], cmap="autumn_r", linewidths=lw, clim=(0, amax))
            ax.add_collection(lc)
            fig.colorbar(lc, ax=ax, orientation="horizontal", fraction=0.046, pad=0.1,
                         label=f"crack opening (aperture) [{lu}]")
        # Wet front: edges of exactly one wet triangle.
        edges = Counter()
        for c, w in zip(polys, wet):
            if w:
                for k in range(len(c)):
                    i, j = int(c[k]), int(c[(k + 1) % len(c)])
                    edges[(min(i, j), max(i, j))] += 1
        front = [pts[[i, j]] for (i, j), n in edges.items() if n == 1]
        if front:
            ax.add_collection(LineCollection(front, colors="k", linewidths=0.5 * lw, label="wet front"))
        ax.autoscale_view()
        ax.set_aspect("equal")
        ax.set_xlabel(f"x [{lu}]" if lu else "x")
        ax.set_ylabel(f"y [{lu}]" if lu else "y")
        nwet = int(sum(1 for w in wet if w))
        tu = units.get("time", "")
        ax.set_title(f"t = {t:.4g} [{tu}]: {len(lines)} crack pipes, {nwet} wet pores (wet front in black)", fontsize=10)
        name = os.path.splitext(os.path.basename(f))[0]
        fig.savefig(os.path.join(out, name + ".png"), dpi=120)
        plt.close(fig)
