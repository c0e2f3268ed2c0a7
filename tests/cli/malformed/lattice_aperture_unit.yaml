name: small
dimension: 2
units: normalised
particles: {packing: hex, nx: 8, ny: 8, radius: 0.5, radius_range: [0.998, 0.998]}
material: {density: 1, modulus: 1, bond: {criterion: none}}
damping: 0.7
time: {steps: 20}
fluid: {viscosity: 1, density: 1}
lattice_flow:
  sides: drained
  residual_aperture: "1 Pa"
