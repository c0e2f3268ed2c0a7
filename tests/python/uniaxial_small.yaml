# Python tests: a small bonded 2-D sample crushed between platens (the
# uniaxial test), servo walls on x, a checkpoint every 200 steps.
name: py_uniaxial
seed: 5
particles: {packing: hex, nx: 8, ny: 14, radius: 0.5, radius_range: [0.94, 1.06]}
material:
  modulus_range: [0.94, 1.06]
  stiffness_ratio: 2.5
  friction: 0.5
  bond: {criterion: strength, tensile_strength: 0.0015, shear_strength: 0.0015, limit_range: [0.94, 1.06]}
damping: 0.7
walls:
  x_min: {mode: servo, stress: 0.0002}
  x_max: {mode: servo, stress: 0.0002}
test: {type: uniaxial, platen_speed: 0.0003, stop_fraction: 0.3, max_strain: 0.02}
time: {steps: 1200}
output: {interval: 25}
checkpoint: {interval: 200, keep: 3}
