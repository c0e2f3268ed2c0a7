# Issue 5 (case-loader fuzzing): nx = 2^32 + 2 was narrowed to int (2) before the range check and accepted.
particles: {nx: 4294967298, ny: 2}
time: {steps: 1}
