// Invariance tests of the DEM engine (docs/verification.md): conservation of
// linear and angular momentum, independence of the memory order of the
// particles, and bitwise determinism (run to run and across thread counts).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "sim/setup.hpp"
#include "verification_util.hpp"

using namespace hfdem;
using hfdem::verif::report_value;

namespace {

// A bonded random assembly: a dense random packing (radii 0.8-1.2 R,
// moduli perturbed 0.94-1.06) is first relaxed without bonds under damping
// inside servo walls (random_dense leaves overlaps of up to ~0.3 R at these
// densities; see Packing.RandomDenseMeetsItsOverlapTarget), then bonded
// through the gap tolerance (0.1 R; ~3 bonds per particle in 2-D, ~4.5 in
// 3-D), so that the run starts near equilibrium.
Simulation relaxed_bonded_assembly(Dim dim, double damping, BondLimits lim) {
  CaseConfig c;
  c.dim = dim;
  c.seed = 17;
  c.packing.type = "random";
  c.packing.radius = 0.5;
  c.packing.radius_factor = {0.8, 1.2};
  c.packing.size = dim == Dim::two ? Vec3{12, 12, 0} : Vec3{5, 5, 5};
  c.packing.solid_fraction = dim == Dim::two ? 0.8 : 0.55;
  c.material.modulus_factor = {0.94, 1.06};
  c.material.friction = 0.5;
  c.material.stiffness_ratio = 2.0;
  c.material.bond.enabled = false;
  c.damping = 0.7;
  // Servo walls at a small stress (1e-5 E) bring the packing to rest at
  // contact (overlaps ~1e-4 R after 2000 steps); then they are removed.
  const int nd = dim == Dim::two ? 2 : 3;
  for (int ax = 0; ax < nd; ++ax)
    for (int side : {-1, 1}) c.walls.push_back(WallConfig{ax, side, WallMode::servo, 0, 1e-5, 0});
  Simulation s;
  build_simulation(c, s);
  s.run(2000);
  s.walls.wall.clear();
  auto& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.v[i] = p.w[i] = p.a[i] = p.alpha[i] = {};
    p.x0[i] = p.x[i];
  }
  BondConfig bc = c.material.bond;
  bc.enabled = true;
  bc.gap_tolerance = 0.1;
  bc.stiffness_ratio = 2.0;
  bc.criterion = lim.criterion;
  bc.tension = lim.tension;
  bc.shear = lim.shear;
  bc.limit_factor = {0.5, 1.5};
  Rng rng(99);
  form_bonds(s, bc, c.material.modulus, rng);
  s.contacts = Contacts{};
  s.initialise();
  s.integrator.damping = damping;
  s.integrator.dt = 0.8 * s.critical_timestep().dt_crit;
  s.time = 0;
  s.step_count = 0;
  return s;
}

const BondLimits unbreakable{BreakCriterion::strength, 1e300, 1e300};

// The whole set-up pipeline from a case configuration: random packing,
// perturbed radii, moduli and strain limits, bonds, walls (one servo),
// gravity, damping; the runs get a strong random kick (speeds ~1e-2 c in
// the small random case, ~1e-3 c in the large lattices), so that bonds
// break and contacts open and close: bitwise determinism must hold for any
// run, however chaotic.
CaseConfig random_case(Dim dim) {
  CaseConfig c;
  c.dim = dim;
  c.seed = 23;
  c.packing.type = "random";
  c.packing.radius_factor = {0.8, 1.2};
  c.packing.size = dim == Dim::two ? Vec3{12, 12, 0} : Vec3{5, 5, 5};
  c.packing.solid_fraction = dim == Dim::two ? 0.8 : 0.55;
  c.material.modulus_factor = {0.94, 1.06};
  c.material.bond.gap_tolerance = 0.1;
  c.material.bond.criterion = BreakCriterion::strain;
  c.material.bond.tension = 2e-3;
  c.material.bond.shear = 2e-3;
  c.material.bond.limit_factor = {0.5, 1.5};
  c.damping = 0.7;
  c.gravity = {0, -1e-4, 0};
  c.walls = {WallConfig{1, -1, WallMode::fixed, 0, 0, 0}, WallConfig{0, -1, WallMode::fixed, 0, 0, 0},
             WallConfig{0, +1, WallMode::servo, 0, 1e-4, 0}};
  return c;
}

void kick(Simulation& s, std::uint64_t seed, double v) {
  // Velocities by particle id, so that any memory order gets the same ones.
  auto& p = s.particles;
  const bool two = p.dim == Dim::two;
  for (std::size_t i = 0; i < p.size(); ++i) {
    Rng r(seed + static_cast<std::uint64_t>(p.id[i]) * 7919u);
    p.v[i] = {v * r.normal(), v * r.normal(), two ? 0.0 : v * r.normal()};
    const double w = v / p.radius[i];
    p.w[i] = {two ? 0.0 : w * r.normal(), two ? 0.0 : w * r.normal(), w * r.normal()};
  }
}

Vec3 linear_momentum(const Particles& p) {
  Vec3 P{};
  for (std::size_t i = 0; i < p.size(); ++i) P += p.v[i] * p.mass[i];
  return P;
}
Vec3 angular_momentum(const Particles& p) {
  Vec3 L{};
  for (std::size_t i = 0; i < p.size(); ++i) L += cross(p.x[i], p.v[i] * p.mass[i]) + p.w[i] * p.inertia[i];
  return L;
}

// A copy of a simulation's set-up with the particles (and bonds) stored in
// another memory order; ids, properties and bonds are the same.
Simulation reordered(const Simulation& a, const std::vector<std::size_t>& order) {
  Simulation b;
  const Particles& p = a.particles;
  Particles& q = b.particles;
  q.dim = p.dim;
  std::vector<std::uint32_t> new_index(p.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    new_index[i] = static_cast<std::uint32_t>(k);
    q.id.push_back(p.id[i]);
    q.x.push_back(p.x[i]); q.v.push_back(p.v[i]); q.a.push_back(p.a[i]);
    q.w.push_back(p.w[i]); q.alpha.push_back(p.alpha[i]);
    q.f.push_back(p.f[i]); q.m.push_back(p.m[i]); q.f_ext.push_back(p.f_ext[i]);
    q.x0.push_back(p.x0[i]);
    q.radius.push_back(p.radius[i]); q.mass.push_back(p.mass[i]); q.inertia.push_back(p.inertia[i]);
    q.modulus.push_back(p.modulus[i]); q.friction.push_back(p.friction[i]); q.fixed.push_back(p.fixed[i]);
  }
  // Bonds in reverse order, each with i < j in the new indices.
  for (std::size_t kk = a.bonds.size(); kk-- > 0;) {
    std::uint32_t i = new_index[a.bonds.i[kk]], j = new_index[a.bonds.j[kk]];
    if (i > j) std::swap(i, j);
    b.bonds.add(i, j, a.bonds.kn[kk], a.bonds.ks[kk], a.bonds.L0[kk], a.bonds.section[kk], a.bonds.limits[kk]);
  }
  b.walls = a.walls;
  b.contact_params = a.contact_params;
  b.integrator = a.integrator;
  b.neighbors = NeighborSearch(a.neighbors.skin());
  b.initialise();
  return b;
}

}  // namespace

// ---------------------------------------------------------------------------
// Momentum. Every interaction applies F to j and -F to i, with moments
// c_j x F + M and c_i x (-F) - M about the centres; the two contact points
// coincide (x_i + c_i = x_j + c_j, pair_kinematics.hpp), so each force
// evaluation has zero resultant and zero torque about any point. Velocity
// Verlet then conserves both P = sum m v and L = sum (x x m v + I w)
// exactly in exact arithmetic (the drift x += v_half dt leaves x x v_half
// unchanged). Without walls, gravity or damping the change is round-off:
// ~1e-16 per interaction per step relative to sum m|v|; 1e-12 after 2000
// steps of a few hundred particles leaves a factor ~100 of margin.
// ---------------------------------------------------------------------------
TEST(Invariance, MomentumConservedWithoutWalls) {
  verif::SerialThreads serial;
  for (Dim dim : {Dim::two, Dim::three}) {
    // Strain limits 1e-3 (0.5-1.5 x): a fraction of the bonds breaks, so
    // contacts, friction and bond failure all take part.
    Simulation s = relaxed_bonded_assembly(dim, 0.0, {BreakCriterion::strain, 1e-3, 1e-3});
    ASSERT_GT(s.bonds.size(), 100u);
    kick(s, 5, 5e-4);
    s.initialise();  // a(0) for the kicked state
    const Vec3 P0 = linear_momentum(s.particles), L0 = angular_momentum(s.particles);
    double pscale = 0, lscale = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      pscale += s.particles.mass[i] * norm(s.particles.v[i]);
      lscale += s.particles.mass[i] * norm(s.particles.x[i]) * norm(s.particles.v[i]) +
                s.particles.inertia[i] * norm(s.particles.w[i]);
    }
    s.run(2000);
    const std::string tag = dim == Dim::two ? "2-D " : "3-D ";
    // The kick must break bonds, or the test would not exercise failure
    // (a kick that stopped breaking bonds would weaken it without failing).
    // The run is deterministic, but a chaotic one: the count may move with
    // the last bit of a platform's arithmetic. Measured 46 of 273 (2-D) and
    // 65 of 346 (3-D), 17-19 %; asserted: between 5 % (a lower bound that
    // proves the kick breaks a fair share of the bonds, under a third of
    // today's) and 40 % (over twice today's: the kick is a perturbation of
    // the assembly, not a blast that shatters it).
    const double frac = report_value(tag + "fraction of bonds broken during the run (of " +
                                         std::to_string(s.bonds.size()) + ")",
                                     static_cast<double>(s.bonds.breaks.size()) / static_cast<double>(s.bonds.size()),
                                     0.05);
    EXPECT_GE(frac, 0.05);
    EXPECT_LE(frac, 0.40);
    const double dP = norm(linear_momentum(s.particles) - P0) / pscale;
    const double dL = norm(angular_momentum(s.particles) - L0) / lscale;
    EXPECT_LT(report_value(tag + "|dP| / sum m|v|", dP, 1e-12), 1e-12);
    EXPECT_LT(report_value(tag + "|dL| / sum (m|x||v| + I|w|)", dL, 1e-12), 1e-12);
  }
}

// ---------------------------------------------------------------------------
// Memory order. The same assembly stored in a shuffled order (ids equal,
// bonds listed in reverse and re-oriented) must follow the same trajectory.
// Every pair evaluation is exactly antisymmetric under i <-> j (the normal,
// relative velocity and shear increment change sign exactly, the contact
// points swap), and each particle sums its interactions sorted by the
// partner's id (neighbor.hpp, Incidence), not in memory order; walls,
// damping and the integration are per particle. So the runs must agree
// bitwise, which the test requires (and, as a weaker bound, 1e-12 R).
// Why it matters: summing in memory order instead (the engine before the
// sort) gave differences of 1e-13 R after 1000 undamped steps, but with
// local damping they grew by one to two orders of magnitude per 100 steps
// (measured): F_d = -alpha |F| sign(v) jumps by 2 alpha |F| where a
// velocity component changes sign, so at each turning point the two runs
// may switch on different steps with a probability ~ their velocity
// difference over the change per step, feeding back ~2 alpha times that
// difference: round-off differences grow exponentially (1e-8 R after 1000
// steps).
// ---------------------------------------------------------------------------
TEST(Invariance, ShuffledMemoryOrderGivesTheSameTrajectory) {
  verif::SerialThreads serial;
  for (Dim dim : {Dim::two, Dim::three}) {
    for (double damping : {0.0, 0.7}) {
      Simulation a = relaxed_bonded_assembly(dim, damping, unbreakable);
      kick(a, 9, 1e-4);
      a.initialise();  // a(0) for the kicked state (b's initialise computes its own)
      std::vector<std::size_t> order(a.particles.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      Rng rng(123);
      for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng.next() % k]);
      Simulation b = reordered(a, order);
      const int steps = 1000;
      a.run(steps);
      b.run(steps);
      double max_dx = 0, max_disp = 0, rmin = 1e300;
      bool bitwise = true;
      for (std::size_t k = 0; k < order.size(); ++k) {
        const std::size_t i = order[k];
        ASSERT_EQ(a.particles.id[i], b.particles.id[k]);
        max_dx = std::max(max_dx, norm(a.particles.x[i] - b.particles.x[k]));
        max_disp = std::max(max_disp, norm(a.particles.displacement(i)));
        rmin = std::min(rmin, a.particles.radius[i]);
        bitwise = bitwise && a.particles.x[i] == b.particles.x[k];
      }
      const std::string tag = std::string(dim == Dim::two ? "2-D" : "3-D") + " alpha=" +
                              std::to_string(damping).substr(0, 3) + " ";
      report_value(tag + "shuffled: max displacement / R", max_disp / rmin, 0);
      report_value(tag + "shuffled: bitwise equal (1 = yes)", bitwise ? 1 : 0, 0);
      EXPECT_LT(report_value(tag + "shuffled: max |x_A - x_B| / R", max_dx / rmin, 1e-12), 1e-12);
      EXPECT_TRUE(bitwise) << "gathered sums are ordered by partner id: the runs should agree bitwise";
      EXPECT_EQ(a.bonds.breaks.size(), b.bonds.breaks.size());
      EXPECT_EQ(a.bonds.intact(), b.bonds.intact());
    }
  }
}

// ---------------------------------------------------------------------------
// Memory order changed mid-run (issue 11, defect 2). Simulation::reorder
// stores the particles in a new order, as a sort for locality or a
// subdomain migration would, while contacts carry shear history (friction,
// some at their Coulomb limit) and bonds their state, and some bonds have
// broken. The contact history must follow the pairs by their ids: it is
// keyed by the ordered id pair (smaller first) and oriented from the
// smaller id to the larger, so a pair that the new order stores the other
// way round keeps it (with both vectors negated into the new orientation).
// Everything else of a step is per particle, or per pair and exactly
// antisymmetric, and gathered by partner id (see above), so the run after
// the reorder must be bitwise the run without it. The reorder comes 60
// steps after a kick of 5e-4 c (strain limits 1e-3): 6-47 bonds have broken
// by then, and in the undamped runs more break after it. Keyed by ids in memory
// order, as before the fix, every pair whose order flips loses its shear
// force, and the trajectories part at the first step.
// ---------------------------------------------------------------------------
TEST(Invariance, ReorderMidRunKeepsTheTrajectory) {
  verif::SerialThreads serial;
  for (Dim dim : {Dim::two, Dim::three}) {
    for (double damping : {0.0, 0.7}) {
      Simulation a = relaxed_bonded_assembly(dim, damping, {BreakCriterion::strain, 1e-3, 1e-3});
      kick(a, 5, 5e-4);
      a.initialise();
      Simulation b = a;
      a.run(60);
      b.run(60);
      std::vector<std::size_t> order(b.particles.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      Rng rng(321);
      for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng.next() % k]);
      std::vector<std::size_t> new_index(order.size());
      for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = k;
      std::size_t history = 0, flipped = 0;
      for (std::size_t k = 0; k < b.contacts.size(); ++k) {
        if (b.contacts.fs[k] == Vec3{}) continue;
        ++history;
        if (new_index[b.contacts.pairs.i[k]] > new_index[b.contacts.pairs.j[k]]) ++flipped;
      }
      const std::size_t broken_before = b.bonds.breaks.size();
      b.reorder(order);
      a.run(600);
      b.run(600);
      bool bitwise = true;
      double max_dx = 0;
      for (std::size_t k = 0; k < order.size(); ++k) {
        const std::size_t i = order[k];
        ASSERT_EQ(a.particles.id[i], b.particles.id[k]);
        bitwise = bitwise && a.particles.x[i] == b.particles.x[k] && a.particles.v[i] == b.particles.v[k] &&
                  a.particles.w[i] == b.particles.w[k];
        max_dx = std::max(max_dx, norm(a.particles.x[i] - b.particles.x[k]));
      }
      const std::string tag = std::string(dim == Dim::two ? "2-D" : "3-D") + " alpha=" +
                              std::to_string(damping).substr(0, 3) + " reorder mid-run: ";
      report_value(tag + "contacts with shear history at the reorder", static_cast<double>(history), 1);
      report_value(tag + "of them stored the other way round after", static_cast<double>(flipped), 1);
      report_value(tag + "bonds broken before / after the reorder", static_cast<double>(broken_before),
                   static_cast<double>(a.bonds.breaks.size()));
      report_value(tag + "max |x_A - x_B|", max_dx, 0);
      // The test means something only with history to carry, some of it
      // flipped, and bonds breaking on both sides of the reorder.
      EXPECT_GT(flipped, 10u);
      EXPECT_GT(broken_before, 0u);
      if (damping == 0) {
        EXPECT_GT(a.bonds.breaks.size(), broken_before);  // damped: all breaks come early
      }
      EXPECT_TRUE(bitwise) << "the trajectory after the reorder differs (max |dx| = " << max_dx << ")";
      EXPECT_EQ(a.bonds.breaks.size(), b.bonds.breaks.size());
      for (std::size_t k = 0; k < a.bonds.breaks.size() && k < b.bonds.breaks.size(); ++k) {
        EXPECT_EQ(a.bonds.breaks[k].bond, b.bonds.breaks[k].bond);
        EXPECT_EQ(a.bonds.breaks[k].step, b.bonds.breaks[k].step);
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Determinism. The same configuration run twice gives bit-identical
// positions, velocities and spins; so does a run on 1, 2 and 3 threads:
// every parallel loop writes per-index results and the gather sums each
// particle's interactions in a fixed order (no atomics, no reductions over
// floating point across threads). 3 threads split the loops unevenly. The
// engine runs loops of fewer than kParallelMin items on one thread, so the
// thread-count comparison uses assemblies larger than that (asserted: the
// test would otherwise compare serial runs with themselves).
// ---------------------------------------------------------------------------
namespace {
struct Snapshot {
  std::vector<Vec3> x, v, w;
  std::size_t breaks, particles, bonds, contacts;
  int threads_seen = 1;  // threads of a parallel region during the run
};
Snapshot run_case(const CaseConfig& c, int threads, int steps, double kick_speed) {
  int seen = 1;
#ifdef _OPENMP
  const int prev = omp_get_max_threads();
  omp_set_num_threads(threads);
#pragma omp parallel
  {
#pragma omp single
    seen = omp_get_num_threads();
  }
#else
  (void)threads;
#endif
  Simulation s;
  build_simulation(c, s);
  kick(s, 21, kick_speed);
  s.initialise();
  s.run(steps);
#ifdef _OPENMP
  omp_set_num_threads(prev);
#endif
  return {s.particles.x, s.particles.v, s.particles.w, s.bonds.breaks.size(), s.particles.size(), s.bonds.size(),
          s.contacts.size(), seen};
}
bool bit_equal(const Snapshot& a, const Snapshot& b) {
  auto eq = [](const std::vector<Vec3>& p, const std::vector<Vec3>& q) {
    return p.size() == q.size() && std::memcmp(p.data(), q.data(), p.size() * sizeof(Vec3)) == 0;
  };
  return eq(a.x, b.x) && eq(a.v, b.v) && eq(a.w, b.w) && a.breaks == b.breaks;
}
// A lattice block above the engine's parallel threshold, with the same
// physics as random_case (perturbed radii and moduli, strain bonds, walls
// with a servo, gravity, damping).
CaseConfig large_case(Dim dim) {
  CaseConfig c = random_case(dim);
  c.packing.type = dim == Dim::two ? "hex" : "fcc";
  c.packing.nx = dim == Dim::two ? 72 : 18;
  c.packing.ny = dim == Dim::two ? 72 : 18;
  c.packing.nz = dim == Dim::two ? 1 : 16;
  c.packing.radius_factor = {0.94, 1.06};
  c.material.bond.gap_tolerance = 2 * (1.06 - 0.94) / 0.94 + 1e-6;
  return c;
}
}  // namespace

TEST(Invariance, DeterministicRunToRun) {
  verif::SerialThreads serial;
  for (Dim dim : {Dim::two, Dim::three}) {
    const CaseConfig c = random_case(dim);
    Snapshot a = run_case(c, 1, 300, 1e-2);
    Snapshot b = run_case(c, 1, 300, 1e-2);
    const std::string tag = dim == Dim::two ? "2-D " : "3-D ";
    EXPECT_TRUE(bit_equal(a, b)) << tag << "run to run";
    // The kick must break bonds, or bitwise determinism would be shown only
    // for a run without failures. At 1e-2 c it breaks nearly all: measured
    // 264 of 279 (2-D) and 341 of 344 (3-D). Asserted: at least 85 % (today
    // 94.6 % / 99.1 %, less a margin for the count of a chaotic run moving
    // with a platform's last bit), and some bonds are still intact (the
    // run's end state is not trivially "all broken").
    const double frac = report_value(tag + "determinism (random packing): fraction of bonds broken (of " +
                                         std::to_string(a.bonds) + ")",
                                     static_cast<double>(a.breaks) / static_cast<double>(a.bonds), 0.85);
    EXPECT_GE(frac, 0.85);
    EXPECT_LT(a.breaks, a.bonds);
  }
}

// Without OpenMP (the asan preset) every run is serial and the comparison
// would be serial with serial: skipped, saying so. With it, each run
// checks that a parallel region of the engine's kind really gets the
// thread count asked for (a machine or runtime that gave one thread would
// make this a serial comparison again), and the loops have more items than
// kParallelMin (particles, bonds and contact pairs), so all of them split.
TEST(Invariance, DeterministicAcrossThreadCounts) {
#ifndef _OPENMP
  GTEST_SKIP() << "this build has no OpenMP (e.g. the asan preset): every loop runs on one thread, so there is no "
                  "thread count to compare";
#else
  for (Dim dim : {Dim::two, Dim::three}) {
    const CaseConfig c = large_case(dim);
    const int steps = 50;
    Snapshot a = run_case(c, 1, steps, 2e-3);
    ASSERT_GT(static_cast<std::ptrdiff_t>(a.particles), kParallelMin);
    ASSERT_GT(static_cast<std::ptrdiff_t>(a.bonds), kParallelMin);
    ASSERT_GT(static_cast<std::ptrdiff_t>(a.contacts), kParallelMin);
    const std::string tag = dim == Dim::two ? "2-D " : "3-D ";
    for (int threads : {2, 3}) {
      Snapshot t = run_case(c, threads, steps, 2e-3);
      EXPECT_EQ(t.threads_seen, threads) << "a parallel region got " << t.threads_seen << " threads instead of "
                                         << threads << ": the comparison would not be parallel";
      EXPECT_TRUE(bit_equal(a, t)) << tag << "1 thread vs " << threads;
    }
    report_value(tag + "thread counts: particles", static_cast<double>(a.particles), static_cast<double>(kParallelMin));
    report_value(tag + "thread counts: contact pairs", static_cast<double>(a.contacts), static_cast<double>(kParallelMin));
    // The kick must break bonds (the break record, filled from a parallel
    // loop, is part of what is compared). Measured 1029 of 15265 (6.7 %,
    // 2-D) and 930 of 28121 (3.3 %, 3-D) in 50 steps; asserted: between 1 %
    // and 20 % (a factor 3 or more either side of today's share: the kick
    // breaks bonds in numbers, and does not shatter the block).
    const double frac = report_value(tag + "thread counts: fraction of bonds broken (of " + std::to_string(a.bonds) + ")",
                                     static_cast<double>(a.breaks) / static_cast<double>(a.bonds), 0.01);
    EXPECT_GE(frac, 0.01);
    EXPECT_LE(frac, 0.2);
  }
#endif
}

// ---------------------------------------------------------------------------
// An unloaded bonded assembly built at rest must stay intact: with no load,
// no gravity and no motion there is nothing to break a bond (closed form:
// zero breaks). Set-up as the case files do (build_simulation, the
// uniaxial case's strengths 0.003 E, perturbations 0.94-1.06, default
// solid fractions 0.84 / 0.6, default gap tolerance), 500 damped steps.
// This caught an engine bug (fixed in aeb6e42): random_dense stopped its
// relaxation (40 stages x at most 30 Jacobi iterations) far from its own
// target (worst overlap < 1e-3 R), leaving overlaps of ~7 % R on average
// and up to ~30 % R at these fractions; form_bonds bonded the overlapping
// pairs at L0 = d, and the contact spring (which acts alongside the bond in
// compression) pushed with a stress ~ E ov/(2R) ~ 0.03 E, ten times the
// bond strength: every bond of the random samples broke within 500 steps of
// an unloaded run, while the lattices kept all of theirs.
// ---------------------------------------------------------------------------
namespace {
struct Assembly {
  const char* name;
  Dim dim;
  const char* packing;
};
[[maybe_unused]] void PrintTo(const Assembly& a, std::ostream* os) { *os << a.name; }
}  // namespace

class UnloadedAssembly : public ::testing::TestWithParam<Assembly> {};

TEST_P(UnloadedAssembly, StaysIntactAtRest) {
  verif::SerialThreads serial;
  const Assembly as = GetParam();
  CaseConfig c;
  c.dim = as.dim;
  c.seed = 7;
  c.packing.type = as.packing;
  c.packing.nx = 12;
  c.packing.ny = 12;
  c.packing.nz = as.dim == Dim::two ? 1 : 5;
  c.packing.radius_factor = {0.94, 1.06};
  c.packing.size = as.dim == Dim::two ? Vec3{12, 12, 0} : Vec3{6, 6, 6};
  c.packing.solid_fraction = as.dim == Dim::two ? 0.84 : 0.6;  // the case-file defaults
  c.material.modulus_factor = {0.94, 1.06};
  c.material.stiffness_ratio = 2.5;
  c.material.bond.stiffness_ratio = 2.5;
  c.material.bond.tension = 0.003;
  c.material.bond.shear = 0.003;
  c.material.bond.limit_factor = {0.94, 1.06};
  // The case reader's default: the largest gap the radius perturbation can
  // open in a lattice, relative to min R (io/case_config.cpp).
  c.material.bond.gap_tolerance = 2 * (1.06 - 0.94) / 0.94 + 1e-6;
  Simulation s;
  build_simulation(c, s);
  double worst = 0;
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    const auto i = s.contacts.pairs.i[k], j = s.contacts.pairs.j[k];
    const double ov = s.particles.radius[i] + s.particles.radius[j] - norm(s.particles.x[j] - s.particles.x[i]);
    worst = std::max(worst, ov / std::min(s.particles.radius[i], s.particles.radius[j]));
  }
  const std::size_t nb = s.bonds.size();
  ASSERT_GT(nb, 50u);
  s.run(500);
  const std::string tag = std::string(as.name) + " ";
  report_value(tag + "initial worst overlap / R", worst, 1e-3);
  EXPECT_LT(worst, 1e-3) << "the packing leaves overlaps (random_dense's own target is 1e-3 R)";
  EXPECT_EQ(report_value(tag + "bonds broken at rest (of " + std::to_string(nb) + ")",
                         static_cast<double>(s.bonds.breaks.size()), 0),
            0.0);
}

INSTANTIATE_TEST_SUITE_P(Cases, UnloadedAssembly,
                         ::testing::Values(Assembly{"2-D hex", Dim::two, "hex"}, Assembly{"3-D fcc", Dim::three, "fcc"},
                                           Assembly{"2-D random", Dim::two, "random"},
                                           Assembly{"3-D random", Dim::three, "random"}),
                         [](const auto& tp) {
                           return std::string(tp.param.dim == Dim::two ? "TwoD" : "ThreeD") +
                                  (std::string(tp.param.packing) == "random" ? "Random" : "Lattice");
                         });

// ---------------------------------------------------------------------------
// The random packing is asked for a solid fraction phi (case files: default
// 0.84 in 2-D, 0.6 in 3-D, accepted up to 0.88 / 0.64). random_dense
// (src/particles/packing.cpp) jams short of these: it removes the overlap
// its relaxation leaves by shrinking the particles, which at the defaults
// ends at phi = 0.818 (2-D) and 0.565 (3-D), measured. The set-up says so
// (a warning in SetupReport when more than 1 % short, and the achieved
// fraction in SetupReport::solid_fraction), so that a run does not silently
// start from a looser sample than its case file states. Asserted:
//  - the fraction the packing reaches, measured here from the particles,
//    is the one SetupReport gives (to round-off);
//  - it is at least 0.81 (2-D) and 0.56 (3-D): today's 0.818 / 0.565 less
//    about 1 % (a margin for the random draws of another platform's
//    library; the packing is seeded and deterministic on one), so a packer
//    that got looser fails;
//  - a warning naming the solid fraction is given when it is more than
//    1 % short of the request, and none when it is not.
// The issue "Rock, not a crystal" raises what the packing reaches.
// ---------------------------------------------------------------------------
TEST(Packing, RandomDenseReachesItsSolidFractionOrWarns) {
  verif::SerialThreads serial;
  for (Dim dim : {Dim::two, Dim::three}) {
    CaseConfig c;
    c.dim = dim;
    c.seed = 7;
    c.packing.type = "random";
    c.packing.radius_factor = {0.94, 1.06};
    c.packing.size = dim == Dim::two ? Vec3{20, 20, 0} : Vec3{8, 8, 8};
    c.packing.solid_fraction = dim == Dim::two ? 0.84 : 0.6;  // the case-file defaults
    c.material.bond.enabled = false;
    Simulation s;
    SetupReport rep = build_simulation(c, s);
    double solid = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) solid += s.particles.volume(i);
    const Vec3& b = c.packing.size;
    const double phi = solid / (b.x * b.y * (dim == Dim::two ? 1.0 : b.z));
    const std::string tag = dim == Dim::two ? "2-D" : "3-D";
    const double floor = dim == Dim::two ? 0.81 : 0.56;
    verif::report(tag + " random packing solid fraction (vs requested)", phi, c.packing.solid_fraction, 1e-2);
    EXPECT_GE(report_value(tag + " random packing solid fraction reached", phi, floor), floor);
    EXPECT_NEAR(rep.solid_fraction, phi, 1e-12 * phi);
    const bool short_of_target = phi < 0.99 * c.packing.solid_fraction;
    bool warned = false;
    for (const auto& w : rep.warnings) warned = warned || w.find("solid fraction") != std::string::npos;
    EXPECT_EQ(warned, short_of_target) << "solid fraction " << phi << " for " << c.packing.solid_fraction
                                       << (short_of_target ? ", and no warning" : ", yet a warning");
  }
}
