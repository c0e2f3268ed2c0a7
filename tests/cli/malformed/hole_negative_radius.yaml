name: small
dimension: 2
units: normalised
particles: {packing: hex, nx: 8, ny: 8, radius: 0.5, hole: {centre: [4, 4], radius: -1}}
material: {density: 1, modulus: 1, bond: {criterion: none}}
time: {steps: 20}
