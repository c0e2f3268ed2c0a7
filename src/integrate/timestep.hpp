#pragma once
// Critical time step estimate (PFC's): for each particle,
//   dt_t = sqrt(m / k_t),  k_t = sum over its bonds and (possible) contacts
//          of the normal plus shear stiffness, walls included;
//   dt_r = sqrt(I / k_r),  k_r = sum of rotational stiffness
//          (bond kn I + ks J + shear springs times the lever arm squared).
// dt_crit = min over particles. For a chain of masses m and springs k this
// gives sqrt(m/(2k)), below the exact limit 2/omega_max = sqrt(m/k) by
// sqrt(2), so it is conservative. The run uses safety * dt_crit.
#include "bond/bonds.hpp"
#include "boundary/walls.hpp"
#include "contact/contacts.hpp"

namespace hfdem {

struct TimeStepEstimate {
  double dt_crit = 0;
  std::ptrdiff_t limiting_particle = -1;
};

TimeStepEstimate estimate_critical_timestep(const Particles& p, const Bonds& b, const Incidence& bond_incidence,
                                            const Contacts& c, const Walls& w, const ContactParams& cp);

}  // namespace hfdem
