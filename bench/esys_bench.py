# The benchmark assembly of `hfdem bench` in ESyS-Particle (Debian package
# esys-particle 2.3.5). ESyS-Particle runs under MPI: one master process
# plus W workers, each owning a slab of the domain (no threads):
#
#   mpirun --allow-run-as-root -np W+1 esysparticle bench/esys_bench.py --nx NX --ny NY --steps S --threads W
#
# Prints one JSON line with the fields of `hfdem bench` (code "esys").
#
# The assembly (see bench/yade_bench.py for the same in YADE):
#   - a hexagonal monolayer of nx x ny rotational spheres (RotSphere) in the
#     x-y plane, lattice spacing 2 x 0.53, radii 0.5 x U(0.94, 1.06), rho = 1;
#   - every nearest-neighbour pair bonded: RotBondPrms (normal, shear,
#     torsion and bending springs, scaled by the particle sizes from moduli
#     E = 1; breaking forces 1e30, never reached); the bond's equilibrium
#     length is the distance at formation, as in hfdem;
#   - unbonded pairs: RotFrictionPrms (linear contact with friction 0.5),
#     excluded on bonded pairs (ESyS's usual set-up for bonded rock);
#   - bottom row fixed, top row moving down at 1e-5 (non-dynamic particles
#     with a set velocity); gravity (0, -1e-4, 0); local damping 0.7 on
#     translation and rotation (LocalDampingPrms, RotLocalDampingPrms);
#   - dt = safety x R_min / sqrt(E / rho) (ESyS has no estimate of its own;
#     the same P-wave formula as YADE's PWaveTimeStep, safety 0.3).
# Only the stepping is timed (runTimeStep in a loop), after `warmup` steps.
import argparse
import json
import random
import sys
import time

from esys.lsm import (LsmMpi, RotSphere, RotBondPrms, RotFrictionPrms, GravityPrms, LocalDampingPrms,
                      RotLocalDampingPrms)
from esys.lsm.geometry import TaggedIdConnection
from esys.lsm.util import Vec3, BoundingBox

ap = argparse.ArgumentParser(prog="esys_bench.py")
ap.add_argument("--nx", type=int, default=100)
ap.add_argument("--ny", type=int, default=100)
ap.add_argument("--steps", type=int, default=1000)
ap.add_argument("--warmup", type=int, default=20)
ap.add_argument("--safety", type=float, default=0.3)
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--threads", type=int, default=1, help="MPI workers (mpirun -np threads+1)")
args = ap.parse_args(sys.argv[1:])

t_setup = time.perf_counter()
rng = random.Random(args.seed)
RL = 0.5 * 1.06
S = 2 * RL
H = S * 3 ** 0.5 / 2
W = args.threads
sim = LsmMpi(numWorkerProcesses=W, mpiDimList=[W, 1, 1])
sim.initNeighbourSearch(particleType="RotSphere", gridSpacing=2.5, verletDist=0.1)
xmax = RL + (args.nx - 1) * S + RL
ymax = RL + (args.ny - 1) * H
sim.setSpatialDomain(BoundingBox(Vec3(-2.0, -2.0, -2.0), Vec3(xmax + 3.0, ymax + 3.0, 3.0)))

TAG_FREE, TAG_BOTTOM, TAG_TOP = 1, 2, 3
pos = {}
rmin = 1e9
pid = 0
for j in range(args.ny):
    for i in range(args.nx):
        x = RL + i * S + (RL if j % 2 else 0.0)
        y = RL + j * H
        r = 0.5 * rng.uniform(0.94, 1.06)
        rmin = min(rmin, r)
        p = RotSphere(id=pid, posn=Vec3(x, y, RL), radius=r, mass=1.0)
        p.setTag(TAG_BOTTOM if j == 0 else (TAG_TOP if j == args.ny - 1 else TAG_FREE))
        sim.createParticle(p)
        pos[(i, j)] = pid
        pid += 1
n = pid
for tag in (TAG_FREE, TAG_BOTTOM, TAG_TOP):
    sim.setParticleDensity(tag=tag, mask=-1, Density=1.0)

# Nearest neighbours on the lattice: (i+1, j) and the two in row j+1.
conns = []
for (i, j), a in pos.items():
    nbrs = [(i + 1, j)]
    if j % 2 == 0:
        nbrs += [(i - 1, j + 1), (i, j + 1)]
    else:
        nbrs += [(i, j + 1), (i + 1, j + 1)]
    for q in nbrs:
        b = pos.get(q)
        if b is not None:
            conns.append(TaggedIdConnection(a, b, 0))
sim.createConnections(conns)
BIG = 1e30
sim.createInteractionGroup(RotBondPrms(name="pbonds", normalK=1.0, shearK=1.0, torsionK=1.0, bendingK=1.0,
                                       normalBrkForce=BIG, shearBrkForce=BIG, torsionBrkForce=BIG,
                                       bendingBrkForce=BIG, tag=0, scaling=True))
sim.createInteractionGroup(RotFrictionPrms(name="friction", normalK=1.0, dynamicMu=0.5, staticMu=0.5, shearK=1.0,
                                           scaling=True))
sim.createExclusion(interactionName1="pbonds", interactionName2="friction")
sim.createInteractionGroup(GravityPrms(name="gravity", acceleration=Vec3(0.0, -1e-4, 0.0)))
sim.createInteractionGroup(LocalDampingPrms(name="damping", viscosity=0.7))
sim.createInteractionGroup(RotLocalDampingPrms(name="rotdamping", viscosity=0.7))
sim.setParticleNonDynamic(tag=TAG_BOTTOM)
sim.setParticleNonDynamic(tag=TAG_TOP)
sim.setTaggedParticleVelocity(tag=TAG_TOP, Velocity=Vec3(0.0, -1e-5, 0.0))
dt = args.safety * rmin  # R_min / sqrt(E / rho), E = rho = 1
sim.setTimeStepSize(dt)
sim.setNumTimeSteps(args.warmup + args.steps + 1)
for _ in range(args.warmup):
    sim.runTimeStep()
setup_s = time.perf_counter() - t_setup

t0 = time.perf_counter()
for _ in range(args.steps):
    sim.runTimeStep()
secs = time.perf_counter() - t0

out = {
    "code": "esys",
    "esys_version": str(sim.getLsmVersion()) if hasattr(sim, "getLsmVersion") else "?",
    "particles": n,
    "bonds": len(conns),
    "threads": W,
    "steps": args.steps,
    "warmup_steps": args.warmup,
    "seconds": secs,
    "setup_seconds": setup_s,
    "dt": dt,
    "particle_steps_per_s": n * args.steps / secs,
    "phase_share": {},
    "neighbor_builds": None,
}
print(json.dumps(out, sort_keys=True))
sys.stdout.flush()
sim.exit()
