// Unit tests of the engine's pieces against closed-form numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contact/micro_params.hpp"
#include "genesis/genesis.hpp"
#include "io/checkpoint.hpp"
#include "sim/setup.hpp"

using namespace hfdem;

namespace {
Simulation two_spheres(double v_rel) {
  Simulation s;
  s.particles.dim = Dim::three;
  s.particles.add(0, {0, 0, 0}, 0.5, 1.0, 1.0, 0.0);
  s.particles.add(1, {1.2, 0, 0}, 0.5, 1.0, 1.0, 0.0);
  s.particles.v[0] = {0.5 * v_rel, 0, 0};
  s.particles.v[1] = {-0.5 * v_rel, 0, 0};
  s.integrator.damping = 0;
  s.neighbors = NeighborSearch(0.5);
  s.initialise();
  return s;
}
}  // namespace

TEST(Inertia, DiscAndSphere) {
  EXPECT_DOUBLE_EQ(particle_inertia(Dim::two, 2.0, 3.0), 0.5 * 3 * 4);
  EXPECT_DOUBLE_EQ(particle_inertia(Dim::three, 2.0, 3.0), 0.4 * 3 * 4);
  EXPECT_NEAR(particle_mass(Dim::three, 0.5, 1.0), std::numbers::pi / 6, 1e-15);
}

TEST(TwoSphereImpact, DurationOverlapRestitution) {
  // VERIFICATION 1: t_c = pi sqrt(m_eff/k_n), delta_max = v sqrt(m_eff/k_n),
  // restitution 1. dt = t_c/200 puts the Verlet phase error far below the
  // 0.5 % tolerance ((omega dt)^2/24 ~ 1e-5 relative).
  const double v = 0.01;
  Simulation s = two_spheres(v);
  const double kn = contact_normal_stiffness(Dim::three, 0.5, 0.5, 1.0, 1.0);
  const double m = s.particles.mass[0], meff = 0.5 * m;
  const double tc = std::numbers::pi * std::sqrt(meff / kn);
  s.integrator.dt = tc / 200;
  double t_start = -1, t_end = -1, max_ov = 0;
  for (int k = 0; k < 200000 && t_end < 0; ++k) {
    s.step();
    double ov = 1.0 - (s.particles.x[1].x - s.particles.x[0].x);
    if (ov > 0 && t_start < 0) t_start = s.time;
    if (ov <= 0 && t_start >= 0) t_end = s.time;
    max_ov = std::max(max_ov, ov);
  }
  ASSERT_GT(t_end, 0);
  EXPECT_NEAR((t_end - t_start) / tc, 1.0, 0.005 + s.integrator.dt / tc);  // step-resolved timing
  EXPECT_NEAR(max_ov / (v * std::sqrt(meff / kn)), 1.0, 0.005);
  double vrel_out = s.particles.v[1].x - s.particles.v[0].x;
  EXPECT_NEAR(vrel_out / v, 1.0, 0.005);
}

TEST(Newton3, BondedLatticeForcesSumToZero) {
  CaseConfig c;
  c.packing.nx = 8;
  c.packing.ny = 8;
  c.packing.radius_factor = {0.94, 1.06};
  c.material.modulus_factor = {0.94, 1.06};
  c.material.bond.gap_tolerance = 0.3;
  c.damping = 0;
  Simulation s;
  build_simulation(c, s);
  ASSERT_GT(s.bonds.size(), 100u);
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    s.particles.v[i] = {1e-3 * std::sin(3.0 * static_cast<double>(i)), 1e-3 * std::cos(5.0 * static_cast<double>(i)), 0};
  s.run(50);
  Vec3 F{}, M{};
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    F += s.particles.f[i];
    M += s.particles.m[i] + cross(s.particles.x[i], s.particles.f[i]);
  }
  EXPECT_LT(norm(F), 1e-15);
  EXPECT_LT(norm(M), 1e-13);
}

// The division-free quick test of check_failure must decide exactly as the
// ratios to the limits do (check_failure_ratios), for states far from, near
// and beyond the limits, both criteria, 2-D (J = 0) and 3-D sections, and
// the default "unbreakable" limits (1e300), zero and negative limits.
TEST(BondFailure, QuickTestDecidesAsTheRatios) {
  hfdem::Rng rng(4242);
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  auto vec = [&](double s) { return Vec3{s * u(-1, 1), s * u(-1, 1), s * u(-1, 1)}; };
  std::size_t near = 0, intact = 0, broken = 0;
  for (int it = 0; it < 200000; ++it) {
    const bool three = it % 2 == 0;
    const double R = u(0.1, 2.0) * (it % 7 == 0 ? 1e-3 : 1.0);
    BondSection s;
    s.R = R;
    s.A = three ? std::numbers::pi * R * R : 2 * R;
    s.I = three ? std::numbers::pi * R * R * R * R / 4 : 2 * R * R * R / 3;
    s.J = three ? 2 * s.I : 0;
    BondLimits lim;
    lim.criterion = it % 3 == 0 ? BreakCriterion::strain : BreakCriterion::strength;
    const int kind = it % 11;
    lim.tension = kind == 0 ? 1e300 : (kind == 1 ? 0.0 : (kind == 2 ? -1e-3 : u(1e-4, 1e-2)));
    lim.shear = kind == 3 ? 1e300 : u(1e-4, 1e-2);
    const double L0 = u(0.5, 2.5) * R;
    // Loads scaled so that a good share of the states sits near a limit;
    // some at exactly the limit (ratio 1 in the ratio form).
    const double load = lim.criterion == BreakCriterion::strength ? std::abs(lim.tension) + 1e-3 : 1e-3;
    const double sc = std::pow(10.0, u(-4, 1)) * load;
    BondState b;
    b.fn = sc * s.A * u(-1.2, 1.2) * (it % 13 == 0 ? 1e4 : 1.0);
    b.fs = vec(sc * s.A);
    b.mn = three ? sc * s.J / R * u(-1, 1) : 0.0;
    b.ms = vec(sc * s.I / R);
    if (!three) {
      b.fs.z = 0;
      b.ms.x = b.ms.y = 0;
    }
    b.us = vec(sc * L0);
    double dist = L0 * (1 + u(-1.5, 1.5) * sc);
    if (it % 17 == 0 && lim.criterion == BreakCriterion::strain && lim.tension > 0) dist = L0 + lim.tension * L0;
    const BondStatus quick = check_failure(b, s, lim, dist, L0);
    const BondStatus ref = check_failure_ratios(b, s, lim, dist, L0);
    ASSERT_EQ(quick, ref) << "iteration " << it;
    (ref == BondStatus::intact ? intact : broken)++;
    if (sc > 0.5 * load && sc < 2 * load) ++near;
  }
  EXPECT_GT(intact, 10000u);
  EXPECT_GT(broken, 10000u);
  EXPECT_GT(near, 10000u);
}

// random_dense returns its spheres sorted by cell (packing.hpp): the same
// spheres as a permutation, with touching neighbours close in memory (in
// random order the mean index distance of a pair would be ~n/3).
TEST(Packing, RandomDenseSortedByCell) {
  hfdem::Rng rng(11);
  auto s = random_dense(Dim::two, {}, {40, 40, 0}, 0.4, 0.6, 0.8, rng);
  ASSERT_GT(s.size(), 1000u);
  auto copy = s;
  sort_by_cell(copy, 1.2);
  EXPECT_EQ(copy.size(), s.size());
  for (std::size_t k = 0; k < s.size(); ++k) EXPECT_EQ(copy[k].x, s[k].x) << "already in cell order: unchanged";
  double sum = 0;
  std::size_t pairs = 0;
  for (std::size_t a = 0; a < s.size(); ++a)
    for (std::size_t b = a + 1; b < s.size(); ++b)
      if (norm(s[a].x - s[b].x) < s[a].r + s[b].r + 0.05) {
        sum += static_cast<double>(b - a);
        ++pairs;
      }
  ASSERT_GT(pairs, s.size());
  EXPECT_LT(sum / static_cast<double>(pairs), static_cast<double>(s.size()) / 20);
  // A reversed copy sorts back to the same spheres, in an order of cells.
  std::vector<hfdem::Sphere> rev(s.rbegin(), s.rend());
  sort_by_cell(rev, 1.2);
  std::vector<double> xa, xb;
  for (std::size_t k = 0; k < s.size(); ++k) {
    xa.push_back(s[k].x.x * 1e3 + s[k].x.y);
    xb.push_back(rev[k].x.x * 1e3 + rev[k].x.y);
  }
  std::sort(xa.begin(), xa.end());
  std::sort(xb.begin(), xb.end());
  EXPECT_EQ(xa, xb);
}

// ---------------------------------------------------------------------------
// The checkpoint keeps the contact and bond history, with the normal each
// pair's history vectors refer to (format version 2): a 3-D bonded random
// assembly, kicked so that contacts slide and bonds break, is encoded after
// 120 steps, decoded into a fresh build of the same case, and both run on
// for 200 steps: bit for bit the same (in 3-D the first step after a
// restore without the normals would carry the history by projection only,
// which changes the last bits at once).
// ---------------------------------------------------------------------------
TEST(Checkpoint, ThreeDContactAndBondHistoryRoundTripsBitForBit) {
  CaseConfig c;
  c.dim = Dim::three;
  c.seed = 5;
  c.packing.type = "random";
  c.packing.radius_factor = {0.8, 1.2};
  c.packing.size = {4, 4, 4};
  c.packing.solid_fraction = 0.55;
  c.material.friction = 0.5;
  c.material.bond.gap_tolerance = 0.1;
  c.material.bond.criterion = BreakCriterion::strain;
  c.material.bond.tension = 2e-3;
  c.material.bond.shear = 2e-3;
  c.damping = 0.0;
  Simulation a, b;
  build_simulation(c, a);
  build_simulation(c, b);
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    const double q = static_cast<double>(a.particles.id[i]);
    a.particles.v[i] = Vec3{std::sin(q), std::cos(1.3 * q), std::sin(0.7 * q + 1)} * 3e-3;
    a.particles.w[i] = Vec3{std::cos(q), std::sin(2.1 * q), std::cos(0.3 * q)} * 6e-3;
  }
  a.initialise();
  a.run(120);
  std::size_t turned = 0;
  for (std::size_t k = 0; k < a.contacts.size(); ++k) turned += a.contacts.fs[k] != Vec3{};
  ASSERT_GT(turned, 5u) << "no contact history to carry";
  ASSERT_GT(a.bonds.breaks.size(), 0u);
  const CaseIdentity id{"memory", 1};
  RunProgress pa;
  const RunWriter::State out{};
  const std::string bytes = encode_checkpoint(id, a, nullptr, pa, out, nullptr);
  CheckpointState ck = decode_checkpoint(bytes, "memory");
  RunProgress pb;
  apply_checkpoint(std::move(ck), b, nullptr, pb, nullptr);
  ASSERT_EQ(b.contacts.normal.size(), a.contacts.normal.size());
  EXPECT_TRUE(b.contacts.normal == a.contacts.normal);
  EXPECT_TRUE(b.contacts.fs == a.contacts.fs);
  ASSERT_EQ(b.bonds.state.size(), a.bonds.state.size());
  for (std::size_t k = 0; k < a.bonds.state.size(); ++k) {
    EXPECT_TRUE(a.bonds.state[k].n == b.bonds.state[k].n && a.bonds.state[k].fs == b.bonds.state[k].fs &&
                a.bonds.state[k].ms == b.bonds.state[k].ms)
        << "bond " << k;
  }
  a.run(200);
  b.run(200);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    ASSERT_TRUE(a.particles.x[i] == b.particles.x[i] && a.particles.w[i] == b.particles.w[i]) << "particle " << i;
  }
  EXPECT_EQ(a.bonds.breaks.size(), b.bonds.breaks.size());
}
