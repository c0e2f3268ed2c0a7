#include "bond/bond_forces.hpp"

#include "core/parallel.hpp"
#include "contact/pair_kinematics.hpp"

namespace hfdem {

void BondForces::resize(const Bonds& b, const Particles& p) {
  force_j.assign(b.size(), {});
  moment_i.assign(b.size(), {});
  moment_j.assign(b.size(), {});
  breaking.assign(b.size(), 0);
  incidence.build(p.size(), b.i, b.j, p.id);
}

std::size_t compute_bond_forces(Bonds& b, const Particles& p, double dt, double time, std::int64_t step,
                                BondForces& out) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(b.size());
  std::size_t nbreak = 0;
#pragma omp parallel for schedule(static) reduction(+ : nbreak) if (n > kParallelMin)
  for (std::ptrdiff_t kk = 0; kk < n; ++kk) {
    const std::size_t k = static_cast<std::size_t>(kk);
    if (b.status[k] != BondStatus::intact) continue;
    const std::uint32_t i = b.i[k], j = b.j[k];
    PairGeometry g = pair_geometry(p.x[i], p.x[j], p.radius[i], p.radius[j]);
    Vec3 vc = contact_velocity(g, p.v[i], p.w[i], p.v[j], p.w[j]);
    Vec3 dus = tangential(vc, g.n) * dt;
    Vec3 dtheta = (p.w[j] - p.w[i]) * dt;
    ParallelBondLaw law{b.kn[k], b.ks[k]};
    const bool strain = b.limits[k].criterion == BreakCriterion::strain;
    BondState s = law.evaluate(b.state[k], b.section[k], g.n, g.dist, b.L0[k], dus, dtheta, strain);
    BondStatus st = check_failure(s, b.section[k], b.limits[k], g.dist, b.L0[k]);
    b.state[k] = s;
    if (st != BondStatus::intact) {
      b.status[k] = st;
      out.breaking[k] = 1;
      out.force_j[k] = out.moment_i[k] = out.moment_j[k] = {};
      ++nbreak;
      continue;
    }
    // Bond forces act at the bond centre (the contact point of the pair).
    Vec3 F = g.n * s.fn + s.fs;
    Vec3 M = g.n * s.mn + s.ms;
    out.force_j[k] = F;
    out.moment_j[k] = cross(g.cj, F) + M;
    out.moment_i[k] = cross(g.ci, -F) - M;
  }
  if (nbreak > 0) {
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (!out.breaking[k]) continue;
      out.breaking[k] = 0;
      const std::uint32_t i = b.i[k], j = b.j[k];
      PairGeometry g = pair_geometry(p.x[i], p.x[j], p.radius[i], p.radius[j]);
      b.breaks.push_back({static_cast<std::uint32_t>(k), b.status[k], time, step, p.x[i] + g.ci});
    }
  }
  return nbreak;
}

}  // namespace hfdem
