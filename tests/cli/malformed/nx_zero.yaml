name: small
seed: 3
dimension: 2
units: normalised
particles:
  packing: hex
  nx: 0
  ny: 8
  radius: 0.5
  radius_range: [0.94, 1.06]
material:
  density: 1
  modulus: 1
  stiffness_ratio: 2.5
  friction: 0.5
  bond:
    criterion: strength
    tensile_strength: 0.003
    shear_strength: 0.003
damping: 0.7
time:
  steps: 50
