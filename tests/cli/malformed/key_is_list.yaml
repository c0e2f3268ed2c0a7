# Issue 5 (case-loader fuzzing): a key that is a list made yaml-cpp throw BadConversion (exit 1).
particles: {nx: 2, ny: 2}
time: {steps: 1}
[a]: 1
