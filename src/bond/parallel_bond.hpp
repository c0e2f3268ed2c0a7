#pragma once
// Parallel bond (Potyondy & Cundall 2004; paper eqs. 4-7).
//   Fn = kn_bar A (L0 - d)          normal force, > 0 in compression (total
//                                   form of dFn = kn_bar A dUn: no drift)
//   dFs = -ks_bar A dUs             shear force on j, incremental
//   dMn = -ks_bar J dtheta_n        twisting moment (3-D only)
//   dMs = -kn_bar I dtheta_s        bending moment
// Breaking, one of two criteria chosen per case:
//   strength (eq. 7, Fn > 0 compression):
//     sigma_max = -Fn/A + |Ms| R_bar / I >= sigma_c  -> tension
//     tau_max   = |Fs|/A + |Mn| R_bar / J >= tau_c   -> shear
//   strain (the paper's example):
//     (d - L0)/L0 >= eps_t -> tension;  |Us|/L0 >= eps_s -> shear
// When both modes exceed their limit in the same step, the one with the
// larger ratio to its limit is recorded.
#include <cmath>
#include <cstdint>

#include "core/vec.hpp"

namespace hfdem {

enum class BondStatus : std::uint8_t { intact = 0, broken_tension = 1, broken_shear = 2 };
enum class BreakCriterion : std::uint8_t { strength, strain };

struct BondState {
  double fn = 0;  // > 0 compression
  Vec3 fs;        // shear force on j
  double mn = 0;  // twisting moment on j about n
  Vec3 ms;        // bending moment on j
  Vec3 us;        // accumulated shear displacement of j relative to i
};

struct BondSection {
  double A = 0, I = 0, J = 0, R = 0;  // area, moment of inertia, polar moment, bond radius
};

struct ParallelBondLaw {
  double kn = 0, ks = 0;  // stiffness per unit area

  // Updates the state for the current geometry: n unit normal, dist centre
  // distance, L0 length at formation, dus shear displacement increment,
  // dtheta relative rotation increment (of j relative to i). 2-D passes
  // J = 0, which drops the twist.
  BondState evaluate(const BondState& prev, const BondSection& s, const Vec3& n, double dist, double L0,
                     const Vec3& dus, const Vec3& dtheta) const {
    BondState b;
    b.fn = kn * s.A * (L0 - dist);
    b.us = rotate_into_plane(prev.us, n) + dus;
    b.fs = rotate_into_plane(prev.fs, n) - dus * (ks * s.A);
    double dtn = dot(dtheta, n);
    b.mn = prev.mn - ks * s.J * dtn;
    Vec3 dts = dtheta - n * dtn;
    b.ms = rotate_into_plane(prev.ms, n) - dts * (kn * s.I);
    return b;
  }

 private:
  static Vec3 rotate_into_plane(const Vec3& v, const Vec3& n) {
    double l2 = dot(v, v);
    if (l2 == 0) return v;
    Vec3 t = v - n * dot(v, n);
    double t2 = dot(t, t);
    return t2 > 0 ? t * std::sqrt(l2 / t2) : Vec3{};
  }
};

struct BondLimits {
  BreakCriterion criterion = BreakCriterion::strength;
  double tension = 0;  // sigma_c (stress) or eps_t (strain)
  double shear = 0;    // tau_c (stress) or eps_s (strain)
};

// Returns intact, or the mode of failure for this state.
inline BondStatus check_failure(const BondState& b, const BondSection& s, const BondLimits& lim, double dist,
                                double L0) {
  double rt = 0, rs = 0;  // ratios to the limits
  if (lim.criterion == BreakCriterion::strength) {
    double sigma = -b.fn / s.A + norm(b.ms) * s.R / s.I;
    double tau = norm(b.fs) / s.A + (s.J > 0 ? std::abs(b.mn) * s.R / s.J : 0.0);
    rt = sigma / lim.tension;
    rs = tau / lim.shear;
  } else {
    rt = (dist - L0) / L0 / lim.tension;
    rs = norm(b.us) / L0 / lim.shear;
  }
  if (rt < 1 && rs < 1) return BondStatus::intact;
  return rt >= rs ? BondStatus::broken_tension : BondStatus::broken_shear;
}

}  // namespace hfdem
