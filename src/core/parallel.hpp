#pragma once
// Loops over fewer items than this run on one thread: below it, waking the
// OpenMP team costs more than the loop (and small cases stay cheap on a
// loaded machine). The result is the same either way (no reductions of
// floating-point sums cross threads).
#include <cstddef>

namespace hfdem {
inline constexpr std::ptrdiff_t kParallelMin = 4096;
}
