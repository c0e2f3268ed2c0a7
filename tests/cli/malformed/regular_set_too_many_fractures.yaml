# Issue 5 fuzz finding (timeout, minimised from a mutation of cases/deng2011_walls.yaml:
# radius_range [0.94, 1e06] made the rock ~1e8 wide, so a regular set with
# spacing 10 asked for ~1e7 fractures). Nothing caps the count of a regular
# set (src/io/flow_case.cpp parse_regular, src/fractures/generators.cpp regular_set).
particles: {nx: 2, ny: 2}
time: {steps: 1}
fluid: {viscosity: 1, density: 1}
fractures:
  aperture: 0.5
  sets:
    - {type: regular, angle: 0, spacing: 1e-7}
