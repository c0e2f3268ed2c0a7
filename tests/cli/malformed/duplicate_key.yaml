# Issue 5 (case-loader fuzzing): a repeated key was silently ignored (the first one won).
particles: {nx: 2, ny: 2}
time: {steps: 1}
particles: {nx: 0, ny: 2}
