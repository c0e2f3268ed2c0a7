# Issue 5: a unit exponent overflows int (UBSan signed-integer-overflow at
# src/core/units.cpp:47 in scaled(), 2 * 1073741824; std::atoi at line 82
# does not check its range either).
particles: {nx: 2, ny: 2}
time: {end_time: "1 J^1073741824"}
