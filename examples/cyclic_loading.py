#!/usr/bin/env python3
"""A loading path written in Python: cyclic compression of a bonded sample.

The bottom row of discs is held, the top row is driven down and up again
(a triangle wave of the axial strain, growing each cycle) by prescribing its
velocity between steps through the writable views; the axial stress is the
force the rock puts on the top row over the sample's width (compression > 0).
Plots stress against strain; the full path (without --quick) goes to larger
strains, where bonds may break (the script prints how many did).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/cyclic_loading.py [--quick] [--out DIR]
"""
import argparse
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import hfdem

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--quick", action="store_true", help="two small cycles (a few seconds)")
ap.add_argument("--out", default="runs/cyclic_loading", help="folder of the plot and the series")
args = ap.parse_args()

case = {
    "name": "cyclic",
    "seed": 2,
    "dimension": 2,
    "units": "normalised",
    "particles": {"packing": "hex", "nx": 10, "ny": 16, "radius": 0.5, "radius_range": [0.94, 1.06]},
    "material": {"stiffness_ratio": 2.5, "friction": 0.5,
                 "bond": {"criterion": "strength", "tensile_strength": 0.002, "shear_strength": 0.002,
                          "limit_range": [0.94, 1.06]}},
    "damping": 0.7,
    # The loading path below decides how long it runs; the motion it prescribes
    # is work the energy check (of the case's own loads) does not count.
    "time": {"steps": 1, "energy_check": False},
}
sim = hfdem.load_case(case)
y = sim.particles.x[:, 1]
r = sim.particles.radius
bottom = y < y.min() + 0.3  # the lowest row of the hex packing (rows are ~0.9 apart)
top = y > y.max() - 0.3     # the highest row
fixed = sim.particles.writable("fixed")
fixed[bottom | top] = 3  # translation and rotation: these discs keep the velocity given to them
height = y[top].mean() - y[bottom].mean()
width = np.ptp(sim.particles.x[:, 0]) + 2 * r.mean()

rate = 2e-5          # axial strain per unit time
amplitudes = [0.002, 0.004] if args.quick else [0.002, 0.004, 0.006, 0.008]
strain, stress = [0.0], [0.0]
chunk = 10           # steps between two updates of the platen velocity
eps = 0.0
for amp in amplitudes:
    for target, sign in ((amp, -1.0), (0.0, +1.0)):  # load (platen down), then unload
        while (eps < target) if sign < 0 else (eps > target):
            v = sim.particles.writable("v")  # views are valid until the next step: take them again
            v[top, :] = 0.0
            v[top, 1] = sign * rate * height
            v[bottom, :] = 0.0
            sim.step(chunk)
            eps -= sign * rate * chunk * sim.dt
            # The force of the rock on the top row (compression pushes it up: > 0).
            f = sim.particles.force[top, 1].sum()
            strain.append(eps)
            stress.append(f / width)
broken = int(np.count_nonzero(sim.bonds.status))
print("steps %d, t = %g, peak stress %.3e E, bonds broken %d of %d"
      % (sim.step_count, sim.time, max(stress), broken, len(sim.bonds)))

os.makedirs(args.out, exist_ok=True)
np.savetxt(os.path.join(args.out, "stress_strain.csv"), np.c_[strain, stress], delimiter=",",
           header="axial_strain,axial_stress [E]", comments="")
plt.plot(strain, stress)
plt.xlabel("axial strain")
plt.ylabel("axial stress [E]")
plt.title("cyclic loading from Python")
plt.savefig(os.path.join(args.out, "cyclic_loading.png"), dpi=120)
print("plot:", os.path.join(args.out, "cyclic_loading.png"))
