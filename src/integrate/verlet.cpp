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

namespace {
// a and alpha of particle i from its forces, gravity and local damping.
inline void accelerate(Particles& p, const IntegratorParams& ip, std::size_t i, bool two) {
  Vec3 F = p.f[i] + p.f_ext[i] + ip.gravity * p.mass[i];
  Vec3 M = p.m[i];
  if (two) {
    F.z = 0;
    M.x = M.y = 0;
  }
  if (ip.damping > 0)
    for (int d = 0; d < 3; ++d) {
      F[d] = damped(F[d], p.v[i][d], ip.damping);
      M[d] = damped(M[d], p.w[i][d], ip.damping);
    }
  p.a[i] = (p.fixed[i] & fix_translation) ? Vec3{} : F / p.mass[i];
  p.alpha[i] = (p.fixed[i] & fix_rotation) ? Vec3{} : M / p.inertia[i];
}
}  // namespace

void update_accelerations(Particles& p, const IntegratorParams& ip) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  const bool two = p.dim == Dim::two;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) accelerate(p, ip, static_cast<std::size_t>(ii), two);
}

std::ptrdiff_t verlet_second_half(Particles& p, const IntegratorParams& ip) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  const bool two = p.dim == Dim::two;
  const double dt = ip.dt;
  std::ptrdiff_t bad = -1;
#pragma omp parallel for schedule(static) reduction(max : bad) if (n > kParallelMin)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    accelerate(p, ip, i, two);
    if (!(p.fixed[i] & fix_translation)) p.v[i] += p.a[i] * (0.5 * dt);
    if (!(p.fixed[i] & fix_rotation)) p.w[i] += p.alpha[i] * (0.5 * dt);
    double step = norm(p.v[i]) * dt;
    if (!std::isfinite(step) || !std::isfinite(p.x[i].x + p.x[i].y + p.x[i].z) || step > p.radius[i])
      bad = std::max(bad, ii);
  }
  return bad;
}

}  // namespace hfdem
