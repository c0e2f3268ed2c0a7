#include "integrate/verlet.hpp"

#include "core/parallel.hpp"
#include <cmath>

namespace hfdem {

void verlet_first_half(Particles& p, double dt) {
  verlet_first_half(p, dt, [](std::size_t, const Vec3&) { return false; });
}

void update_accelerations(Particles& p, const IntegratorParams& ip) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  const bool two = p.dim == Dim::two;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) detail::accelerate(p, ip, static_cast<std::size_t>(ii), two);
}

std::ptrdiff_t verlet_second_half(Particles& p, const IntegratorParams& ip) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  const bool two = p.dim == Dim::two;
  const double dt = ip.dt;
  std::ptrdiff_t bad = -1;
#pragma omp parallel for schedule(static) reduction(max : bad) if (n > kParallelMin)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    detail::accelerate(p, ip, i, two);
    if (!detail::kick_second_half(p, i, dt))
      bad = std::max(bad, ii);
  }
  return bad;
}

}  // namespace hfdem
