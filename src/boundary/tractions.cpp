#include "boundary/tractions.hpp"

#include <algorithm>
#include <map>

namespace hfdem {

BoundaryTractions make_boundary_tractions(const Particles& p, const Vec3& stress, double band, double thickness) {
  BoundaryTractions t;
  if (p.size() == 0) return t;
  Vec3 lo{1e300, 1e300, 1e300}, hi = -lo;
  double dmean = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p.x[i][d] - p.radius[i]);
      hi[d] = std::max(hi[d], p.x[i][d] + p.radius[i]);
    }
    dmean += 2 * p.radius[i];
  }
  dmean /= static_cast<double>(p.size());
  const int ndim = p.dim == Dim::two ? 2 : 3;
  std::map<std::uint32_t, Vec3> acc;  // ordered by index: deterministic
  for (int axis = 0; axis < ndim; ++axis) {
    if (!(stress[axis] > 0)) continue;
    double area = p.dim == Dim::two ? thickness : 1.0;
    for (int d = 0; d < ndim; ++d)
      if (d != axis) area *= hi[d] - lo[d];
    for (int side : {-1, +1}) {
      std::vector<std::uint32_t> set;
      double dsum = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        double gap = side < 0 ? (p.x[i][axis] - p.radius[i]) - lo[axis] : hi[axis] - (p.x[i][axis] + p.radius[i]);
        if (gap < band * dmean) {
          set.push_back(static_cast<std::uint32_t>(i));
          dsum += 2 * p.radius[i];
        }
      }
      for (auto i : set) {
        Vec3 f{};
        f[axis] = -side * stress[axis] * area * (2 * p.radius[i] / dsum);
        acc[i] += f;
      }
    }
  }
  for (const auto& [i, f] : acc) {
    t.particle.push_back(i);
    t.force.push_back(f);
  }
  return t;
}

}  // namespace hfdem
