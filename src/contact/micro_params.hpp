#pragma once
// Micro-parameters from macro ones (Potyondy & Cundall 2004, PFC's
// "deformability" relations). t = 1 is the out-of-plane thickness in 2-D.
//
// Contact (linear springs in series through the two particles):
//   A = 2 r t (2-D) or pi r^2 (3-D),  r = min(R_A, R_B)
//   K_n = A / (R_A/E_A + R_B/E_B)      (= A E/(2R) for equal particles)
//   K_s = K_n / kappa                  (kappa = normal-to-shear stiffness ratio)
// Parallel bond (stiffness per unit area, as in eq. 4):
//   R_bar = lambda min(R_A, R_B)
//   kn_bar = 1 / (R_A/Eb_A + R_B/Eb_B)  (= Eb/(R_A+R_B) for equal moduli)
//   ks_bar = kn_bar / kappa_bar
//   2-D: A = 2 R_bar t, I = 2/3 t R_bar^3, J unused
//   3-D: A = pi R_bar^2, I = pi R_bar^4 / 4, J = pi R_bar^4 / 2
#include <algorithm>
#include <numbers>

#include "particles/particles.hpp"

namespace hfdem {

struct SectionProperties {
  double A = 0, I = 0, J = 0;
};

inline SectionProperties section(Dim d, double r) {
  if (d == Dim::two) return {2 * r, 2.0 / 3.0 * r * r * r, 0.0};
  const double pi = std::numbers::pi;
  return {pi * r * r, 0.25 * pi * r * r * r * r, 0.5 * pi * r * r * r * r};
}

inline double contact_normal_stiffness(Dim d, double ra, double rb, double ea, double eb) {
  double r = std::min(ra, rb);
  return section(d, r).A / (ra / ea + rb / eb);
}

inline double bond_normal_stiffness(double ra, double rb, double ea, double eb) { return 1.0 / (ra / ea + rb / eb); }

// Wall contact: the wall is rigid, so only the particle's half-length counts.
inline double wall_normal_stiffness(Dim d, double r, double e) { return section(d, r).A * e / r; }

}  // namespace hfdem
