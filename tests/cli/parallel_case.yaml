# Thread determinism from the command line (Cli.SameCaseSameSeedBitIdentical):
# 72 x 64 = 4,608 particles and about 13,600 bonds, so that the particle,
# bond and contact loops run above kParallelMin (src/core/parallel.hpp,
# 4,096 items) and --threads 2 really splits them. Crushed fast between
# platens so that bonds break and contacts form within the 120 steps.
name: parallel
seed: 7
dimension: 2
units: normalised
particles: {packing: hex, nx: 72, ny: 64, radius: 0.5, radius_range: [0.94, 1.06]}
material:
  modulus_range: [0.94, 1.06]
  stiffness_ratio: 2.5
  friction: 0.5
  bond: {criterion: strength, tensile_strength: 0.0015, shear_strength: 0.0015, limit_range: [0.94, 1.06]}
damping: 0.7
test: {type: uniaxial, platen_speed: 0.01, stop_fraction: 0.3, max_strain: 0.05}
time: {steps: 120}
output: {interval: 50, vtk: true}
