# A small 3-D lattice-flow run for the kill-and-restart test: an fcc block
# with a disc-shaped natural fracture, fluid injected at a rate (transient),
# drained sides at a pressure of their own.
name: lattice_3d
dimension: 3
units: normalised
particles: {packing: fcc, nx: 6, ny: 6, nz: 6, radius: 0.5, radius_range: [0.9, 1.0]}
material:
  density: 1
  modulus: 1
  stiffness_ratio: 2.5
  bond: {modulus: 1, stiffness_ratio: 2.5, criterion: strength, tensile_strength: 2.0e-4, shear_strength: 1.0e-2}
damping: 0.7
time: {steps: 300}
fluid: {viscosity: 1.0e-9, density: 1}
fractures:
  aperture: 0.001
  sets:
    - type: list
      fractures:
        - {shape: disc, centre: [3.2, 2.8, 2.6], normal: [0, 0, 1], radius: 1.5}
lattice_flow:
  residual_aperture: 0
  compressibility: 2
  sides: drained
  side_pressure: 1.0e-4
  wells: [{position: [3.2, 2.8, 2.6], rate: 1.0e-3}]
output: {interval: 10, vtk: true}
checkpoint: {interval: 50}
