# A small 2-D lattice-flow run for the kill-and-restart test: a notch in a
# bonded plate, fluid injected at a rate (transient, with storage), weak
# bonds so that it cracks while the run goes on (bonds break, pores turn
# wet, the well's state and the pore bookkeeping carry over the restart).
name: lattice_2d
dimension: 2
units: normalised
particles: {packing: hex, nx: 16, ny: 18, radius: 0.5, radius_range: [0.9, 1.0]}
material:
  density: 1
  modulus: 1
  stiffness_ratio: 2.5
  bond: {modulus: 1, stiffness_ratio: 2.5, criterion: strength, tensile_strength: 2.0e-4, shear_strength: 1.0e-2}
damping: 0.7
time: {steps: 600}
fluid: {viscosity: 1.0e-6, density: 1}
fractures:
  aperture: 0.001
  sets:
    - type: list
      fractures:
        - {points: [[5.0, 8.2], [11.0, 8.2]]}
lattice_flow:
  residual_aperture: 0
  compressibility: 2
  interval: 2
  wells: [{position: [8.0, 8.2], rate: 4.0e-4, pressure_limit: 4.5e-4}]
output: {interval: 10, vtk: true}
checkpoint: {interval: 100}
