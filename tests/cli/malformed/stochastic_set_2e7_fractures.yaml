# Issue 5: a stochastic set under the 2e7 limit (p20 40000 on a ~21 x 20 rock:
# ~1.7e7 fractures) keeps `hfdem check` busy for minutes and gigabytes
# (release build: > 300 s, > 3.6 GB when stopped). The limit in
# src/io/flow_case.cpp parse_stochastic is too high for a loader.
particles: {nx: 20, ny: 23}
time: {steps: 1}
fluid: {viscosity: 1, density: 1}
fractures:
  aperture: 0.5
  sets:
    - type: stochastic
      density: {p20: 40000}
      orientation: {distribution: uniform}
      length: {distribution: constant, value: 1}
