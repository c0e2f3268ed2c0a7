name: small
seed: 3
dimension: 2
units: normalised
particles: 5
time:
  steps: 5
