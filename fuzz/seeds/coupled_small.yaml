# Fuzz seed: a coupled case small enough (460 particles) for the target to build.
name: coupled_small
dimension: 2
particles: {packing: hex, nx: 20, ny: 23, radius: 0.5, radius_range: [0.94, 1.06]}
material:
  bond: {criterion: strain, tensile_strain: 0.001, shear_strain: 0.001}
time: {steps: 10}
fluid: {viscosity: 1, density: 1, gravity: 1}
fractures:
  aperture: 0.5
  sets:
    - {type: regular, angle: 0, spacing: 5, offset: 5}
    - {type: regular, angle: 90, spacing: 5, offset: 5}
flow:
  boundary: {xmin: 0, xmax: 0, ymin: 0, ymax: 0}
  wells:
    - {position: [10, 10], pressure: 0.01}
coupling: {interval: 1, porosity_cell: 4}
output: {maps_at: [5]}
