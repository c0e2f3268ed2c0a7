#include "integrate/verlet.hpp"

#include "core/parallel.hpp"
#include <cmath>

namespace hfdem {

void verlet_first_half(Particles& p, double dt) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  const bool two = p.dim == Dim::two;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    if (!(p.fixed[i] & fix_translation)) p.v[i] += p.a[i] * (0.5 * dt);
    if (!(p.fixed[i] & fix_rotation)) p.w[i] += p.alpha[i] * (0.5 * dt);
    p.x[i] += p.v[i] * dt;
    if (two) {
      p.x[i].z = p.x0[i].z;
      p.w[i].x = p.w[i].y = 0;
    }
  }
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
