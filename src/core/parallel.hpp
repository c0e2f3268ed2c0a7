#pragma once
// Loops over fewer items than this run on one thread: below it, waking the
// OpenMP team costs more than the loop (and small cases stay cheap on a
// loaded machine). The result is the same either way (no reductions of
// floating-point sums cross threads).
#include <cstddef>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace hfdem {
inline constexpr std::ptrdiff_t kParallelMin = 4096;

// Calls f(begin, end) once per thread on contiguous ranges that split
// [0, n) (the split of schedule(static)); on one thread below kParallelMin.
// A kernel written as f(begin, end) keeps its array pointers in locals,
// which the compiler holds in registers across the loop (a loop body of
// `omp parallel for` reaches them through the shared-variable block and
// reloads them after every byte store).
template <class F>
void for_each_range(std::ptrdiff_t n, F&& f) {
#ifdef _OPENMP
  if (n > kParallelMin) {
#pragma omp parallel
    {
      const std::ptrdiff_t t = omp_get_thread_num(), nt = omp_get_num_threads();
      f(n * t / nt, n * (t + 1) / nt);
    }
    return;
  }
#endif
  f(std::ptrdiff_t{0}, n);
}
}  // namespace hfdem
