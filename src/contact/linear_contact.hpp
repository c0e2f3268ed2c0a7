#pragma once
// Linear contact law with Coulomb friction (paper eqs. 2-3):
//   F_n = K_n U_n                    (U_n overlap, > 0 only in contact)
//   dF_s = -K_s dU_s                 (incremental, kept per contact)
//   |F_s| <= mu F_n,  mu = min(mu_A, mu_B)
#include <algorithm>
#include <cmath>

#include "core/vec.hpp"

namespace hfdem {

struct ContactForce {
  double fn = 0;   // normal force, > 0 repulsive
  Vec3 fs;         // shear force on j
  bool sliding = false;
};

struct LinearContact {
  double kn = 0, ks = 0, mu = 0;

  // overlap > 0; fs_prev already rotated into the current plane; dus the
  // shear displacement increment of j relative to i in this step.
  ContactForce evaluate(double overlap, const Vec3& fs_prev, const Vec3& dus) const {
    ContactForce c;
    c.fn = kn * overlap;
    c.fs = fs_prev - dus * ks;
    double lim = mu * c.fn;
    double s = norm(c.fs);
    if (s > lim) {
      c.fs = s > 0 ? c.fs * (lim / s) : Vec3{};
      c.sliding = true;
    }
    return c;
  }
};

}  // namespace hfdem
