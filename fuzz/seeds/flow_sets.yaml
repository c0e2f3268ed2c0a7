# Fuzz seed: a standalone flow case (hfdem flow) with every kind of fracture set.
units: {system: normalised, reference: {length: "1 mm", stress: "60 GPa", density: "2650 kg/m^3"}}
domain: {min: [0, 0], max: [20, 20], thickness: 1}
fluid: {viscosity: "1 mPa*s", density: 1, gravity: 1}
fractures:
  aperture: 0.5
  sets:
    - {type: regular, angle: 30, spacing: 4, offset: 1, region: {min: [0, 0], max: [10, 20]}}
    - type: stochastic
      seed: 7
      density: {p21: 0.2}
      orientation: {distribution: von_mises, mean: 45, kappa: 2}
      length: {distribution: power_law, exponent: 2.5, min: 1, max: 8}
    - type: list
      fractures:
        - {points: [[1, 1], [5, 5], [9, 2]], aperture: 0.2}
flow:
  solver: cg
  tolerance: 1e-10
  max_iterations: 100
  snap_tolerance: 1e-9
  boundary: {xmin: {pressure: 1}, xmax: {head: 0}}
  wells:
    - {position: [10, 10], rate: "1e-6 m^3/s", attach: segment}
    - {position: [4, 4], head: 2}
