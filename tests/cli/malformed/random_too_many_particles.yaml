# Issue 5 (case-loader fuzzing): a random packing of ~1e18 particles was not refused; check/run died of std::bad_alloc.
particles: {packing: random, size: [1e9, 1e9]}
time: {steps: 1}
