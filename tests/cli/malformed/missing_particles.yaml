name: small
seed: 3
dimension: 2
units: normalised
time:
  steps: 5
