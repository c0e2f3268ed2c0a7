#pragma once
// Shared helpers of the verification suite (docs/verification.md): small
// model builders and the reporting of measured values. Every test prints
// one "[verification]" line per compared quantity (measured, closed form,
// relative error, tolerance) and records it as a test property, so the
// numbers in docs/verification.md come from a real run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "contact/micro_params.hpp"
#include "sim/simulation.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hfdem::verif {

// Runs the enclosing scope on one thread. For models of a few particles a
// parallel region per phase costs more than the work, and two test
// processes side by side (ctest -j2) would oversubscribe the cores. Results
// do not depend on the thread count (Invariance.* checks that bitwise).
class SerialThreads {
 public:
#ifdef _OPENMP
  SerialThreads() : prev_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SerialThreads() { omp_set_num_threads(prev_); }
#else
  SerialThreads() = default;
#endif
  SerialThreads(const SerialThreads&) = delete;
  SerialThreads& operator=(const SerialThreads&) = delete;

 private:
#ifdef _OPENMP
  int prev_;
#endif
};

// Relative error of a measured value against the closed form.
inline double rel_err(double measured, double expected) { return (measured - expected) / expected; }

// Prints and records one comparison; returns the relative error.
inline double report(const std::string& what, double measured, double expected, double tol) {
  const double e = rel_err(measured, expected);
  std::printf("[verification] %-44s measured % .9e  closed form % .9e  rel.err % .3e  tol %.1e\n", what.c_str(),
              measured, expected, e, tol);
  std::fflush(stdout);
  ::testing::Test::RecordProperty(what, std::to_string(measured) + " vs " + std::to_string(expected) +
                                            " (rel.err " + std::to_string(e) + ")");
  return e;
}

// Prints and records a value that has no closed form of its own (an
// invariant that should be zero, a count); returns it.
inline double report_value(const std::string& what, double value, double bound) {
  std::printf("[verification] %-44s value    % .9e  bound % .3e\n", what.c_str(), value, bound);
  std::fflush(stdout);
  ::testing::Test::RecordProperty(what, std::to_string(value));
  return value;
}

// Bond section with the closed forms written out here, independently of
// micro_params.hpp (the tests compare against these):
//   2-D (unit thickness): A = 2 R, I = 2/3 R^3, J = 0
//   3-D: A = pi R^2, I = pi R^4/4, J = pi R^4/2
inline BondSection closed_form_section(Dim d, double rb) {
  const double pi = 3.14159265358979323846;
  if (d == Dim::two) return {2 * rb, 2.0 / 3.0 * rb * rb * rb, 0.0, rb};
  return {pi * rb * rb, pi * rb * rb * rb * rb / 4, pi * rb * rb * rb * rb / 2, rb};
}

// Bond energy held in a bond state: Fn^2/(2 kn A) + |Fs|^2/(2 ks A)
// + |Ms|^2/(2 kn I) + Mn^2/(2 ks J) (each spring is linear, so its energy
// is force^2/(2 stiffness)).
inline double bond_energy(const Bonds& b) {
  double e = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.status[k] != BondStatus::intact) continue;
    const auto& s = b.section[k];
    const auto& st = b.state[k];
    e += st.fn * st.fn / (2 * b.kn[k] * s.A);
    if (b.ks[k] > 0) e += norm2(st.fs) / (2 * b.ks[k] * s.A);
    if (s.I > 0) e += norm2(st.ms) / (2 * b.kn[k] * s.I);
    if (s.J > 0 && b.ks[k] > 0) e += st.mn * st.mn / (2 * b.ks[k] * s.J);
  }
  return e;
}

// A straight chain of n equal particles along x at spacing L, with radius
// r < L/2 (a gap, so that contact springs never engage), joined by bonds
// of normal stiffness k_axial = kn_bar A (the spring constant of the
// chain) and shear stiffness ks_bar A. Density rho, particle modulus E.
struct ChainSpec {
  Dim dim = Dim::two;
  int n = 50;
  double L = 1.0, r = 0.45, rho = 1.0, E = 1.0;
  double k_axial = 1.0;      // kn_bar * A
  double shear_ratio = 0.0;  // ks_bar / kn_bar
  double lambda = 1.0;       // bond radius multiplier (R_bar = lambda r)
};

inline Simulation make_chain(const ChainSpec& c) {
  Simulation s;
  s.particles.dim = c.dim;
  for (int q = 0; q < c.n; ++q) s.particles.add(q, {q * c.L, 0, 0}, c.r, c.rho, c.E, 0.0);
  const BondSection sec = closed_form_section(c.dim, c.lambda * c.r);
  const double kn = c.k_axial / sec.A;
  for (int q = 0; q + 1 < c.n; ++q)
    s.bonds.add(static_cast<std::uint32_t>(q), static_cast<std::uint32_t>(q + 1), kn, kn * c.shear_ratio, c.L, sec,
                BondLimits{BreakCriterion::strength, 1e300, 1e300});
  // Skin below the gap: no contact pair is listed while the chain is intact.
  s.neighbors = NeighborSearch(0.5 * (c.L - 2 * c.r));
  s.integrator.damping = 0;
  s.initialise();
  return s;
}

}  // namespace hfdem::verif
