name: small
dimension: 2
units: normalised
particles: {packing: hex, nx: 8, ny: 8, radius: 0.5}
material: {density: 1, modulus: 1, bond: {criterion: none}}
time: {steps: 20}
fluid: {viscosity: 1, density: 1}
lattice_flow: {sides: drained}
output: {maps_at: [1]}
