#include "contact/contacts.hpp"

#include "core/parallel.hpp"
#include <algorithm>
#include <unordered_map>

#include "contact/micro_params.hpp"
#include "contact/pair_kinematics.hpp"

namespace hfdem {

LinearContact make_contact_law(const Particles& p, std::size_t i, std::size_t j, const ContactParams& cp) {
  LinearContact c;
  c.kn = contact_normal_stiffness(p.dim, p.radius[i], p.radius[j], p.modulus[i], p.modulus[j]);
  c.ks = c.kn / cp.stiffness_ratio;
  c.mu = std::min(p.friction[i], p.friction[j]);
  return c;
}

namespace {
std::uint64_t key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(a) << 32) ^ static_cast<std::uint64_t>(b);
}
}  // namespace

void Contacts::rebuild(const Particles& p, NeighborSearch& ns, const ContactParams& cp) {
  std::unordered_map<std::uint64_t, Vec3> history;
  for (std::size_t k = 0; k < size(); ++k)
    if (fs[k] != Vec3{}) history[key(p.id[pairs.i[k]], p.id[pairs.j[k]])] = fs[k];
  ns.build(p, pairs);
  const std::size_t n = size();
  law.resize(n);
  fs.assign(n, {});
  fn.assign(n, 0);
  force_j.assign(n, {});
  moment_i.assign(n, {});
  moment_j.assign(n, {});
  touching.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    law[k] = make_contact_law(p, pairs.i[k], pairs.j[k], cp);
    if (!history.empty()) {
      auto it = history.find(key(p.id[pairs.i[k]], p.id[pairs.j[k]]));
      if (it != history.end()) fs[k] = it->second;
    }
  }
  incidence.build(p.size(), pairs.i, pairs.j, p.id);
}

void Contacts::compute(const Particles& p, double dt) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(size());
  if (touching.size() != size()) touching.assign(size(), 1);  // after a restore: sized once
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::ptrdiff_t kk = 0; kk < n; ++kk) {
    const std::size_t k = static_cast<std::size_t>(kk);
    const std::uint32_t i = pairs.i[k], j = pairs.j[k];
    // Surely apart (centre distance above R_i + R_j with a margin of 5e-13,
    // far above the rounding of either form): no square root or division.
    // pair_geometry would give overlap <= 0 here, so the branch below is
    // taken either way.
    const double rsum = p.radius[i] + p.radius[j];
    if (norm2(p.x[j] - p.x[i]) > rsum * rsum * (1 + 1e-12)) {
      touching[k] = 0;
      fs[k] = {};
      fn[k] = 0;
      force_j[k] = moment_i[k] = moment_j[k] = {};
      continue;
    }
    PairGeometry g = pair_geometry(p.x[i], p.x[j], p.radius[i], p.radius[j]);
    if (g.overlap <= 0) {
      touching[k] = 0;
      fs[k] = {};
      fn[k] = 0;
      force_j[k] = moment_i[k] = moment_j[k] = {};
      continue;
    }
    touching[k] = 1;
    Vec3 vc = contact_velocity(g, p.v[i], p.w[i], p.v[j], p.w[j]);
    Vec3 dus = tangential(vc, g.n) * dt;
    ContactForce c = law[k].evaluate(g.overlap, rotate_into_plane(fs[k], g.n), dus);
    fs[k] = c.fs;
    fn[k] = c.fn;
    Vec3 F = g.n * c.fn + c.fs;  // on j
    force_j[k] = F;
    moment_j[k] = cross(g.cj, F);
    moment_i[k] = cross(g.ci, -F);
  }
}

std::size_t Contacts::active() const {
  return static_cast<std::size_t>(std::count_if(fn.begin(), fn.end(), [](double f) { return f > 0; }));
}

}  // namespace hfdem
