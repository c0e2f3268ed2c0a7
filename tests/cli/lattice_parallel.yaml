# Thread determinism of a lattice-flow run from the command line
# (Cli.LatticeRunWritesPoresAndCracksThatVtkReads): lattice_small.yaml made
# 72 x 64 = 4,608 particles, about 8,700 pores and 13,300 lattice edges, so
# that the particle, bond and lattice loops run above kParallelMin
# (src/core/parallel.hpp, 4,096 items) and --threads 2 really splits them;
# a faster injection so that bonds break within the ~175 steps.
name: lattice_parallel
dimension: 2
units: normalised
particles: {packing: hex, nx: 72, ny: 64, radius: 0.5, radius_range: [0.998, 0.998]}
material:
  density: 1
  modulus: 1
  stiffness_ratio: 2.5
  bond: {modulus: 1, stiffness_ratio: 2.5, criterion: strength, tensile_strength: 2.0e-4, shear_strength: 1.0e-2}
damping: 0.7
time: {end_time: 30}
fluid: {viscosity: 1.0e-6, density: 1}
fractures:
  aperture: 0.001
  sets:
    - type: list
      fractures:
        - {points: [[30.0, 27.71], [42.0, 27.71]]}
lattice_flow:
  residual_aperture: 0
  compressibility: 2
  wells: [{position: [36.25, 27.71], rate: 2.0e-3}]
output:
  vtk: false
