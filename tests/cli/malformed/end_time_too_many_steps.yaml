# Issue 5: end_time / dt = 5.9e300 steps is cast to int64 (UBSan
# float-cast-overflow at src/sim/runner.cpp:36 in plan_run); `hfdem check`
# prints "up to -9223372036854775808 steps".
particles: {nx: 2, ny: 2}
time: {end_time: 1e300}
