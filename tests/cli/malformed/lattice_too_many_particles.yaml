# Issue 5 (case-loader fuzzing): 1e10 particles passed the per-axis check; check/run died of std::bad_alloc or ate the memory.
particles: {nx: 100000, ny: 100000}
time: {steps: 1}
