#pragma once
// `hfdem bench`: the benchmark assembly of the speed issues. A hexagonal
// monolayer of nx x ny spheres in the x-y plane (spacing = mean diameter 1,
// radii 0.5 U(0.94, 1.06)), or with nz > 1 a close-packed 3-D block; every
// neighbour pair bonded (strong bonds); bottom row fixed, top row a platen
// moving down slowly; gravity on; local damping 0.7; automatic time step.
// Prints one JSON line.
#include <cstdint>
#include <string>

namespace hfdem {
int bench_dem_main(int nx, int ny, int nz, int threads, std::int64_t steps);
}
