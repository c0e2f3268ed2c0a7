#!/usr/bin/python3
"""Figures of the lattice-flow verifications (docs/verification.md).

Run the long tests first (they write their data under the build tree):
    ctest --preset long -R LatticeVerification
    python3 scripts/plot_lattice_verification.py build/release/lattice docs/figures
"""
import csv
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    data = Path(sys.argv[1] if len(sys.argv) > 1 else "build/release/lattice")
    out = Path(sys.argv[2] if len(sys.argv) > 2 else "docs/figures")
    out.mkdir(parents=True, exist_ok=True)
    f = data / "sneddon_profile.csv"
    if f.exists():
        rows = sorted((float(r["x"]), float(r["w"]), float(r["w_sneddon"])) for r in csv.DictReader(open(f)))
        x = [r[0] for r in rows]
        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.plot(x, [r[2] for r in rows], "k-", label="Sneddon $4p\\sqrt{a^2-x^2}/E$")
        ax.plot(x, [r[1] for r in rows], "o", ms=3, label="hfdem lattice flow")
        ax.set_xlabel("x along the crack [d]")
        ax.set_ylabel("opening w [d]")
        ax.set_title("Pressurised crack in a bonded plate (a = 12.75 d, p = 1e-3 E)")
        ax.legend()
        fig.tight_layout()
        fig.savefig(out / "sneddon.png", dpi=120)
        print("wrote", out / "sneddon.png")
    f = data / "hubbert_willis.csv"
    if f.exists():
        rows = list(csv.DictReader(open(f)))
        fig, ax = plt.subplots(figsize=(4.5, 4.5))
        ax.plot([float(r["x"]) for r in rows], [float(r["y"]) for r in rows], "r.", label="bond breaks")
        import math
        t = [2 * math.pi * k / 200 for k in range(201)]
        ax.plot([8 * math.cos(a) for a in t], [8 * math.sin(a) for a in t], "k-", lw=0.8, label="hole")
        ax.annotate("", xy=(0, 14), xytext=(0, 11), arrowprops=dict(arrowstyle="->"))
        ax.text(0.5, 12, "$S_H$")
        ax.set_aspect("equal")
        ax.set_xlim(-15, 15)
        ax.set_ylim(-15, 15)
        ax.set_title("Breakdown: cracks along $S_H$")
        ax.legend(loc="lower right", fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "hubbert_willis.png", dpi=120)
        print("wrote", out / "hubbert_willis.png")
    f = data / "kgd_length.csv"
    if f.exists():
        rows = [tuple(map(float, (r["t"], r["l"], r["l_kgd"], r["p"], r["p_kgd"]))) for r in csv.DictReader(open(f))]
        rows = [r for r in rows if r[0] > 0]
        fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 3.6))
        ax.loglog([r[0] for r in rows], [r[2] for r in rows], "k-", label="KGD toughness: $0.9324(E'Qt/K')^{2/3}$")
        ax.loglog([r[0] for r in rows], [r[1] for r in rows], ".", ms=3, label="hfdem lattice flow")
        ax.set_xlabel("t [t0]")
        ax.set_ylabel("half-length l [d]")
        ax.legend(fontsize=8)
        bx.loglog([r[0] for r in rows], [r[4] for r in rows], "k-", label="KGD: $0.1831(K'^4/(E'Qt))^{1/3}$")
        bx.loglog([r[0] for r in rows], [max(r[3], 1e-12) for r in rows], ".", ms=3, label="hfdem well pressure")
        bx.set_xlabel("t [t0]")
        bx.set_ylabel("pressure [E]")
        bx.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "kgd.png", dpi=120)
        print("wrote", out / "kgd.png")


if __name__ == "__main__":
    main()
