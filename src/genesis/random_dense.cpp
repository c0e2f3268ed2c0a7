// The older random packing of `packing: random` (moved here from particles/:
// it runs the neighbour search, which sits above particles/).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "genesis/genesis.hpp"
#include "neighbor/neighbor.hpp"

namespace hfdem {

std::vector<Sphere> random_dense(Dim d, const Vec3& lo, const Vec3& hi, double rmin, double rmax,
                                 double target_fraction, Rng& rng) {
  const bool two = d == Dim::two;
  const double pi = std::numbers::pi;
  const double vol = (hi.x - lo.x) * (hi.y - lo.y) * (two ? 1.0 : (hi.z - lo.z));
  const double rmean = 0.5 * (rmin + rmax);
  const double vp = two ? pi * rmean * rmean : 4.0 / 3.0 * pi * rmean * rmean * rmean;
  const std::size_t n = static_cast<std::size_t>(std::ceil(target_fraction * vol / vp));
  // Seeds at a reduced size (scale s0) so that random placement succeeds.
  std::vector<double> rfinal(n);
  for (auto& r : rfinal) r = rng.uniform(rmin, rmax);
  double solid = 0;
  for (double r : rfinal) solid += two ? pi * r * r : 4.0 / 3.0 * pi * r * r * r;
  const double scale_full = std::pow(target_fraction * vol / solid, two ? 0.5 : 1.0 / 3.0);
  Particles p;
  p.dim = d;
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 x{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), two ? 0.0 : rng.uniform(lo.z, hi.z)};
    p.add(static_cast<std::int64_t>(k), x, rfinal[k] * 0.3, 1.0, 1.0, 0.0);
  }
  // Grow radii in stages; after each, relax overlaps by moving particles
  // along half their net push (kept inside the box). Deterministic.
  NeighborSearch ns(rmax);
  PairIndex pairs;
  std::vector<Vec3> push(n);
  auto relax = [&](int iterations, double tol) {
    for (int it = 0; it < iterations; ++it) {
      if (ns.needs_rebuild(p)) ns.build(p, pairs);
      std::fill(push.begin(), push.end(), Vec3{});
      double worst = 0;
      for (std::size_t q = 0; q < pairs.size(); ++q) {
        auto i = pairs.i[q], j = pairs.j[q];
        Vec3 dvec = p.x[j] - p.x[i];
        double dist = norm(dvec);
        double ov = p.radius[i] + p.radius[j] - dist;
        if (ov <= 0 || dist == 0) continue;
        Vec3 nrm = dvec / dist;
        worst = std::max(worst, ov / std::min(p.radius[i], p.radius[j]));
        push[i] -= nrm * (0.5 * ov);
        push[j] += nrm * (0.5 * ov);
      }
      for (std::size_t k = 0; k < n; ++k) {
        p.x[k] += push[k] * 0.5;
        for (int c = 0; c < (two ? 2 : 3); ++c)
          p.x[k][c] = std::clamp(p.x[k][c], lo[c] + p.radius[k], hi[c] - p.radius[k]);
      }
      if (worst < tol) break;
    }
  };
  const int stages = 40;
  for (int st = 1; st <= stages; ++st) {
    double scale = scale_full * (0.3 + 0.7 * st / stages);
    for (std::size_t k = 0; k < n; ++k) p.radius[k] = rfinal[k] * scale;
    relax(60, 1e-3);
  }
  relax(2000, 1e-5);
  // What overlap is left (a jammed packing cannot reach the target exactly)
  // is removed by shrinking each particle by half its largest overlap, so the
  // packing starts free of locked-in contact forces.
  ns.build(p, pairs);
  std::vector<double> shrink(n, 0.0);
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    auto i = pairs.i[q], j = pairs.j[q];
    double ov = p.radius[i] + p.radius[j] - norm(p.x[j] - p.x[i]);
    if (ov <= 0) continue;
    shrink[i] = std::max(shrink[i], 0.5 * ov * (1 + 1e-9));
    shrink[j] = std::max(shrink[j], 0.5 * ov * (1 + 1e-9));
  }
  for (std::size_t k = 0; k < n; ++k) p.radius[k] -= shrink[k];
  std::vector<Sphere> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = {p.x[k], p.radius[k]};
  // The seeds were placed in random order: sort the packing so that
  // neighbours sit close in memory (ids follow this order). Measured on a
  // bonded 2-D random packing of 163,000 particles: 420 -> 190 ns per
  // particle-step.
  sort_by_cell(out, 2 * rmax);
  return out;
}

}  // namespace hfdem
