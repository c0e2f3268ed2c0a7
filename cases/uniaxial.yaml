# Uniaxial compression of a bonded 2-D sample (normalised units: mean
# diameter d = 1, Young's modulus of the contacts E = 1, density 1).
# Prints Young's modulus, Poisson's ratio and peak strength; writes the
# stress-strain curve to stress_strain.csv.
name: uniaxial
seed: 7
dimension: 2
units: normalised
particles:
  packing: hex
  nx: 20            # particles per row
  ny: 46            # rows (height ~ 2 x width)
  radius: 0.5       # [d]
  radius_range: [0.94, 1.06]
material:
  density: 1        # [rho]
  modulus: 1        # contact modulus E_c [E]
  modulus_range: [0.94, 1.06]
  stiffness_ratio: 2.5
  friction: 0.5
  bond:
    modulus: 1      # bond modulus [E]
    stiffness_ratio: 2.5
    radius_multiplier: 1
    criterion: strength
    tensile_strength: 0.003   # [E]
    shear_strength: 0.003     # [E]
    limit_range: [0.94, 1.06]
damping: 0.7
test:
  type: uniaxial
  platen_speed: 2.0e-4        # each platen [d/t0]
  stop_fraction: 0.7
  max_strain: 0.02
output:
  vtk: true
