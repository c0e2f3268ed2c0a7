# Restart tests: a time step twice the critical estimate (allowed on
# purpose): the motion grows exponentially and the energy check stops the
# run at step 40, after the checkpoint of step 20.
name: restart_unstable
seed: 3
particles: {packing: hex, nx: 8, ny: 10, radius: 0.5, radius_range: [0.94, 1.06]}
material:
  stiffness_ratio: 2.5
  bond: {criterion: none}
damping: 0.7
walls:
  y_min: {mode: fixed}
  y_max: {mode: velocity, velocity: 0.001}
time: {dt: 0.41826, allow_unstable: true, steps: 3000}
checkpoint: {interval: 20}
