# A small 3-D lattice-flow run for the CLI tests: an fcc block with a
# disc-shaped natural fracture, fluid injected at a rate (with storage).
name: lattice_small_3d
dimension: 3
units: normalised
particles: {packing: fcc, nx: 8, ny: 8, nz: 8, radius: 0.5, radius_range: [0.998, 0.998]}
material:
  density: 1
  modulus: 1
  stiffness_ratio: 2.5
  bond: {modulus: 1, stiffness_ratio: 2.5, criterion: strength, tensile_strength: 2.0e-4, shear_strength: 1.0e-2}
damping: 0.7
time: {end_time: 20}
fluid: {viscosity: 1.0e-9, density: 1}
fractures:
  aperture: 0.001
  sets:
    - type: list
      fractures:
        - {shape: disc, centre: [4.2, 3.8, 3.3], normal: [0, 0, 1], radius: 2}
lattice_flow:
  residual_aperture: 0
  compressibility: 2
  wells: [{position: [4.2, 3.8, 3.3], rate: 1.0e-3}]
output:
  vtk: true
