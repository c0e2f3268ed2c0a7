#include "genesis/genesis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "contact/micro_params.hpp"
#include "core/error.hpp"
#include "neighbor/neighbor.hpp"

namespace hfdem {

namespace {

constexpr double kPi = std::numbers::pi;

double particle_measure(bool two, double r) { return two ? kPi * r * r : 4.0 / 3.0 * kPi * r * r * r; }

// Mean of r^2 (2-D) or r^3 (3-D) for r uniform in [a, b].
double mean_power(bool two, double a, double b) {
  const int k = two ? 2 : 3;
  if (b - a < 1e-14 * b) return std::pow(a, k);
  return (std::pow(b, k + 1) - std::pow(a, k + 1)) / ((k + 1) * (b - a));
}

// The relaxation: positions move to a minimum of the overlap energy
// 1/2 sum ov^2 over pairs and walls (unit stiffness and mass) by FIRE
// (Bitzek et al. 2006). Deterministic: pairs in the fixed order of the
// neighbour list, forces summed per pair in that order.
class Relaxer {
 public:
  Relaxer(Particles& p, const Vec3& lo, const Vec3& hi, double skin)
      : p_(p), lo_(lo), hi_(hi), ns_(skin), f_(p.size()), v_(p.size()) {
    ndim_ = p.dim == Dim::two ? 2 : 3;
  }
  void radii_changed() { rebuild_ = true; }
  // Iterates until max |F| < ftol or max_it; returns the iterations.
  int relax(double ftol, int max_it) {
    std::fill(v_.begin(), v_.end(), Vec3{});
    double dt = dt0_, alpha = 0.1;
    int since_neg = 0, it = 0;
    for (; it < max_it; ++it) {
      const double fmax = forces();
      if (fmax < ftol) break;
      double P = 0, vn = 0, fn = 0;
      for (std::size_t k = 0; k < f_.size(); ++k) {
        P += dot(f_[k], v_[k]);
        vn += norm2(v_[k]);
        fn += norm2(f_[k]);
      }
      if (P > 0) {
        const double mix = fn > 0 ? alpha * std::sqrt(vn / fn) : 0;
        for (std::size_t k = 0; k < f_.size(); ++k) v_[k] = v_[k] * (1 - alpha) + f_[k] * mix;
        if (++since_neg > 5) {
          dt = std::min(dt * 1.1, dtmax_);
          alpha *= 0.99;
        }
      } else {
        std::fill(v_.begin(), v_.end(), Vec3{});
        dt *= 0.5;
        alpha = 0.1;
        since_neg = 0;
      }
      for (std::size_t k = 0; k < f_.size(); ++k) {
        v_[k] += f_[k] * dt;
        p_.x[k] += v_[k] * dt;
      }
    }
    return it;
  }
  const PairIndex& pairs() const { return pairs_; }
  void refresh_pairs() {
    ns_.build(p_, pairs_);
    rebuild_ = false;
  }

 private:
  double forces() {
    if (rebuild_ || ns_.needs_rebuild(p_)) refresh_pairs();
    std::fill(f_.begin(), f_.end(), Vec3{});
    for (std::size_t q = 0; q < pairs_.size(); ++q) {
      const auto i = pairs_.i[q], j = pairs_.j[q];
      const Vec3 d = p_.x[j] - p_.x[i];
      const double dist2 = norm2(d), rs = p_.radius[i] + p_.radius[j];
      if (dist2 >= rs * rs || dist2 == 0) continue;
      const double dist = std::sqrt(dist2);
      const Vec3 push = d * ((rs - dist) / dist);
      f_[i] -= push;
      f_[j] += push;
    }
    double fmax2 = 0;
    for (std::size_t k = 0; k < f_.size(); ++k) {
      const double r = p_.radius[k];
      for (int c = 0; c < ndim_; ++c) {
        const double a = p_.x[k][c] - lo_[c], b = hi_[c] - p_.x[k][c];
        if (a < r) f_[k][c] += r - a;
        if (b < r) f_[k][c] -= r - b;
      }
      fmax2 = std::max(fmax2, norm2(f_[k]));
    }
    return std::sqrt(fmax2);
  }

  Particles& p_;
  Vec3 lo_, hi_;
  NeighborSearch ns_;
  PairIndex pairs_;
  std::vector<Vec3> f_, v_;
  int ndim_ = 2;
  bool rebuild_ = true;
  double dt0_ = 0.1, dtmax_ = 0.45;
};

// Isotropic stress of the contact overlaps over the box volume:
// p = 1/(D V) sum_c K_n ov |d|  (compression > 0).
double overlap_stress(const Particles& p, const PairIndex& pairs, double modulus, double volume) {
  double s = 0;
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const auto i = pairs.i[q], j = pairs.j[q];
    const double d = norm(p.x[j] - p.x[i]), ri = p.radius[i], rj = p.radius[j];
    if (d >= ri + rj) continue;
    s += contact_normal_stiffness(p.dim, ri, rj, modulus, modulus) * (ri + rj - d) * d;
  }
  return s / ((p.dim == Dim::two ? 2.0 : 3.0) * volume);
}

}  // namespace

BondedAssembly run_genesis(const GenesisConfig& c, GenesisReport* rep_out) {
  const auto t0 = std::chrono::steady_clock::now();
  GenesisReport rep;
  const bool two = c.dim == Dim::two;
  const int nd = two ? 2 : 3;
  if (c.sizes.empty()) throw InputError("particles.radii", {}, "no size distribution");
  const Vec3 lo{}, hi{c.size.x, c.size.y, two ? 0.0 : c.size.z};
  const double vol = c.size.x * c.size.y * (two ? 1.0 : c.size.z);
  Rng rng(c.seed);

  // 1 The radii: a class drawn with probability proportional to its number
  // share (volume fraction / mean particle measure), then uniform in it.
  double rmin = 1e300, rmax = 0, wsum = 0;
  std::vector<double> w;
  for (const auto& k : c.sizes) {
    rmin = std::min(rmin, k.r_lo);
    rmax = std::max(rmax, k.r_hi);
    w.push_back(k.fraction / mean_power(two, k.r_lo, k.r_hi));
    wsum += w.back();
  }
  double mean_measure = 0;  // per particle, at final size
  for (std::size_t k = 0; k < w.size(); ++k)
    mean_measure += w[k] / wsum * (two ? kPi : 4.0 / 3.0 * kPi) * mean_power(two, c.sizes[k].r_lo, c.sizes[k].r_hi);
  const double phi_guess = two ? 0.845 : 0.64;  // random close packing of such mixtures
  const auto n = static_cast<std::size_t>(std::ceil(phi_guess * vol / mean_measure));
  std::vector<double> rf(n);
  for (auto& r : rf) {
    double u = rng.uniform() * wsum;
    std::size_t k = 0;
    while (k + 1 < w.size() && u >= w[k]) u -= w[k++];
    r = rng.uniform(c.sizes[k].r_lo, c.sizes[k].r_hi);
  }
  double solid = 0;
  for (double r : rf) solid += particle_measure(two, r);

  Particles p;
  p.dim = c.dim;
  // Start at 80 % of the guessed final fraction: centres uniform in the box
  // (overlaps allowed; the first relaxation removes them).
  double scale = std::pow(0.8 * phi_guess * vol / solid, 1.0 / nd);
  {
    // Sorted by cell before the relaxation (deterministic): neighbours then
    // lie close in memory, which makes the force loop about cache-bound
    // rather than latency-bound at large N (docs/performance.md).
    std::vector<Sphere> start(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double r = rf[k] * scale;
      start[k] = {Vec3{rng.uniform(lo.x + r, hi.x - r), rng.uniform(lo.y + r, hi.y - r),
                       two ? 0.0 : rng.uniform(lo.z + r, hi.z - r)},
                  rf[k]};
    }
    sort_by_cell(start, 2 * rmax);
    for (std::size_t k = 0; k < n; ++k) {
      rf[k] = start[k].r;
      p.add(static_cast<std::int64_t>(k), start[k].x, rf[k] * scale, 1.0, 1.0, 0.0);
    }
  }
  Relaxer rx(p, lo, hi, 0.3 * rmin);
  auto set_scale = [&](double s) {
    scale = s;
    for (std::size_t k = 0; k < n; ++k) p.radius[k] = rf[k] * s;
    rx.radii_changed();
  };
  // The mean overlap that gives sigma_0 (about 2 sigma_0/E R in 2-D and
  // 3-D, see docs/case-file.md): the relaxation resolves forces below it.
  const double rmean_f = std::pow(mean_measure / (two ? kPi : 4.0 / 3.0 * kPi), 1.0 / nd);
  const double ov_target = 2 * c.isotropic_stress / c.modulus * rmean_f;
  // The force tolerance: 0.3 of the target overlap. A residual force f
  // leaves overlaps of about f, so the stress read after a stage is off by
  // up to ~0.3 sigma_0 while the packing is loose; the servo's own band is
  // 25 %, and the stages near sigma_0 are dominated by the contact network.
  // 0.1 (the first version) cost 2.6 x the iterations (29,046 against
  // 11,055 at 10^4 discs) for the same solid fraction (0.8433 against
  // 0.8429); 1.0 lost 0.002 in solid fraction (0.8413), too close to 0.84.
  const double ftol = std::max(0.3 * ov_target, 1e-9 * rmean_f);
  const int max_it = 2000;
  auto stress = [&] {
    rx.refresh_pairs();
    return overlap_stress(p, rx.pairs(), c.modulus, vol);
  };

  // 2 Radius expansion to sigma_0: steps of 1 % in radius while the packing
  // is loose; then secant/bisection on the scale.
  rep.relax_iterations += rx.relax(ftol, max_it);
  const double target = c.isotropic_stress, tol = c.stress_tolerance;
  auto servo = [&] {
    double s_lo = 0, s_hi = 0, p_lo = 0, p_hi = 0, sig = 0, step = 0.01, s_prev = 0, p_prev = 0;
    int last_it = 0;
    for (int st = 0; st < 200; ++st) {
      sig = stress();
      ++rep.expansion_steps;
      if (std::abs(sig / target - 1) <= tol) break;
      // A small packing's stress jumps at jamming: once the bracket is
      // closed to 1e-6 of the scale, the jammed side is taken.
      if (s_lo > 0 && s_hi > 0 && s_hi - s_lo < 1e-6 * s_hi) {
        if (sig < target) {
          set_scale(s_hi);
          rep.relax_iterations += rx.relax(ftol, max_it);
          sig = stress();
        }
        break;
      }
      if (sig < target) {
        s_lo = scale;
        p_lo = sig;
      } else {
        s_hi = scale;
        p_hi = sig;
      }
      double s_new;
      if (s_hi == 0) {
        // Approaching jamming the relaxation slows down (and the stress
        // starts to rise): smaller steps, so as not to overshoot far.
        if (last_it > 1000 || sig > 0.05 * target) step = std::max(0.3 * step, 2e-4);
        s_new = scale * (1 + step);
        // Once the stress rises steadily below sigma_0 (large N jams
        // gradually), the secant of the last two stages aims at sigma_0,
        // at most 10 minimum steps at a time; an overshoot closes the
        // bracket, handled below.
        if (s_prev > 0 && sig > 0.05 * target && sig > p_prev) {
          const double ds = (target - sig) * (scale - s_prev) / (sig - p_prev);
          s_new = scale + std::clamp(ds, 2e-4 * scale, 2e-3 * scale);
        }
        s_prev = scale;
        p_prev = sig;
      } else if (s_lo == 0) {
        s_new = scale * 0.995;
      } else {
        // p grows about linearly with the scale above jamming.
        s_new = p_lo > 0.05 * target ? s_lo + (target - p_lo) * (s_hi - s_lo) / (p_hi - p_lo) : 0.5 * (s_lo + s_hi);
        s_new = std::clamp(s_new, s_lo + 0.1 * (s_hi - s_lo), s_hi - 0.1 * (s_hi - s_lo));
      }
      set_scale(s_new);
      const int itn = rx.relax(ftol, max_it);
      last_it = itn;
      rep.relax_iterations += itn;
    }
    return sig;
  };
  rep.stress_reached = servo();

  // 3 Floater elimination: a floater's own size factor grows until it
  // touches its need-th nearest neighbour; then the expansion servo brings
  // the stress back to sigma_0, and so on, until no floater is left after
  // the servo. After one such round the servo stops (each undoes some of
  // the growth and costs a full expansion): the later rounds only grow and
  // relax, so the stress ends above sigma_0; it is reported (and relaxed on
  // request).
  const std::size_t need = two ? 3 : 4;
  auto bonded = [&](std::size_t i, std::size_t j) {
    const double g = norm(p.x[j] - p.x[i]) - p.radius[i] - p.radius[j];
    return g < c.bond_gap * std::min(p.radius[i], p.radius[j]);
  };
  {
    NeighborSearch wide(2 * rmax);
    PairIndex near;
    std::vector<std::vector<double>> gaps(n);
    for (int round = 0; round < c.floater_rounds; ++round) {
      wide.build(p, near);
      std::vector<std::size_t> count(n, 0);
      for (std::size_t q = 0; q < near.size(); ++q)
        if (bonded(near.i[q], near.j[q])) ++count[near.i[q]], ++count[near.j[q]];
      // A wall in reach is a neighbour too (radius i reaches it at the
      // distance of the centre from the wall), and a wall contact counts.
      for (auto& g : gaps) g.clear();
      for (std::size_t k = 0; k < n; ++k)
        for (int ax = 0; ax < nd; ++ax)
          for (double dw : {p.x[k][ax] - lo[ax], hi[ax] - p.x[k][ax]}) {
            if (dw - p.radius[k] < c.bond_gap * p.radius[k]) ++count[k];
            if (dw < p.radius[k] + 2 * rmax) gaps[k].push_back(dw);
          }
      for (std::size_t k = 0; k < n; ++k)
        if (count[k] >= need) gaps[k].clear();
      for (std::size_t q = 0; q < near.size(); ++q) {
        const auto i = near.i[q], j = near.j[q];
        const double d = norm(p.x[j] - p.x[i]);
        if (count[i] < need) gaps[i].push_back(d - p.radius[j]);  // radius i must reach this to touch j
        if (count[j] < need) gaps[j].push_back(d - p.radius[i]);
      }
      std::size_t grown = 0;
      for (std::size_t k = 0; k < n; ++k) {
        if (count[k] >= need || gaps[k].size() < need) continue;
        std::nth_element(gaps[k].begin(), gaps[k].begin() + (need - 1), gaps[k].end());
        // Grown to touch its need-th nearest neighbour with the target overlap.
        const double r_new = gaps[k][need - 1] + ov_target + 0.5 * c.bond_gap * rmin;
        if (r_new > p.radius[k]) {
          rf[k] = r_new / scale;
          p.radius[k] = r_new;
          ++grown;
        }
      }
      if (grown == 0) break;
      rep.floaters_grown += grown;
      ++rep.floater_rounds;
      rx.radii_changed();
      const int itf = rx.relax(ftol, 300);
      rep.relax_iterations += itf;
      if (round < 1) rep.stress_reached = servo();
    }
  }
  rx.refresh_pairs();
  rep.locked_in_before_relax = overlap_stress(p, rx.pairs(), c.modulus, vol);

  // 4 Bonds, after sorting by cell (ids follow the memory order).
  std::vector<Sphere> s(n);
  for (std::size_t k = 0; k < n; ++k) s[k] = {p.x[k], p.radius[k]};
  sort_by_cell(s, 2 * rmax);
  BondedAssembly a;
  a.dim = c.dim;
  a.lo = lo;
  a.hi = hi;
  Particles q;
  q.dim = c.dim;
  for (std::size_t k = 0; k < n; ++k) {
    a.id.push_back(static_cast<std::int64_t>(k));
    q.add(static_cast<std::int64_t>(k), s[k].x, s[k].r, 1.0, 1.0, 0.0);
  }
  NeighborSearch bs(c.bond_gap * rmax * (1 + 1e-9) + 1e-12 * rmax);
  PairIndex cand;
  bs.build(q, cand);
  for (std::size_t k = 0; k < cand.size(); ++k) {
    const auto i = cand.i[k], j = cand.j[k];
    const double d = norm(q.x[j] - q.x[i]);
    if (d - q.radius[i] - q.radius[j] >= c.bond_gap * std::min(q.radius[i], q.radius[j])) continue;
    a.bi.push_back(i);
    a.bj.push_back(j);
    a.length.push_back(d);
  }
  // 5 Relaxation of the locked-in stress: each particle shrinks by half its
  // largest overlap (so no pair overlaps); the bonds stay.
  if (c.relax_locked_in) {
    std::vector<double> shrink(n, 0.0);
    for (std::size_t k = 0; k < a.bi.size(); ++k) {
      const double ov = q.radius[a.bi[k]] + q.radius[a.bj[k]] - a.length[k];
      if (ov <= 0) continue;
      for (auto i : {a.bi[k], a.bj[k]}) shrink[i] = std::max(shrink[i], 0.5 * ov * (1 + 1e-12));
    }
    for (std::size_t k = 0; k < n; ++k) s[k].r -= shrink[k];
  }
  a.s = std::move(s);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rep_out) *rep_out = rep;
  return a;
}

}  // namespace hfdem
