#include "integrate/timestep.hpp"

#include <cmath>
#include <limits>

#include "contact/micro_params.hpp"

namespace hfdem {

TimeStepEstimate estimate_critical_timestep(const Particles& p, const Bonds& b, const Incidence& bond_incidence,
                                            const Contacts& c, const Walls& w, const ContactParams& cp) {
  const std::size_t n = p.size();
  std::vector<double> kt(n, 0), kr(n, 0);
  // Sums per particle in the order of its incidence lists (sorted by the
  // partner's id), so the estimate does not depend on memory order.
  for (std::size_t q = 0; q < n; ++q) {
    const double r2 = p.radius[q] * p.radius[q];
    for (std::uint32_t s = bond_incidence.start[q]; s < bond_incidence.start[q + 1]; ++s) {
      std::uint32_t k = bond_incidence.entry[s] >> 1;
      if (b.status[k] != BondStatus::intact) continue;
      const auto& sec = b.section[k];
      kt[q] += (b.kn[k] + b.ks[k]) * sec.A;
      kr[q] += b.kn[k] * sec.I + b.ks[k] * sec.J + b.ks[k] * sec.A * r2;
    }
    // Every listed neighbour pair may come into contact.
    for (std::uint32_t s = c.incidence.start[q]; s < c.incidence.start[q + 1]; ++s) {
      const auto& law = c.law[c.incidence.entry[s] >> 1];
      kt[q] += law.kn + law.ks;
      kr[q] += law.ks * r2;
    }
  }
  TimeStepEstimate e;
  e.dt_crit = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    double kw = w.stiffness_at(p, i);
    // A particle with nothing around it still gets the stiffness of one
    // contact with its own kind, so the estimate stays finite and safe.
    double kself = contact_normal_stiffness(p.dim, p.radius[i], p.radius[i], p.modulus[i], p.modulus[i]);
    double ktt = kt[i] + kw + (kt[i] == 0 ? kself * (1 + 1 / cp.stiffness_ratio) : 0.0);
    double krr = kr[i] + (kr[i] == 0 ? kself / cp.stiffness_ratio * p.radius[i] * p.radius[i] : 0.0);
    double dt = std::sqrt(p.mass[i] / ktt);
    if (krr > 0) dt = std::min(dt, std::sqrt(p.inertia[i] / krr));
    if (dt < e.dt_crit) {
      e.dt_crit = dt;
      e.limiting_particle = static_cast<std::ptrdiff_t>(i);
    }
  }
  return e;
}

}  // namespace hfdem
