# Issue 5 (case-loader fuzzing): a unit factor overflowed a finite number to inf, which was accepted.
particles: {nx: 2, ny: 2, radius_range: [1, "1 km^100/m^100*km^100/m^100*km^100/m^100*km^100/m^100"]}
time: {steps: 1}
