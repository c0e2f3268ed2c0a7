# The benchmark assembly of `hfdem bench` in YADE (tested with the Debian
# package yade 2023.02a, double precision).
#
#   yade -n -x -j T bench/yade_bench.py --nx NX --ny NY [--nz NZ] --steps S [--warmup W] [--safety F]
#
# Prints one JSON line with the fields of `hfdem bench` (code "yade"), plus
# cpu_seconds (process CPU time of the stepping, all threads: on a shared
# machine a steadier measure than the wall clock), max_velocity (a check
# that the run stayed stable) and yade_version.
# Threads come from yade's own `-j T` (OpenMP); the JSON reports O.numThreads.
#
# The assembly is the one bench/bench_dem.cpp builds:
#   - a hexagonal monolayer of nx x ny spheres in the x-y plane, lattice
#     spacing 2 x 0.53 (room for the largest perturbed radius, as hfdem's
#     packing), radii 0.5 x U(0.94, 1.06); nz > 1 stacks close-packed layers
#     (ABC) as hfdem's fcc packing;
#   - E = 1, rho = 1 (hfdem's normalised units), ks/kn = 1 (YADE's `poisson`);
#   - every nearest-neighbour pair (gap < 0.3 min R, all of the 6 lattice
#     neighbours) joined by a cohesive bond with moment transfer:
#     CohFrictMat(isCohesive, momentRotationLaw, normal/shearCohesion 1e30),
#     Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True),
#     Law2_ScGeom6D_CohFrictPhys_CohesionMoment(always_use_moment_law=True,
#     useIncrementalForm=True: incremental bending and twisting moments, as
#     hfdem's parallel bond);
#   - the bonds are stress free at formation (unp = initial penetration
#     depth, as hfdem's L0 = distance at formation);
#   - bottom row fixed, top row moving down at 1e-5; gravity (0, -1e-4, 0);
#     local damping 0.7 (NewtonIntegrator);
#   - O.dt = safety x PWaveTimeStep() (YADE's own estimate). Safety 0.3 by
#     default: with six bonds and bending springs per sphere the P-wave
#     estimate is not conservative (0.5 blows up within 200 steps on 20 x 20,
#     0.4 holds); the cost per step does not depend on dt.
# Only the stepping is timed (O.run(steps, True)), after `warmup` steps.
import argparse
import json
import random
import sys
import time

from yade import *  # noqa: F401,F403  (yade's namespace: O, engines, utils)
from yade import utils

ap = argparse.ArgumentParser(prog="yade_bench.py")
ap.add_argument("--nx", type=int, default=100)
ap.add_argument("--ny", type=int, default=100)
ap.add_argument("--nz", type=int, default=1)
ap.add_argument("--steps", type=int, default=1000)
ap.add_argument("--warmup", type=int, default=50)
ap.add_argument("--safety", type=float, default=0.3)
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--threads", type=int, default=0, help="informational; yade takes the thread count from -j")
args = ap.parse_args(sys.argv[1:])

t_setup = time.perf_counter()
rng = random.Random(args.seed)
R_LATTICE = 0.5 * 1.06  # as hfdem: room for the largest perturbed radius
S = 2 * R_LATTICE
H = S * 3 ** 0.5 / 2
DZ = S * (2.0 / 3.0) ** 0.5

mat = O.materials.append(
    CohFrictMat(young=1.0, poisson=1.0, density=1.0, frictionAngle=0.4636,  # tan = 0.5, hfdem's mu
                isCohesive=True, momentRotationLaw=True, fragile=False,
                normalCohesion=1e30, shearCohesion=1e30, alphaKr=2.0, alphaKtw=2.0,
                etaRoll=-1.0, etaTwist=-1.0))
bodies = []
for k in range(args.nz):
    m = k % 3
    for j in range(args.ny):
        for i in range(args.nx):
            x = R_LATTICE + i * S + (R_LATTICE if j % 2 else 0.0) + m * R_LATTICE
            y = R_LATTICE + j * H + m * H / 3
            z = R_LATTICE + k * DZ
            r = 0.5 * rng.uniform(0.94, 1.06)
            bodies.append(utils.sphere((x, y, z), r, material=mat, fixed=False, color=(0.5, 0.5, 0.5)))
ids = O.bodies.append(bodies)
ys = [b.state.pos[1] for b in O.bodies]
ylo, yhi = min(ys), max(ys)
PLATEN_V = (0, -1e-5, 0)
for b in O.bodies:
    if b.state.pos[1] < ylo + 0.25:
        b.state.blockedDOFs = "xyzXYZ"
    if b.state.pos[1] > yhi - 0.25:
        b.state.blockedDOFs = "xyzXYZ"

DETECT = 1.2  # finds every lattice neighbour (d <= 1.06 <= 1.2 x 0.94), not the next ring (1.84)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=DETECT, label="bo1")]),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=DETECT, label="ig2")],
        [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False, label="ip2")],
        [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(always_use_moment_law=True, useIncrementalForm=True, label="law2")],
    ),
    NewtonIntegrator(damping=0.7, gravity=(0, -1e-4, 0), label="newton"),
]

# Bond formation: one step of negligible length creates the cohesive
# interactions; then the detection goes back to touching spheres (the bonds
# stay: YADE keeps real interactions) and each bond is made stress free.
O.dt = 1e-12
O.step()
bo1.aabbEnlargeFactor = -1
ig2.interactionDetectionFactor = -1
nb = 0
for I in O.interactions:
    if not I.isReal:
        continue
    I.phys.unp = I.geom.penetrationDepth
    nb += 1
for b in O.bodies:
    b.state.vel = (0, 0, 0)
    b.state.angVel = (0, 0, 0)
    if b.state.pos[1] > yhi - 0.25:
        b.state.vel = PLATEN_V
O.dt = args.safety * utils.PWaveTimeStep()
O.run(args.warmup, True)
setup_s = time.perf_counter() - t_setup

bonds = sum(1 for I in O.interactions if I.isReal and not I.phys.cohesionBroken)
O.timingEnabled = True  # engine-level clocks only: 2 clock reads per engine per step
for e in O.engines:
    e.execTime = 0
actions0 = O.engines[1].numAction
t0 = time.perf_counter()
c0 = time.process_time()
O.run(args.steps, True)
secs = time.perf_counter() - t0
cpu = time.process_time() - c0
O.timingEnabled = False

# A blow-up would make the comparison meaningless: check the state is sane.
vmax = max(b.state.vel.norm() for b in O.bodies)
if not (vmax == vmax) or vmax > 1.0:
    print("yade_bench: unstable run (max |v| = %g); lower --safety" % vmax, file=sys.stderr)
    sys.exit(3)

tot = sum(e.execTime for e in O.engines) or 1
share = {type(e).__name__: e.execTime / tot for e in O.engines}
n = len(O.bodies)
out = {
    "code": "yade",
    "yade_version": yade.config.version,
    "particles": n,
    "bonds": bonds,
    "threads": O.numThreads,
    "steps": args.steps,
    "warmup_steps": args.warmup,
    "seconds": secs,
    "cpu_seconds": cpu,  # CPU time of the process (all threads) during the stepping
    "setup_seconds": setup_s,
    "dt": O.dt,
    "particle_steps_per_s": n * args.steps / secs,
    "phase_share": share,
    "neighbor_builds": O.engines[1].numAction - actions0,
    "max_velocity": vmax,
}
print(json.dumps(out, sort_keys=True))
sys.stdout.flush()
