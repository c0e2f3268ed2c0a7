// The microseismic event catalogue (observe/events.hpp) against closed-form
// numbers: the moment tensor of one bond breaking in tension and in shear,
// the decomposition of known tensors, the b-value estimator on a synthetic
// Gutenberg-Richter catalogue.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/rng.hpp"
#include "observe/events.hpp"

using namespace hfdem;

namespace {

BondSection disc_section(double R) {
  BondSection s;
  s.R = R;
  s.A = 2 * R;
  s.I = 2 * R * R * R / 3;
  return s;
}

// A chain N1 - A - B - N2 of unit discs along the unit vector n, spacing L =
// 1, bonded; N1 and N2 fixed (the neighbours held) and pulled apart at speed
// v until A-B (the weak bond) breaks in tension, then held still while A and
// B settle. Returns the catalogue and, in F and Lb, the tensile force and
// length of A-B in its last intact state (the step before the break).
struct ChainResult {
  EventCatalogue cat;
  double F = 0, L = 0;
  double dF = 0;  // the last step's increment of F
  Vec3 n;
  int breaks = 0;
};

ChainResult tension_chain(double angle_deg) {
  ChainResult r;
  const double a = angle_deg * std::numbers::pi / 180;
  r.n = {std::cos(a), std::sin(a), 0};
  Simulation s;
  s.particles.dim = Dim::two;
  for (int k = 0; k < 4; ++k) s.particles.add(k, r.n * (static_cast<double>(k) - 1.5), 0.5, 1.0, 1.0, 0.5);
  const BondSection sec = disc_section(0.5);
  BondLimits strong{BreakCriterion::strength, 1e300, 1e300}, weak{BreakCriterion::strength, 2e-3, 1e300};
  s.bonds.add(0, 1, 1.0, 0.4, 1.0, sec, strong);
  s.bonds.add(1, 2, 1.0, 0.4, 1.0, sec, weak);
  s.bonds.add(2, 3, 1.0, 0.4, 1.0, sec, strong);
  for (std::size_t k : {0u, 3u}) s.particles.fixed[k] = fix_all;
  const double v = 1e-4;
  s.particles.v[0] = r.n * -v;
  s.particles.v[3] = r.n * v;
  s.integrator.damping = 0.7;
  s.neighbors = NeighborSearch(0.3);
  s.initialise();
  s.integrator.dt = 0.2 * s.critical_timestep().dt_crit;
  r.cat.configure(EventConfig{}, s);
  double F_prev = 0, L_prev = 0, F_prev2 = 0;
  for (int it = 0; it < 200000 && s.bonds.breaks.empty(); ++it) {
    F_prev2 = F_prev;
    F_prev = -s.bonds.state[1].fn;  // tension > 0
    L_prev = norm(s.particles.x[2] - s.particles.x[1]);
    s.step();
    r.cat.after_step(s);
  }
  r.F = F_prev;
  r.L = L_prev;
  r.dF = F_prev - F_prev2;
  s.particles.v[0] = s.particles.v[3] = {};
  for (int it = 0; it < 4000; ++it) {
    s.step();
    r.cat.after_step(s);
  }
  r.cat.finish(s);
  r.breaks = static_cast<int>(s.bonds.breaks.size());
  return r;
}

}  // namespace

// One bond breaking in tension: M = F L n (x) n, F and L of the last intact
// state. The catalogue takes the force at the break (the trial state that
// exceeded the strength), F + about one step's increment dF (0.27 % of F
// here, measured in the run), and the branch vector at the event's close,
// longer than L by the recoil of A and B: each moves back by its outer
// bond's stretch F / (kn A) = 2e-3 L, a damped swing at most doubling it:
// (l - L) / L <= 2 x 2 x 2e-3 = 0.8 %. Bound asserted on every component:
// (dF / F + 0.8 %) of F L, itself checked to be inside the 5 %
// (measured: M_nn / F L = 1.0079 against a bound of 1.07 %).
TEST(Events, TensileBondBreakGivesFLnn) {
  for (double angle : {0.0, 30.0, 105.0}) {
    ChainResult r = tension_chain(angle);
    ASSERT_EQ(r.breaks, 1);
    ASSERT_EQ(r.cat.events().size(), 1u);
    const SeismicEvent& e = r.cat.events()[0];
    ASSERT_GT(r.F, 0);
    const double FL = r.F * r.L;
    const double bound = r.dF / r.F + 0.008;
    ASSERT_LT(bound, 0.05);
    const double nv[3] = {r.n.x, r.n.y, r.n.z};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(e.moment[i][j], FL * nv[i] * nv[j], bound * FL) << "angle " << angle << " M" << i << j;
    EXPECT_EQ(e.breaks, 1);
    std::printf("angle %g: bound %.4f, F L = %.6g, M_nn / (F L) = %.6f, m0 = %.6g, iso %.4f dc %.4f\n", angle, bound, FL,
                (e.moment[0][0] * nv[0] * nv[0] + 2 * e.moment[0][1] * nv[0] * nv[1] + e.moment[1][1] * nv[1] * nv[1]) / FL,
                e.parts.m0, e.parts.iso, e.parts.dc);
    EXPECT_NEAR(e.parts.m0, FL / std::sqrt(2.0), bound * FL);
    // 2-D: F L n(x)n is half isotropic, half double couple (in the plane).
    EXPECT_NEAR(e.parts.iso, 0.5, 0.01);
    EXPECT_EQ(e.parts.mode, "tensile");
    EXPECT_NEAR(e.magnitude, 2.0 / 3.0 * std::log10(e.parts.m0), 1e-12);  // no reference scales
    // The bond's strain energy at the break, F_b^2 / (2 kn A) with kn A = 1
    // and F <= F_b <= F + 1.5 dF (the breaking step's increment: measured
    // 1.05 dF, the pair still accelerating; no shear or bending in a
    // straight chain), and YADE's Me of it.
    EXPECT_GE(e.energy, r.F * r.F / 2 * (1 - 1e-9));
    EXPECT_LE(e.energy, (r.F + 1.5 * r.dF) * (r.F + 1.5 * r.dF) / 2);
    EXPECT_NEAR(e.energy_magnitude, 2.0 / 3.0 * std::log10(e.energy) - 3.2, 1e-12);
  }
}

// One bond breaking in pure shear: A held, B moved across the bond (no
// rotation, so no bending moment; the tension from the lengthening
// sqrt(L^2 + u^2) is O(u^2/L) of kn, u ~ 1e-2: below 1e-3 of the shear force)
// gives sym(-Fs t (x) L n): a double couple of moment Fs L / 2.
TEST(Events, ShearBondBreakGivesADoubleCouple) {
  Simulation s;
  s.particles.dim = Dim::two;
  const Vec3 n{std::cos(0.4), std::sin(0.4), 0}, t{-std::sin(0.4), std::cos(0.4), 0};
  s.particles.add(0, {}, 0.5, 1.0, 1.0, 0.5);
  s.particles.add(1, n, 0.5, 1.0, 1.0, 0.5);
  s.bonds.add(0, 1, 1.0, 0.4, 1.0, disc_section(0.5), BondLimits{BreakCriterion::strength, 1e300, 2e-3});
  s.particles.fixed[0] = s.particles.fixed[1] = fix_all;
  s.particles.v[1] = t * 1e-4;
  s.neighbors = NeighborSearch(0.3);
  s.initialise();
  s.integrator.dt = 0.2 * s.critical_timestep().dt_crit;
  EventCatalogue cat;
  cat.configure(EventConfig{}, s);
  double Fs = 0, L = 0;
  for (int it = 0; it < 400000 && s.bonds.breaks.empty(); ++it) {
    Fs = norm(s.bonds.state[0].fs);
    L = norm(s.particles.x[1] - s.particles.x[0]);
    s.step();
    cat.after_step(s);
  }
  ASSERT_EQ(s.bonds.breaks.size(), 1u);
  EXPECT_EQ(s.bonds.breaks[0].mode, BondStatus::broken_shear);
  s.particles.v[1] = {};
  for (int it = 0; it < 200; ++it) {
    s.step();
    cat.after_step(s);
  }
  cat.finish(s);
  ASSERT_EQ(cat.events().size(), 1u);
  const SeismicEvent& e = cat.events()[0];
  std::printf("shear: Fs L = %.6g, m0 / (Fs L / 2) = %.6f, iso %.2e dc %.6f\n", Fs * L, e.parts.m0 / (Fs * L / 2),
              e.parts.iso, e.parts.dc);
  EXPECT_LT(std::abs(e.parts.iso), 0.01);
  EXPECT_GT(e.parts.dc, 0.99);
  EXPECT_EQ(e.parts.mode, "shear");
  EXPECT_NEAR(e.parts.m0, Fs * L / 2, 0.01 * Fs * L);
}

// The decomposition of textbook tensors (Vavrycuk 2001) in 3-D: explosion,
// double couple, CLVD, a tensile crack n(x)n (iso 1/3, CLVD 2/3).
TEST(Events, DecompositionOfKnownTensors) {
  Tensor3 ex{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  auto d = decompose_moment(ex, Dim::three);
  EXPECT_NEAR(d.iso, 1, 1e-12);
  EXPECT_NEAR(d.m0, std::sqrt(1.5), 1e-12);
  Tensor3 dc{{{0, 2, 0}, {2, 0, 0}, {0, 0, 0}}};
  d = decompose_moment(dc, Dim::three);
  EXPECT_NEAR(d.dc, 1, 1e-12);
  EXPECT_NEAR(d.m0, 2, 1e-12);
  EXPECT_EQ(d.mode, "shear");
  Tensor3 clvd{{{2, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
  d = decompose_moment(clvd, Dim::three);
  EXPECT_NEAR(d.clvd, 1, 1e-12);  // eps = -e_min/|e_max| = 1/2, C_CLVD = 2 eps
  EXPECT_NEAR(d.dc, 0, 1e-12);
  Tensor3 crack{{{1, 0, 0}, {0, 0, 0}, {0, 0, 0}}};
  d = decompose_moment(crack, Dim::three);
  EXPECT_NEAR(d.iso, 1.0 / 3, 1e-12);
  EXPECT_NEAR(d.clvd, 2.0 / 3, 1e-12);
  EXPECT_NEAR(d.dc, 0, 1e-12);
  EXPECT_EQ(d.mode, "tensile");
}

// A synthetic Gutenberg-Richter catalogue: 1e4 magnitudes M = -log10(U) / b
// (b = 1, continuous, M >= 0), seeded. The bins of 0.1 from Mc = 0.1 (bin 0
// is half-filled: M >= 0 covers half of it) hold ~8,900 events; the
// estimator's standard error is b / sqrt(N) = 0.011 (Aki 1965), Utsu's
// correction leaves a bias of (b ln10 dM)^2 / 12 ~ 0.5 % of b: 3 sigma + bias
// = 0.04, asserted (tighter than the 0.05).
TEST(Events, BValueRecoversGutenbergRichter) {
  Rng rng(20021);
  std::vector<double> m;
  for (int k = 0; k < 10000; ++k) m.push_back(-std::log10(1 - rng.uniform()));
  const GutenbergRichter g = b_value(m, 0.1);
  EXPECT_NEAR(g.mc, 0.1, 1e-12);
  EXPECT_NEAR(g.b, 1.0, 0.04);
  EXPECT_GT(g.count, 8000u);
  // b = 1.5 too: sigma = 0.016, bias 1 % (0.015): 3 sigma + bias = 0.065.
  std::vector<double> m2;
  for (int k = 0; k < 10000; ++k) m2.push_back(-std::log10(1 - rng.uniform()) / 1.5);
  EXPECT_NEAR(b_value(m2, 0.1).b, 1.5, 0.065);
  std::printf("b = %.4f (Mc %.2f, %zu events), b(1.5) = %.4f\n", g.b, g.mc, g.count, b_value(m2, 0.1).b);
}
