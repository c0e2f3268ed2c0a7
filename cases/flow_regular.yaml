# The paper's initial network (Deng, Podgorney & Huang, Fig. 4): a regular
# orthogonal fracture network in a 100 x 100 domain of unit thickness, in
# normalised units (lengths by the mean particle diameter, so the aperture
# 0.5 is the mean particle radius). Injection at the centre at p = 0.01, the
# outer boundary at p = 0 (head 0). Run with:
#   hfdem flow cases/flow_regular.yaml --out runs/flow_regular
units: normalised
domain:
  min: [0, 0]
  max: [100, 100]
  thickness: 1
fluid:
  viscosity: 1
  density: 1
  gravity: 1          # so that the head h = p / (rho_f g) equals p
fractures:
  aperture: 0.5       # initial aperture e0 of every fracture
  sets:
    - type: regular   # fractures y = 5, 10, ..., 95
      angle: 0
      spacing: 5
      offset: 5
    - type: regular   # fractures x = 5, 10, ..., 95
      angle: 90
      spacing: 5
      offset: 5
flow:
  solver: ldlt
  boundary:           # the four sides at p = 0 (also the default)
    xmin: 0
    xmax: 0
    ymin: 0
    ymax: 0
  wells:
    - position: [50, 50]
      pressure: 0.01
