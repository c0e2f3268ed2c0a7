# A small lattice-flow run for the CLI tests: a notch in a bonded plate,
# fluid injected at a rate (with storage), weak bonds so that it cracks.
name: lattice_small
dimension: 2
units: normalised
particles: {packing: hex, nx: 24, ny: 28, radius: 0.5, radius_range: [0.998, 0.998]}
material:
  density: 1
  modulus: 1
  stiffness_ratio: 2.5
  bond: {modulus: 1, stiffness_ratio: 2.5, criterion: strength, tensile_strength: 2.0e-4, shear_strength: 1.0e-2}
damping: 0.7
time: {end_time: 150}
fluid: {viscosity: 1.0e-6, density: 1}
fractures:
  aperture: 0.001
  sets:
    - type: list
      fractures:
        - {points: [[9.0, 12.19], [15.5, 12.19]]}
lattice_flow:
  residual_aperture: 0
  compressibility: 2
  wells: [{position: [12.25, 12.19], rate: 2.0e-4}]
output:
  vtk: true
