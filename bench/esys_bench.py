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
#     x-y plane, lattice spacing 2 x 0.53, rho = 1; radii all 0.53 (touching)
#     by default, not 0.5 x U(0.94, 1.06) as in hfdem and YADE: ESyS's bond
#     rests at the sum of the radii (observed: with perturbed radii the
#     lattice contracts, up to 0.5 in 300 steps at any dt), so perturbed
#     radii on the lattice pre-stress every bond (--perturb does that; the cost per step is the
#     same, the lattice, bonds and neighbour lists are identical);
#   - every nearest-neighbour pair bonded: RotBondPrms (normal, shear,
#     torsion and bending springs, scaled by the particle sizes from moduli
#     E = 1; breaking forces 1e30, never reached);
#   - unbonded pairs: RotFrictionPrms (linear contact with friction 0.5),
#     excluded on bonded pairs (ESyS's usual set-up for bonded rock);
#   - bottom row fixed, top row moving down at 1e-5 (non-dynamic particles,
#     the top row moved by 10 x 1e-5 dt every 10 steps); gravity (0, -1e-4, 0);
#     local damping 0.7 on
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
ap.add_argument("--perturb", action="store_true",
                help="radii 0.5 x U(0.94, 1.06) as the other codes (the bonds are then pre-stressed, see above)")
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
init_pos = {}
rmin = 1e9
pid = 0
for j in range(args.ny):
    for i in range(args.nx):
        x = RL + i * S + (RL if j % 2 else 0.0)
        y = RL + j * H
        r = 0.5 * rng.uniform(0.94, 1.06) if args.perturb else RL
        rmin = min(rmin, r)
        p = RotSphere(id=pid, posn=Vec3(x, y, RL), radius=r, mass=1.0)
        p.setTag(TAG_BOTTOM if j == 0 else (TAG_TOP if j == args.ny - 1 else TAG_FREE))
        sim.createParticle(p)
        pos[(i, j)] = pid
        init_pos[pid] = Vec3(x, y, RL)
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
dt = args.safety * rmin  # R_min / sqrt(E / rho), E = rho = 1
sim.setTimeStepSize(dt)
sim.setNumTimeSteps(args.warmup + args.steps + 1)
# Non-dynamic particles are not integrated: the script moves the top row,
# every MOVE_EVERY steps (each move is a command from the master to the
# workers, ~0.5 ms: every step it would cost as much as a 1,000-particle step).
MOVE_EVERY = 10
PLATEN_STEP = Vec3(0.0, -1e-5 * dt * MOVE_EVERY, 0.0)
nstep = 0


def step():
    global nstep
    if nstep % MOVE_EVERY == 0:
        sim.moveTaggedParticlesBy(tag=TAG_TOP, displacement=PLATEN_STEP)
    sim.runTimeStep()
    nstep += 1


for _ in range(args.warmup):
    step()
setup_s = time.perf_counter() - t_setup

t0 = time.perf_counter()
for _ in range(args.steps):
    step()
secs = time.perf_counter() - t0

# Sanity check (outside the timing): positions finite and no particle gone
# further than 2 diameters (gravity sags a tall monolayer by up to ~0.1 at
# rest, a blow-up sends particles far away); the platen moved by v t.
plist = sim.getParticleList()
maxdisp = 0.0
top_dy = []
for q in plist:
    x0 = init_pos[q.getId()]
    d = q.getPosn() - x0
    maxdisp = max(maxdisp, (d[0] ** 2 + d[1] ** 2 + d[2] ** 2) ** 0.5)
    if q.getTag() == TAG_TOP:
        top_dy.append(d[1])
if not (maxdisp == maxdisp) or maxdisp > 2.0:
    print("esys_bench: unstable run (max displacement %g); lower --safety" % maxdisp, file=sys.stderr)
    sim.exit()
    sys.exit(3)

out = {
    "code": "esys",
    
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
    "max_displacement": maxdisp,
    "platen_displacement": sum(top_dy) / len(top_dy) if top_dy else 0.0,
    "platen_displacement_expected": PLATEN_STEP[1] * ((args.warmup + args.steps + MOVE_EVERY - 1) // MOVE_EVERY),
}
print(json.dumps(out, sort_keys=True))
sys.stdout.flush()
sim.exit()
