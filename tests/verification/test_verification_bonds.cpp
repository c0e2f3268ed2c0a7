// Verification of parallel-bond failure (VERIFICATION.md cases 6-7):
// thresholds of the strength criterion (eq. 7) in pure tension, bending,
// twist and shear and in combinations, and of the strain criterion.
//
// Set-up: two touching particles of radius R (L0 = 2R), both fix_all, so
// that the bond is driven kinematically: a fixed particle keeps its velocity
// and angular velocity, and the bond integrates them into its state. The
// section comes from the engine's section() and is compared with the
// closed forms written out in verification_util.hpp.
//   pure tension : v_j = +v n               -> Fn = -kn A v t
//   pure bending : w_i = -w e, w_j = +w e   -> |Ms| = kn I 2 w t   (e _|_ n; the
//                  contact points do not move: no shear)
//   pure twist   : w_i = -w n, w_j = +w n   -> |Mn| = ks J 2 w t   (3-D)
//   pure shear   : w_i = w_j = w e          -> |Us| = 2 w R t, no relative
//                  rotation, centres fixed (no bending, no stretch)
// Each drive reaches its threshold in about 2000 steps, so the state at the
// break overshoots the threshold by at most one increment, 1/2000 = 5e-4 of
// it: that (and the exact inequalities before/at the break) is the
// tolerance, far inside anything a wrong formula (a factor R_bar/R, 2, pi...)
// could pass.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "verification_util.hpp"

using namespace hfdem;
using hfdem::verif::report;
using hfdem::verif::report_value;

namespace {

constexpr double R = 0.5;         // particle radius
constexpr double lambda = 0.8;    // R_bar = lambda R (so that R_bar != R is visible)
constexpr double kn_bar = 1.3;    // per unit area
constexpr double ks_bar = 0.52;   // kappa_bar = 2.5
constexpr double sigma_c = 1e-3;  // tensile strength
constexpr double tau_c = 1.5e-3;  // shear strength
constexpr int steps_to_break = 2000;
// Drive increments are threshold / drive_div: the threshold falls between
// two steps (not on one, where round-off would decide the side).
constexpr double drive_div = steps_to_break + 0.37;

Simulation bonded_pair(Dim dim, BondLimits lim) {
  Simulation s;
  s.particles.dim = dim;
  s.particles.add(0, {0, 0, 0}, R, 1.0, 1.0, 0.0);
  s.particles.add(1, {2 * R, 0, 0}, R, 1.0, 1.0, 0.0);
  s.particles.fixed[0] = s.particles.fixed[1] = fix_all;
  const SectionProperties sp = section(dim, lambda * R);  // engine's section
  s.bonds.add(0, 1, kn_bar, ks_bar, 2 * R, BondSection{sp.A, sp.I, sp.J, lambda * R}, lim);
  s.neighbors = NeighborSearch(0.1);
  s.integrator.damping = 0;
  s.integrator.dt = 1.0;
  s.initialise();
  return s;
}

BondLimits strength() { return {BreakCriterion::strength, sigma_c, tau_c}; }

struct Drive {
  Vec3 vj, wi, wj;
};

void set_drive(Simulation& s, const Drive& d) {
  s.particles.v[0] = {};
  s.particles.v[1] = d.vj;
  s.particles.w[0] = d.wi;
  s.particles.w[1] = d.wj;
}

struct BreakRecord {
  bool broke = false;
  BondState before, at;  // state at the last intact step and at the break
  BondStatus mode = BondStatus::intact;
};

BreakRecord drive_until_break(Simulation& s, int max_steps) {
  BreakRecord r;
  for (int k = 0; k < max_steps; ++k) {
    r.before = s.bonds.state[0];
    s.step();
    if (s.bonds.status[0] != BondStatus::intact) {
      r.broke = true;
      r.at = s.bonds.state[0];
      r.mode = s.bonds.status[0];
      EXPECT_EQ(s.bonds.breaks.size(), 1u);
      if (!s.bonds.breaks.empty()) {
        EXPECT_EQ(s.bonds.breaks[0].bond, 0u);
        EXPECT_EQ(s.bonds.breaks[0].mode, r.mode);
        EXPECT_EQ(s.bonds.breaks[0].step, s.step_count);
      }
      // A broken bond carries no force from the step it breaks.
      EXPECT_EQ(s.bond_forces.force_j[0], Vec3{});
      return r;
    }
  }
  return r;
}

// The measured quantity at the break and just before it must bracket the
// threshold; the overshoot is at most one drive increment.
void expect_threshold(const std::string& what, double before, double at, double threshold, double increment) {
  EXPECT_LT(before, threshold) << what << ": the bond held past its threshold";
  EXPECT_GE(at, threshold) << what << ": the bond broke below its threshold";
  const double tol = increment / threshold * (1 + 1e-9);
  EXPECT_LE(verif::report(what, at, threshold, tol), tol);
}

std::string dim_tag(Dim d) { return d == Dim::two ? "2-D " : "3-D "; }

}  // namespace

TEST(BondSection, ClosedForms) {
  verif::SerialThreads serial;
  for (Dim d : {Dim::two, Dim::three}) {
    const SectionProperties sp = section(d, 0.37);
    const BondSection cf = verif::closed_form_section(d, 0.37);
    EXPECT_NEAR(sp.A, cf.A, 1e-15);
    EXPECT_NEAR(sp.I, cf.I, 1e-15);
    EXPECT_NEAR(sp.J, cf.J, 1e-15);
  }
}

// Case 6a. Pure tension breaks at F = sigma_c A, in tension.
TEST(BondStrength, PureTensionBreaksAtSigmaCTimesA) {
  verif::SerialThreads serial;
  for (Dim d : {Dim::two, Dim::three}) {
    Simulation s = bonded_pair(d, strength());
    const BondSection cf = verif::closed_form_section(d, lambda * R);
    const double stretch_break = sigma_c / kn_bar;  // sigma = kn_bar (d - L0)
    const double v = stretch_break / drive_div;
    set_drive(s, {{v, 0, 0}, {}, {}});
    BreakRecord b = drive_until_break(s, 2 * steps_to_break);
    ASSERT_TRUE(b.broke);
    EXPECT_EQ(b.mode, BondStatus::broken_tension);
    expect_threshold(dim_tag(d) + "tension: -Fn at break / (sigma_c A)", -b.before.fn, -b.at.fn, sigma_c * cf.A,
                     kn_bar * cf.A * v);
  }
}

// Case 6b. Pure bending breaks at |Ms| = sigma_c I / R_bar, in tension.
TEST(BondStrength, PureBendingBreaksAtSigmaCTimesIOverRbar) {
  verif::SerialThreads serial;
  for (Dim d : {Dim::two, Dim::three}) {
    Simulation s = bonded_pair(d, strength());
    const BondSection cf = verif::closed_form_section(d, lambda * R);
    const double rot_break = sigma_c / (kn_bar * cf.R);  // |Ms| R/I = kn theta R
    const double w = 0.5 * rot_break / drive_div;
    set_drive(s, {{}, {0, 0, -w}, {0, 0, w}});
    BreakRecord b = drive_until_break(s, 2 * steps_to_break);
    ASSERT_TRUE(b.broke);
    EXPECT_EQ(b.mode, BondStatus::broken_tension);
    EXPECT_EQ(b.at.fn, 0.0);
    EXPECT_EQ(norm(b.at.fs), 0.0);
    expect_threshold(dim_tag(d) + "bending: |Ms| at break / (sigma_c I/R)", norm(b.before.ms), norm(b.at.ms),
                     sigma_c * cf.I / cf.R, kn_bar * cf.I * 2 * w);
  }
}

// Case 6c. Pure twist (3-D) breaks at |Mn| = tau_c J / R_bar, in shear.
TEST(BondStrength, PureTwistBreaksAtTauCTimesJOverRbar) {
  verif::SerialThreads serial;
  Simulation s = bonded_pair(Dim::three, strength());
  const BondSection cf = verif::closed_form_section(Dim::three, lambda * R);
  const double rot_break = tau_c / (ks_bar * cf.R);
  const double w = 0.5 * rot_break / drive_div;
  set_drive(s, {{}, {-w, 0, 0}, {w, 0, 0}});
  BreakRecord b = drive_until_break(s, 2 * steps_to_break);
  ASSERT_TRUE(b.broke);
  EXPECT_EQ(b.mode, BondStatus::broken_shear);
  EXPECT_EQ(norm(b.at.ms), 0.0);
  expect_threshold("3-D twist: |Mn| at break / (tau_c J/R)", std::abs(b.before.mn), std::abs(b.at.mn),
                   tau_c * cf.J / cf.R, ks_bar * cf.J * 2 * w);
}

// Case 6d. Pure shear breaks at |Fs| = tau_c A, in shear; once by
// co-rotation (exact pure shear), once by translating j sideways, which
// also turns the bond by theta = u/L0 = 0.4 % at the break: the shear
// increment is then v cos(theta) dt and a stretch u^2/(2 L0) appears, both
// O(theta^2) = 1e-5, below the one-increment tolerance.
TEST(BondStrength, PureShearBreaksAtTauCTimesA) {
  verif::SerialThreads serial;
  for (Dim d : {Dim::two, Dim::three}) {
    const BondSection cf = verif::closed_form_section(d, lambda * R);
    const double us_break = tau_c / ks_bar;  // |Fs|/A = ks_bar |Us|
    {
      Simulation s = bonded_pair(d, strength());
      const double w = us_break / (2 * R) / drive_div;
      // rotation about y in 3-D (shear along z), about z in 2-D (along y)
      const Vec3 axis = d == Dim::two ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
      set_drive(s, {{}, axis * w, axis * w});
      BreakRecord b = drive_until_break(s, 2 * steps_to_break);
      ASSERT_TRUE(b.broke);
      EXPECT_EQ(b.mode, BondStatus::broken_shear);
      EXPECT_EQ(norm(b.at.ms), 0.0);
      EXPECT_EQ(b.at.fn, 0.0);
      expect_threshold(dim_tag(d) + "shear (co-rotation): |Fs| / (tau_c A)", norm(b.before.fs), norm(b.at.fs),
                       tau_c * cf.A, ks_bar * cf.A * 2 * w * R);
    }
    {
      Simulation s = bonded_pair(d, strength());
      const double v = us_break / drive_div;
      set_drive(s, {{0, v, 0}, {}, {}});
      BreakRecord b = drive_until_break(s, 2 * steps_to_break);
      ASSERT_TRUE(b.broke);
      EXPECT_EQ(b.mode, BondStatus::broken_shear);
      expect_threshold(dim_tag(d) + "shear (translation): |Fs| / (tau_c A)", norm(b.before.fs), norm(b.at.fs),
                       tau_c * cf.A, ks_bar * cf.A * v);
    }
  }
}

// Case 6e. Compression never breaks in tension: with Fn > 0 the tensile
// stress -Fn/A is negative. Driven to 50 times the tensile breaking load in
// compression (and, with the strain criterion, to -50 eps_t) the bond holds.
TEST(BondStrength, CompressionNeverBreaks) {
  verif::SerialThreads serial;
  for (Dim d : {Dim::two, Dim::three}) {
    for (BreakCriterion crit : {BreakCriterion::strength, BreakCriterion::strain}) {
      const BondLimits lim = crit == BreakCriterion::strength ? strength()
                                                              : BondLimits{BreakCriterion::strain, 1e-3, 1e-3};
      Simulation s = bonded_pair(d, lim);
      const double squeeze = crit == BreakCriterion::strength ? 50 * sigma_c / kn_bar : 50 * 1e-3 * 2 * R;
      const double v = squeeze / steps_to_break;
      set_drive(s, {{-v, 0, 0}, {}, {}});
      s.run(steps_to_break);
      EXPECT_EQ(s.bonds.status[0], BondStatus::intact);
      EXPECT_TRUE(s.bonds.breaks.empty());
      EXPECT_GT(s.bonds.state[0].fn, 0.0);  // compression is positive
    }
  }
}

// Case 6f. Eq. 7 combines axial force and bending with Fn > 0 in
// compression: sigma = -Fn/A + |Ms| R/I. Pre-loaded to Fn = +/- sigma_c A/2
// (compression / tension), bending breaks the bond at
// |Ms| = (sigma_c + Fn/A) I/R: 1.5 resp. 0.5 sigma_c I/R. Likewise a shear
// pre-load |Fs| = tau_c A/2 leaves tau_c J/(2 R) for the twist (3-D).
TEST(BondStrength, CombinedAxialAndBending) {
  verif::SerialThreads serial;
  for (Dim d : {Dim::two, Dim::three}) {
    const BondSection cf = verif::closed_form_section(d, lambda * R);
    for (double pre : {+0.5, -0.5}) {  // Fn/(sigma_c A); + compression
      Simulation s = bonded_pair(d, strength());
      const double stretch = -pre * sigma_c / kn_bar;  // d - L0
      const int n_pre = 100;
      set_drive(s, {{stretch / n_pre, 0, 0}, {}, {}});
      s.run(n_pre);
      set_drive(s, {{}, {}, {}});
      ASSERT_EQ(s.bonds.status[0], BondStatus::intact);
      ASSERT_NEAR(s.bonds.state[0].fn, pre * sigma_c * cf.A, 1e-9 * sigma_c * cf.A);
      const double m_break = (1 + pre) * sigma_c * cf.I / cf.R;
      const double w = 0.5 * m_break / (kn_bar * cf.I) / drive_div;
      set_drive(s, {{}, {0, 0, -w}, {0, 0, w}});
      BreakRecord b = drive_until_break(s, 2 * steps_to_break);
      ASSERT_TRUE(b.broke);
      EXPECT_EQ(b.mode, BondStatus::broken_tension);
      expect_threshold(dim_tag(d) + (pre > 0 ? "compressed" : "stretched") + " bending: |Ms| / ((1+Fn/sA) sI/R)",
                       norm(b.before.ms), norm(b.at.ms), m_break, kn_bar * cf.I * 2 * w);
    }
  }
}

TEST(BondStrength, CombinedShearAndTwist) {
  verif::SerialThreads serial;
  const BondSection cf = verif::closed_form_section(Dim::three, lambda * R);
  Simulation s = bonded_pair(Dim::three, strength());
  const double us_pre = 0.5 * tau_c / ks_bar;
  const int n_pre = 100;
  const double w0 = us_pre / (2 * R) / n_pre;
  set_drive(s, {{}, {0, w0, 0}, {0, w0, 0}});
  s.run(n_pre);
  set_drive(s, {{}, {}, {}});
  ASSERT_EQ(s.bonds.status[0], BondStatus::intact);
  ASSERT_NEAR(norm(s.bonds.state[0].fs), 0.5 * tau_c * cf.A, 1e-9 * tau_c * cf.A);
  const double m_break = 0.5 * tau_c * cf.J / cf.R;
  const double w = 0.5 * m_break / (ks_bar * cf.J) / drive_div;
  set_drive(s, {{}, {-w, 0, 0}, {w, 0, 0}});
  BreakRecord b = drive_until_break(s, 2 * steps_to_break);
  ASSERT_TRUE(b.broke);
  EXPECT_EQ(b.mode, BondStatus::broken_shear);
  expect_threshold("3-D sheared twist: |Mn| / ((tau_c - |Fs|/A) J/R)", std::abs(b.before.mn), std::abs(b.at.mn),
                   m_break, ks_bar * cf.J * 2 * w);
}

// When both modes exceed their limits in one step, the mode with the larger
// ratio to its limit is recorded (parallel_bond.hpp). One step that
// stretches to 2 eps_t and shears to 3 eps_s records shear, and vice versa.
TEST(BondStrength, ModeOfSimultaneousFailureIsTheLargerRatio) {
  verif::SerialThreads serial;
  const double eps = 1e-3, L0 = 2 * R;
  for (bool shear_larger : {true, false}) {
    Simulation s = bonded_pair(Dim::two, {BreakCriterion::strain, eps, eps});
    const double rt = shear_larger ? 2.0 : 3.0, rs = shear_larger ? 3.0 : 2.0;
    s.particles.x[1] = {L0 * (1 + rt * eps), 0, 0};
    const double w = rs * eps * L0 / (2 * R * s.integrator.dt);
    set_drive(s, {{}, {0, 0, w}, {0, 0, w}});
    s.step();
    EXPECT_EQ(s.bonds.status[0], shear_larger ? BondStatus::broken_shear : BondStatus::broken_tension);
  }
}

// ---------------------------------------------------------------------------
// Case 7. Strain thresholds (the paper's example, eps_t = eps_s = 1e-3):
// tension (d - L0)/L0 >= eps_t, shear |Us|/L0 >= eps_s. One step from a set
// state: a stretch of eps_t (1 -/+ 1e-6) holds / breaks in tension; a
// co-rotation that shears by eps_s L0 (1 -/+ 1e-6) in one step holds /
// breaks in shear. The margin 1e-6 is far above the round-off of the strain
// (1e-16/1e-3 = 1e-13 relative). The stresses are irrelevant here: the
// strengths are left at 0 (they would break the bond at once under the
// strength criterion).
// ---------------------------------------------------------------------------
TEST(BondStrain, TensionJustUnderHoldsJustOverBreaks) {
  verif::SerialThreads serial;
  const double eps_t = 1e-3, L0 = 2 * R;
  for (Dim d : {Dim::two, Dim::three}) {
    for (double f : {1 - 1e-6, 1 + 1e-6}) {
      Simulation s = bonded_pair(d, {BreakCriterion::strain, eps_t, 1e-3});
      s.particles.x[1] = {L0 * (1 + f * eps_t), 0, 0};
      s.step();
      const bool breaks = f > 1;
      EXPECT_EQ(s.bonds.status[0], breaks ? BondStatus::broken_tension : BondStatus::intact)
          << dim_tag(d) << "strain " << f << " eps_t";
      report_value(dim_tag(d) + "tension strain " + (breaks ? "1+1e-6" : "1-1e-6") + " eps_t: broken",
                   s.bonds.status[0] == BondStatus::broken_tension ? 1.0 : 0.0, breaks ? 1.0 : 0.0);
    }
  }
}

TEST(BondStrain, ShearJustUnderHoldsJustOverBreaks) {
  verif::SerialThreads serial;
  const double eps_s = 1e-3, L0 = 2 * R;
  for (Dim d : {Dim::two, Dim::three}) {
    for (double f : {1 - 1e-6, 1 + 1e-6}) {
      Simulation s = bonded_pair(d, {BreakCriterion::strain, 1e-3, eps_s});
      const Vec3 axis = d == Dim::two ? Vec3{0, 0, 1} : Vec3{0, 0.6, 0.8};
      const double w = f * eps_s * L0 / (2 * R * s.integrator.dt);
      set_drive(s, {{}, axis * w, axis * w});
      s.step();
      const bool breaks = f > 1;
      EXPECT_EQ(s.bonds.status[0], breaks ? BondStatus::broken_shear : BondStatus::intact)
          << dim_tag(d) << "strain " << f << " eps_s";
      EXPECT_NEAR(norm(s.bonds.state[0].us) / L0, f * eps_s, 1e-15);
      report_value(dim_tag(d) + "shear strain " + (breaks ? "1+1e-6" : "1-1e-6") + " eps_s: broken",
                   s.bonds.status[0] == BondStatus::broken_shear ? 1.0 : 0.0, breaks ? 1.0 : 0.0);
    }
  }
}

// Driven slowly (2000 steps to the threshold) the bond breaks in the first
// step where the strain reaches eps: the strain at the break overshoots by
// at most one increment.
TEST(BondStrain, SlowPullBreaksAtEpsT) {
  verif::SerialThreads serial;
  const double eps_t = 1e-3, L0 = 2 * R;
  for (Dim d : {Dim::two, Dim::three}) {
    Simulation s = bonded_pair(d, {BreakCriterion::strain, eps_t, 1e-3});
    const double v = eps_t * L0 / drive_div;
    set_drive(s, {{v, 0, 0}, {}, {}});
    double strain_before = 0;
    while (s.bonds.status[0] == BondStatus::intact && s.step_count < 2 * steps_to_break) {
      strain_before = (s.particles.x[1].x - s.particles.x[0].x - L0) / L0;
      s.step();
    }
    ASSERT_EQ(s.bonds.status[0], BondStatus::broken_tension);
    const double strain_at = (s.particles.x[1].x - s.particles.x[0].x - L0) / L0;
    expect_threshold(dim_tag(d) + "strain at break / eps_t", strain_before, strain_at, eps_t, v / L0);
  }
}
