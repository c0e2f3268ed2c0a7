"""The microseismic event figures of a run folder (called by scripts/plot.py):
  events_magnitude_frequency.png  cumulative and binned counts against magnitude,
                                  with Mc and the b-value of summary.json
  events_map.png                  the events coloured by time (size by magnitude),
                                  over the broken bonds (maps/bonds_final.csv), if any
"""
import csv
import json
import math
import os

import matplotlib.pyplot as plt


def _read_events(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    ev = []
    for r in rows:
        mw = float(r["mw"])
        if math.isfinite(mw):
            ev.append((float(r["time"]), float(r["x"]), float(r["y"]), mw))
    return ev


def plot_events(run, out):
    path = os.path.join(run, "events.csv")
    if not os.path.exists(path):
        return
    ev = _read_events(path)
    if not ev:
        return
    summary = {}
    sp = os.path.join(run, "summary.json")
    if os.path.exists(sp):
        with open(sp) as f:
            summary = json.load(f).get("events", {})
    dm = summary.get("magnitude_bin", 0.1)
    relative = "relative" in summary.get("magnitude", "")
    mlabel = "relative magnitude 2/3 log10 M0" if relative else "Mw"
    mags = sorted(e[3] for e in ev)
    bins = {}
    for m in mags:
        k = round(m / dm)
        bins[k] = bins.get(k, 0) + 1
    ks = sorted(bins)
    centres = [k * dm for k in ks]
    cum = []
    total = 0
    for k in reversed(ks):
        total += bins[k]
        cum.append(total)
    cum.reverse()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.semilogy(centres, cum, "o-", ms=3, label="N(>= M)")
    ax.semilogy(centres, [bins[k] for k in ks], "s", ms=3, label="per bin")
    b, mc = summary.get("b_value"), summary.get("mc")
    if b and mc is not None:
        n_mc = sum(bins[k] for k in ks if k * dm >= mc - 1e-9)
        xs = [mc, max(centres)]
        ax.semilogy(xs, [n_mc * 10 ** (-b * (x - mc)) for x in xs], "k--", label=f"b = {b:.2f}, Mc = {mc:.1f}")
        ax.axvline(mc, color="grey", lw=0.5)
    ax.set_xlabel(mlabel)
    ax.set_ylabel("number of events")
    ax.set_title(f"{len(ev)} events")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "events_magnitude_frequency.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 5))
    bp = os.path.join(run, "maps", "bonds_final.csv")
    if os.path.exists(bp):
        with open(bp, newline="") as f:
            rows = list(csv.reader(f))[1:]
        bx = [float(r[0]) for r in rows if float(r[2]) != 0]
        by = [float(r[1]) for r in rows if float(r[2]) != 0]
        ax.scatter(bx, by, s=0.5, c="lightgrey", label="broken bonds")
    mmin = mags[0]
    sc = ax.scatter([e[1] for e in ev], [e[2] for e in ev], c=[e[0] for e in ev],
                    s=[4 + 12 * (e[3] - mmin) for e in ev], cmap="plasma", edgecolors="none")
    fig.colorbar(sc, ax=ax, label="time")
    ax.set_aspect("equal")
    ax.set_title("events (size by magnitude, colour by time)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "events_map.png"), dpi=120)
    plt.close(fig)
