# The uniaxial test in SI units with granite-like micro-parameters
# (Potyondy & Cundall 2004, Lac du Bonnet: E_c = Eb = 62 GPa, kn/ks = 2.5,
# bond strengths ~ 175 MPa, mu = 0.5, density 2630 kg/m^3).
# A 2-D sample of 20 x 46 particles of mean radius 0.5 mm.
name: uniaxial_si
seed: 7
dimension: 2
units: SI
particles:
  packing: hex
  nx: 20
  ny: 46
  radius: 0.5 mm
  radius_range: [0.94, 1.06]
material:
  density: 2630 kg/m^3
  modulus: 62 GPa
  modulus_range: [0.94, 1.06]
  stiffness_ratio: 2.5
  friction: 0.5
  bond:
    modulus: 62 GPa
    stiffness_ratio: 2.5
    criterion: strength
    tensile_strength: 175 MPa
    shear_strength: 175 MPa
    limit_range: [0.94, 1.06]
damping: 0.7
test:
  type: uniaxial
  platen_speed: 1 m/s       # each platen; 2e-4 of the P-wave speed (~4860 m/s)
  stop_fraction: 0.7
  max_strain: 0.02
