#include "integrate/timestep.hpp"

#include <cmath>
#include <limits>

#include "contact/micro_params.hpp"

namespace hfdem {

TimeStepEstimate estimate_critical_timestep(const Particles& p, const Bonds& b, const Contacts& c,
                                            const Walls& w, const ContactParams& cp) {
  const std::size_t n = p.size();
  std::vector<double> kt(n, 0), kr(n, 0);
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.status[k] != BondStatus::intact) continue;
    const auto& s = b.section[k];
    double t = (b.kn[k] + b.ks[k]) * s.A;
    for (auto q : {b.i[k], b.j[k]}) {
      kt[q] += t;
      kr[q] += b.kn[k] * s.I + b.ks[k] * s.J + b.ks[k] * s.A * p.radius[q] * p.radius[q];
    }
  }
  // Every listed neighbour pair may come into contact.
  for (std::size_t k = 0; k < c.size(); ++k) {
    const auto& law = c.law[k];
    for (auto q : {c.pairs.i[k], c.pairs.j[k]}) {
      kt[q] += law.kn + law.ks;
      kr[q] += law.ks * p.radius[q] * p.radius[q];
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
