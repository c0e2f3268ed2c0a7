# Issue 5 (case-loader fuzzing): a random box thinner than a particle (aspect 1e20) overflowed
# the neighbour grid cell count (UBSan float-cast-overflow, src/neighbor/neighbor.cpp:35).
particles: {packing: random, size: [1e-10, 1e10], radius: 0.5}
time: {steps: 1}
