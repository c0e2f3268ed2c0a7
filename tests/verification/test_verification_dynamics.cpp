// Verification of the particle dynamics against closed forms
// (VERIFICATION.md cases 1-5): contact impact, energy behaviour of velocity
// Verlet, the critical time step, Coulomb friction (sliding to rolling),
// local damping. Each tolerance is argued next to its check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <limits>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "sim/setup.hpp"
#include "verification_util.hpp"

using namespace hfdem;
using hfdem::verif::report;
using hfdem::verif::report_value;

namespace {
constexpr double pi = std::numbers::pi;

double mass_of(Dim d, double r, double rho) {
  return d == Dim::two ? rho * pi * r * r : rho * 4.0 / 3.0 * pi * r * r * r;
}
}  // namespace

// ---------------------------------------------------------------------------
// Case 1. Two-particle normal impact, linear spring, no damping.
//   k_n = A/(R_A/E_A + R_B/E_B), A = 2 r (2-D, unit thickness) or pi r^2,
//   r = min(R_A, R_B); m_eff = m_A m_B/(m_A + m_B);
//   t_c = pi sqrt(m_eff/k_n), delta_max = v_rel sqrt(m_eff/k_n), e = 1.
// The run uses dt = t_c/50 (the coarsest step the case allows). Verlet's
// errors at h = omega dt = pi/50: frequency (h^2/24 = 1.6e-4), peak of the
// shadow ellipse (h^2/8 = 4.9e-4), sampling of the peak at step points
// (<= h^2/8), and the switch-on/off of the force inside one step (O(h^2)).
// All are an order below the 0.5 % tolerance of the case. The contact
// start and end are located by linear interpolation of the overlap between
// steps (the motion is force-free on the outer side of each crossing).
// ---------------------------------------------------------------------------
struct ImpactCase {
  const char* name;
  Dim dim;
  double ra, rb, rhoa, rhob, ea, eb;
};
[[maybe_unused]] void PrintTo(const ImpactCase& c, std::ostream* os) { *os << c.name; }

class TwoParticleImpact : public ::testing::TestWithParam<ImpactCase> {};

TEST_P(TwoParticleImpact, DurationPeakOverlapRestitution) {
  verif::SerialThreads serial;
  const ImpactCase c = GetParam();
  Simulation s;
  s.particles.dim = c.dim;
  const double gap = 0.02;
  s.particles.add(0, {0, 0, 0}, c.ra, c.rhoa, c.ea, 0.0);
  s.particles.add(1, {c.ra + c.rb + gap, 0, 0}, c.rb, c.rhob, c.eb, 0.0);
  const double va = 1e-3, vb = -0.4e-3, vrel = va - vb;
  s.particles.v[0] = {va, 0, 0};
  s.particles.v[1] = {vb, 0, 0};
  s.integrator.damping = 0;
  s.neighbors = NeighborSearch(0.5);
  s.initialise();

  const double rmin = std::min(c.ra, c.rb);
  const double area = c.dim == Dim::two ? 2 * rmin : pi * rmin * rmin;
  const double kn = area / (c.ra / c.ea + c.rb / c.eb);
  const double ma = mass_of(c.dim, c.ra, c.rhoa), mb = mass_of(c.dim, c.rb, c.rhob);
  const double meff = ma * mb / (ma + mb);
  const double tc = pi * std::sqrt(meff / kn);
  const double dmax = vrel * std::sqrt(meff / kn);
  ASSERT_NEAR(s.particles.mass[0], ma, 1e-14 * ma);
  ASSERT_NEAR(s.particles.mass[1], mb, 1e-14 * mb);
  s.integrator.dt = tc / 50;
  const double p0 = ma * va + mb * vb;

  auto overlap = [&] { return c.ra + c.rb - (s.particles.x[1].x - s.particles.x[0].x); };
  double t_start = -1, t_end = -1, peak = 0;
  double prev_ov = overlap(), prev_t = 0;
  for (int k = 0; k < 100000 && t_end < 0; ++k) {
    s.step();
    const double ov = overlap();
    if (prev_ov <= 0 && ov > 0) t_start = prev_t + (s.time - prev_t) * (-prev_ov) / (ov - prev_ov);
    if (t_start >= 0 && prev_ov > 0 && ov <= 0) t_end = prev_t + (s.time - prev_t) * prev_ov / (prev_ov - ov);
    peak = std::max(peak, ov);
    prev_ov = ov;
    prev_t = s.time;
  }
  ASSERT_GT(t_end, 0) << "the particles did not separate";
  s.step();  // one more force-free step: velocities are final
  const double vrel_out = s.particles.v[0].x - s.particles.v[1].x;
  const std::string tag = std::string(c.name) + " ";
  EXPECT_LT(std::abs(report(tag + "contact duration t_c", t_end - t_start, tc, 5e-3)), 5e-3);
  EXPECT_LT(std::abs(report(tag + "peak overlap", peak, dmax, 5e-3)), 5e-3);
  EXPECT_LT(std::abs(report(tag + "restitution", -vrel_out / vrel, 1.0, 5e-3)), 5e-3);
  // Momentum: the pair force is equal and opposite, so round-off only.
  const double p1 = ma * s.particles.v[0].x + mb * s.particles.v[1].x;
  EXPECT_LT(std::abs(report_value(tag + "momentum change / (m |v|)", (p1 - p0) / (ma * va), 1e-12)), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TwoParticleImpact,
    ::testing::Values(ImpactCase{"2-D equal discs", Dim::two, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0},
                      ImpactCase{"2-D unequal discs", Dim::two, 0.5, 0.3, 1.0, 2.5, 1.0, 3.0},
                      ImpactCase{"3-D equal spheres", Dim::three, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0},
                      ImpactCase{"3-D unequal spheres", Dim::three, 0.3, 0.5, 4.0, 1.0, 2.0, 1.0}),
    [](const auto& tp) { return std::string(tp.param.dim == Dim::two ? "Disc" : "Sphere") +
                                  (tp.param.ra == tp.param.rb ? "Equal" : "Unequal"); });

// ---------------------------------------------------------------------------
// Case 2. Energy of velocity Verlet without damping.
// For a harmonic oscillator, velocity Verlet conserves exactly the shadow
// energy H = 1/2 m v^2 + 1/2 k x^2 (1 - h^2/4), h = omega dt, at the step
// points. The true energy E = 1/2 m v^2 + 1/2 k x^2 therefore stays in
// [H, H/(1 - h^2/4)]: bounded, without drift, with peak-to-peak relative
// amplitude (E_max - E_min)/E_max = h^2/4 exactly, so halving dt divides it
// by 4. A bonded pair oscillating along its axis is such an oscillator
// (k = kn_bar A, m_eff = m/2, omega = sqrt(2k/m)); it starts at the bond's
// rest length with velocity, so H = E(0).
// ---------------------------------------------------------------------------
namespace {
struct PairEnergyRun {
  double amplitude;  // (E_max - E_min)/E_max over the run
  double below;      // min over steps of (E_n - H)/H      (>= 0 up to round-off)
  double above;      // max over steps of (E_n - H/(1-h^2/4))/H (<= 0 up to round-off)
};

PairEnergyRun run_pair_energy(Dim dim, double h, int periods) {
  verif::ChainSpec cs;
  cs.dim = dim;
  cs.n = 2;
  cs.k_axial = 0.8;
  Simulation s = verif::make_chain(cs);
  const double m = s.particles.mass[0];
  const double omega = std::sqrt(2 * cs.k_axial / m);
  s.integrator.dt = h / omega;
  s.particles.v[0] = {-1e-3, 0, 0};  // amplitude 6e-4 L
  s.particles.v[1] = {1e-3, 0, 0};
  const double H = s.particles.kinetic_energy();
  const int steps = static_cast<int>(periods * 2 * pi / h);
  double emin = std::numeric_limits<double>::max(), emax = 0;
  for (int k = 0; k < steps; ++k) {
    s.step();
    const double e = s.particles.kinetic_energy() + verif::bond_energy(s.bonds);
    emin = std::min(emin, e);
    emax = std::max(emax, e);
  }
  return {(emax - emin) / emax, (emin - H) / H, (emax - H / (1 - h * h / 4)) / H};
}
}  // namespace

TEST(VerletEnergy, BondedPairBoundedNoDriftAmplitudeH2Over4) {
  verif::SerialThreads serial;
  for (Dim dim : {Dim::two, Dim::three}) {
    const std::string tag = dim == Dim::two ? "2-D " : "3-D ";
    // 300 periods of ~63 and ~126 steps: step points sample every phase
    // densely (omega dt/(2 pi) is irrational), so the sampled extremes of E
    // are within (h/300)^2 of the bounds; 1 % is ample and the amplitude
    // could not pass with a drift or a wrong order.
    const double h1 = 0.1, h2 = 0.05;
    PairEnergyRun a = run_pair_energy(dim, h1, 300);
    PairEnergyRun b = run_pair_energy(dim, h2, 300);
    EXPECT_LT(std::abs(report(tag + "energy amplitude, omega dt = 0.1", a.amplitude, h1 * h1 / 4, 1e-2)), 1e-2);
    EXPECT_LT(std::abs(report(tag + "energy amplitude, omega dt = 0.05", b.amplitude, h2 * h2 / 4, 1e-2)), 1e-2);
    EXPECT_LT(std::abs(report(tag + "amplitude ratio dt / (dt/2)", a.amplitude / b.amplitude, 4.0, 1e-2)), 1e-2);
    // No drift: after ~19,000 and ~38,000 steps every sample is still inside
    // the exact bounds [H, H/(1-h^2/4)] up to round-off. Round-off of the
    // positions (|x| ~ L = 1, eps = 1.1e-16) relative to the amplitude
    // u = 6e-4 L is 2e-13 per step in the strain, 4e-13 in the energy; as a
    // random walk over 4e4 steps that is ~1e-10, so the bound is 1e-9. A
    // scheme with a secular error O(h^2) per period would be off by > 1e-3.
    EXPECT_GT(report_value(tag + "min (E-H)/H  (>= 0)", std::min(a.below, b.below), -1e-9), -1e-9);
    EXPECT_LT(report_value(tag + "max (E-H/(1-h^2/4))/H (<= 0)", std::max(a.above, b.above), 1e-9), 1e-9);
  }
}

// A 2-D bonded cluster with normal, shear and bending springs, all modes
// excited by random velocities (small amplitude, so the incremental shear
// law is linear). The energy error is a sum over modes of terms ~ h_j^2 E_j,
// so its RMS scales with dt^2 (ratio 4 when dt halves, up to the O(h^2) of
// each mode's own bound and the finite window), and it shows no drift.
namespace {
struct ClusterEnergy {
  double rms;    // RMS of (E - mean)/mean
  double drift;  // (mean of last tenth - mean of first tenth) / mean
};

ClusterEnergy run_cluster_energy(double dt_factor, double t_end) {
  CaseConfig c;
  c.packing.nx = 8;
  c.packing.ny = 8;
  c.packing.radius_factor = {0.98, 0.98};  // a gap of 4 % of R: contacts never engage
  c.material.bond.gap_tolerance = 0.05;
  c.material.bond.stiffness_ratio = 2.0;
  c.damping = 0;
  Simulation s;
  SetupReport rep = build_simulation(c, s);
  s.integrator.dt = dt_factor * rep.dt_crit;
  Rng rng(7);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    s.particles.v[i] = {1e-5 * rng.normal(), 1e-5 * rng.normal(), 0};
    s.particles.w[i] = {0, 0, 2e-5 * rng.normal()};
  }
  const int steps = static_cast<int>(t_end / s.integrator.dt);
  std::vector<double> e(static_cast<std::size_t>(steps));
  for (int k = 0; k < steps; ++k) {
    s.step();
    if (s.contacts.active() != 0) ADD_FAILURE() << "a contact engaged";
    e[static_cast<std::size_t>(k)] = s.particles.kinetic_energy() + verif::bond_energy(s.bonds);
  }
  double mean = 0;
  for (double x : e) mean += x;
  mean /= steps;
  double var = 0;
  for (double x : e) var += (x - mean) * (x - mean);
  const std::size_t tenth = e.size() / 10;
  double first = 0, last = 0;
  for (std::size_t k = 0; k < tenth; ++k) {
    first += e[k];
    last += e[e.size() - 1 - k];
  }
  return {std::sqrt(var / steps) / mean, (last - first) / static_cast<double>(tenth) / mean};
}
}  // namespace

TEST(VerletEnergy, BondedClusterErrorScalesWithDtSquared) {
  verif::SerialThreads serial;
  const double t_end = 2000;  // ~ 12,500 / 25,000 steps
  ClusterEnergy a = run_cluster_energy(0.5, t_end);
  ClusterEnergy b = run_cluster_energy(0.25, t_end);
  // Ratio: exact 4 for each mode up to (1 - h^2/4) factors (h <= 0.7 here
  // for the fastest mode, i.e. up to 15 % on that mode's share) and the
  // finite-window estimate of an RMS; 10 % is what that argument allows.
  EXPECT_LT(std::abs(report("cluster energy RMS ratio dt/(dt/2)", a.rms / b.rms, 4.0, 0.10)), 0.10);
  // Drift: the mean over the last tenth of the run equals that over the
  // first tenth to within the window noise of the fluctuation (RMS/5).
  EXPECT_LT(std::abs(report_value("cluster energy drift (dt)", a.drift, a.rms / 5)), a.rms / 5);
  EXPECT_LT(std::abs(report_value("cluster energy drift (dt/2)", b.drift, b.rms / 5)), b.rms / 5);
}

// ---------------------------------------------------------------------------
// Case 3. Critical time step.
// A free chain of N masses m joined by N-1 springs k has the eigenvalues
// omega_j = 2 sqrt(k/m) sin(j pi/(2N)), j = 0..N-1. Verlet is stable for
// omega_max dt < 2, so the exact limit of this chain is
//   dt_lim = sqrt(m/k) / sin((N-1) pi/(2N))   (-> sqrt(m/k) for large N).
// The code's estimate (timestep.hpp) sums, per particle, the normal plus
// shear stiffness of its bonds: with ks = 0 that is 2k for an inner
// particle, so dt_crit = sqrt(m/(2k)) = dt_lim sin(..)/sqrt(2): below the
// limit by sqrt(2); the automatic run uses 0.8 of it.
// The chain is excited in all its modes (alternating plus random axial
// velocities). 2 % above the limit the top mode grows by |lambda| ~ 1.3
// per step (lambda + 1/lambda = 2 - (omega dt)^2), so within 2,000 steps it
// overflows and the engine must throw PhysicsError; 2 % below, Verlet is
// stable and the energy stays bounded by E0/(1-(omega_max dt)^2/4) = 25 E0
// (E0 = kinetic, the chain starts at its rest lengths, so E0 is the
// shadow energy of every mode).
// ---------------------------------------------------------------------------
namespace {
Simulation excited_chain(int n, double k) {
  verif::ChainSpec cs;
  cs.n = n;
  cs.k_axial = k;
  Simulation s = verif::make_chain(cs);
  Rng rng(3);
  for (int q = 0; q < n; ++q)
    s.particles.v[static_cast<std::size_t>(q)] = {1e-5 * ((q % 2 ? 1.0 : -1.0) + 0.3 * rng.normal()), 0, 0};
  return s;
}
double chain_energy(const Simulation& s) { return s.particles.kinetic_energy() + verif::bond_energy(s.bonds); }
}  // namespace

TEST(CriticalTimeStep, ChainStableBelowUnstableAboveExactLimit) {
  verif::SerialThreads serial;
  const int n = 50;
  const double k = 1.3;
  Simulation probe = excited_chain(n, k);
  const double m = probe.particles.mass[0];
  const double dt_lim = std::sqrt(m / k) / std::sin((n - 1) * pi / (2.0 * n));

  {  // 2 % below the limit: bounded
    Simulation s = excited_chain(n, k);
    s.integrator.dt = 0.98 * dt_lim;
    const double e0 = chain_energy(s);
    double emax = 0;
    EXPECT_NO_THROW({
      for (int q = 0; q < 20000; ++q) {
        s.step();
        emax = std::max(emax, chain_energy(s));
      }
    });
    const double h = 2 * 0.98, bound = 1 / (1 - h * h / 4);
    EXPECT_LT(report_value("chain 0.98 dt_lim: max E/E0", emax / e0, bound), bound);
  }
  {  // 2 % above the limit: the engine stops the run
    Simulation s = excited_chain(n, k);
    s.integrator.dt = 1.02 * dt_lim;
    std::int64_t failed_at = -1;
    try {
      s.run(2000);
    } catch (const PhysicsError& e) {
      failed_at = e.step();
    }
    report_value("chain 1.02 dt_lim: PhysicsError at step", static_cast<double>(failed_at), 2000);
    EXPECT_GT(failed_at, 0) << "no PhysicsError above the stability limit";
  }
}

TEST(CriticalTimeStep, EstimateBelowChainLimitBySqrt2) {
  verif::SerialThreads serial;
  const int n = 50;
  const double k = 1.3;
  Simulation s = excited_chain(n, k);
  const double m = s.particles.mass[0];
  const double dt_lim = std::sqrt(m / k) / std::sin((n - 1) * pi / (2.0 * n));
  const double est = s.critical_timestep().dt_crit;
  // The estimate is a closed form for this chain (ks = 0, no contacts
  // listed, rotation not limiting): round-off only.
  EXPECT_LT(std::abs(report("chain dt_crit estimate = sqrt(m/(2k))", est, std::sqrt(m / (2 * k)), 1e-12)), 1e-12);
  EXPECT_LT(est, dt_lim);
  // The ratio of the exact limit to the estimate, a closed form too
  // (sqrt 2 / sin(49 pi/100)): round-off only.
  EXPECT_LT(std::abs(report("chain dt_lim / dt_crit", dt_lim / est, std::sqrt(2.0) / std::sin((n - 1) * pi / (2.0 * n)),
                            1e-12)),
            1e-12);
  // The automatic step of a set-up (safety 0.8) on the same kind of chain.
  CaseConfig c;
  c.packing.nx = n;
  c.packing.ny = 1;
  Simulation t;
  SetupReport rep = build_simulation(c, t);
  EXPECT_DOUBLE_EQ(rep.dt, c.time.safety * rep.dt_crit);
}

// The estimate must hold for real assemblies, where normal, shear and
// rotational springs couple: a 2-D hex and a 3-D fcc bonded block (with
// their contacts, which the estimate also counts) run undamped at
// dt = dt_crit itself (safety 1) for 5,000 steps with random velocities;
// the energy must stay bounded (at dt above the true limit it would grow
// by orders of magnitude within a few hundred steps).
TEST(CriticalTimeStep, EstimateIsStableForBondedLattices) {
  verif::SerialThreads serial;
  for (Dim dim : {Dim::two, Dim::three}) {
    CaseConfig c;
    c.dim = dim;
    c.packing.type = dim == Dim::two ? "hex" : "fcc";
    c.packing.nx = 8;
    c.packing.ny = 8;
    c.packing.nz = dim == Dim::two ? 1 : 4;
    c.material.bond.stiffness_ratio = 1.0;
    c.material.stiffness_ratio = 1.0;
    c.material.friction = 0.0;  // no frictional dissipation: energy is conserved
    c.damping = 0;
    c.time.safety = 1.0;
    Simulation s;
    SetupReport rep = build_simulation(c, s);
    ASSERT_EQ(rep.dt, rep.dt_crit);
    Rng rng(11);
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      s.particles.v[i] = {1e-4 * rng.normal(), 1e-4 * rng.normal(), dim == Dim::two ? 0.0 : 1e-4 * rng.normal()};
      s.particles.w[i] = {dim == Dim::two ? 0.0 : 1e-4 * rng.normal(), dim == Dim::two ? 0.0 : 1e-4 * rng.normal(),
                          1e-4 * rng.normal()};
    }
    const double e0 = s.particles.kinetic_energy();
    double emax = 0;
    EXPECT_NO_THROW({
      for (int q = 0; q < 5000; ++q) {
        s.step();
        emax = std::max(emax, s.particles.kinetic_energy() + verif::bond_energy(s.bonds));
      }
    });
    // Contacts also store energy but only under compression; the kinetic
    // plus bond energy alone cannot exceed E0 / (1 - h^2/4) with h < 2; a
    // factor 10 is a loose bound for h <= 1.9 and far below blow-up.
    EXPECT_LT(report_value(std::string(dim == Dim::two ? "2-D hex" : "3-D fcc") + " at dt_crit: max E/E0", emax / e0,
                           10.0),
              10.0);
  }
}

// ---------------------------------------------------------------------------
// Case 4. Sliding sphere (disc) with Coulomb friction, thrown at v0 with no
// spin on a flat floor under gravity g:
//   sliding: dv/dt = -mu g, d(omega R)/dt = mu g m R^2/I, so the slip
//   v - omega R falls at mu g (1 + m R^2/I) and rolling starts at
//     sphere (I = 2/5 m R^2): t* = 2 v0/(7 mu g),  v = 5/7 v0
//     disc   (I = 1/2 m R^2): t* = v0/(3 mu g),    v = 2/3 v0
// The engine's walls are frictionless, so the floor is one huge fixed
// particle (R_f = 1e6 R, fix_all), whose contact has the Coulomb law with
// mu = min(mu_A, mu_B). Deviations of this floor from the closed form's
// plane, each argued small against the 1 % (speed) and 2 % (time) of the
// case:
//   - curvature: the ball travels s < 2 R, so the floor tilts by at most
//     s/R_f = 2e-6 rad: a tangential gravity 2e-6 g against mu g >= 0.2 g;
//   - centripetal loss of normal force v0^2/(g R_f) = 1e-7;
//   - the overlap delta = m g/K_n = 1.3e-4 R moves the contact point inward
//     (lever R - delta/2), changing t* by ~ delta/R, 1e-4;
//   - a(0) is evaluated with dt = 0, when the shear spring is still
//     unloaded, so the first half-kick has no friction: a velocity error
//     mu g dt/2, i.e. dt/(2 t*) < 1e-4 of t* and v0.
// Time step dt = 0.02 / omega_t, omega_t = sqrt(K_s (1/m + R^2/I)) the
// fastest (tangential stick) frequency: Verlet errors ~ 1e-4. After t* the
// elastic shear spring, loaded with mu m g at the instant of sticking,
// rings (undamped) with speed amplitude mu g/omega_t = 3e-3 v_final; the
// final speed is the mean over t* .. 3 t*, which averages that ringing
// down to < 1e-4.
// ---------------------------------------------------------------------------
struct FrictionCase {
  Dim dim;
  double mu;
};
[[maybe_unused]] void PrintTo(const FrictionCase& c, std::ostream* os) {
  *os << (c.dim == Dim::two ? "disc" : "sphere") << " mu=" << c.mu;
}

class SlidingToRolling : public ::testing::TestWithParam<FrictionCase> {};

TEST_P(SlidingToRolling, RollingTimeAndFinalSpeed) {
  verif::SerialThreads serial;
  const FrictionCase fc = GetParam();
  const Dim dim = fc.dim;
  const double r = 0.5, rho = 1.0, E = 1.0, v0 = 0.01;
  const double Rf = 1e6 * r, Ef = E * Rf / r;  // R/E equal on both sides: K_n = A E/(2R)
  Simulation s;
  s.particles.dim = dim;
  s.contact_params.stiffness_ratio = 1.0;
  const double m = mass_of(dim, r, rho);
  const double kn = contact_normal_stiffness(dim, r, Rf, E, Ef);
  const double g = 1e-4 * kn * r / m;  // static overlap 1e-4 R
  const double delta = m * g / kn;
  s.particles.add(0, {0, 0, 0}, r, rho, E, fc.mu);
  s.particles.add(1, {0, -(Rf + r - delta), 0}, Rf, rho, Ef, 10.0);
  s.particles.fixed[1] = fix_all;
  s.particles.v[0] = {v0, 0, 0};
  s.integrator.damping = 0;
  s.integrator.gravity = {0, -g, 0};
  s.neighbors = NeighborSearch(0.5 * r);
  s.initialise();
  const double I_over_mR2 = dim == Dim::two ? 0.5 : 0.4;
  const double omega_t = std::sqrt(kn * (1 + 1 / I_over_mR2) / m);
  s.integrator.dt = 0.02 / omega_t;

  const double t_star = dim == Dim::two ? v0 / (3 * fc.mu * g) : 2 * v0 / (7 * fc.mu * g);
  const double v_final = dim == Dim::two ? 2.0 / 3.0 * v0 : 5.0 / 7.0 * v0;

  auto slip = [&] {  // velocity of the contact point of the ball, along x
    const double lever = r - 0.5 * (r + Rf - norm(s.particles.x[0] - s.particles.x[1]));
    return s.particles.v[0].x + s.particles.w[0].z * lever;
  };
  double t_roll = -1, prev_slip = slip(), prev_t = 0;
  double vsum = 0;
  long nsum = 0;
  while (s.time < 3 * t_star) {
    s.step();
    const double sl = slip();
    if (t_roll < 0 && sl <= 0) t_roll = prev_t + (s.time - prev_t) * prev_slip / (prev_slip - sl);
    if (t_roll > 0) {
      vsum += s.particles.v[0].x;
      ++nsum;
    }
    prev_slip = sl;
    prev_t = s.time;
  }
  ASSERT_GT(t_roll, 0) << "the ball never stopped slipping";
  const std::string tag = std::string(dim == Dim::two ? "disc" : "sphere") + " mu=" + std::to_string(fc.mu).substr(0, 3);
  // The case's tolerances (2 %, 1 %), and the bounds the list above
  // derives: each deviation of t* is ~1e-4 (overlap lever delta/R, the
  // first half-kick dt/(2 t*), Verlet (omega_t dt)^2/4 = 1e-4), so their sum
  // stays below 5e-4 (measured +0.9e-4 .. +1.4e-4); the final speed shares
  // the same ~1e-4 errors and the averaged ringing (< 1e-4): below 3e-4
  // (measured -1.9e-5 .. -4.2e-5).
  const double e_t = report(tag + " rolling starts t*", t_roll, t_star, 2e-2);
  const double e_v = report(tag + " final speed", vsum / static_cast<double>(nsum), v_final, 1e-2);
  EXPECT_LT(std::abs(e_t), 2e-2);
  EXPECT_LT(std::abs(e_v), 1e-2);
  EXPECT_LT(std::abs(e_t), 5e-4) << "beyond the derived bound";
  EXPECT_LT(std::abs(e_v), 3e-4) << "beyond the derived bound";
  // Rolling without slip afterwards: the mean slip over the window is
  // ringing only, far below the speed.
  EXPECT_LT(std::abs(slip()), 0.02 * v_final);
}

INSTANTIATE_TEST_SUITE_P(Cases, SlidingToRolling,
                         ::testing::Values(FrictionCase{Dim::three, 0.2}, FrictionCase{Dim::three, 0.6},
                                           FrictionCase{Dim::two, 0.2}, FrictionCase{Dim::two, 0.6}),
                         [](const auto& tp) {
                           return std::string(tp.param.dim == Dim::two ? "Disc" : "Sphere") + "Mu" +
                                  std::to_string(static_cast<int>(tp.param.mu * 10));
                         });

// ---------------------------------------------------------------------------
// Case 5. Local damping (eq. 1), F_d = -alpha |F| sign(v) per component.
// Mass m on a spring k (a particle bonded to a fixed one, motion along the
// bond). While the mass moves away from equilibrium F opposes v and the
// damped force is (1+alpha) F: stiffness k(1+alpha); while it returns, F
// has the sign of v and the force is (1-alpha) F: stiffness k(1-alpha).
// Energy balance over each quarter: 1/2 m v_0^2 = 1/2 k (1-alpha) A_n^2 =
// 1/2 k (1+alpha) A_{n+1}^2, so per half-cycle (turning point to turning
// point) A_{n+1}/A_n = sqrt((1-alpha)/(1+alpha)) and the half-period is
// (pi/2 omega) (1/sqrt(1-alpha) + 1/sqrt(1+alpha)), omega = sqrt(k/m);
// started at x = 0 with v0 the first turning point is v0/(omega sqrt(1+alpha)).
// Discretisation (omega dt = 2 pi/4000): the damping takes the sign of the
// half-step velocity, so at a turning point the switch from (1+alpha) to
// (1-alpha) comes late by a fraction delta of a step (up to one). That costs
// only O(alpha (omega dt)^2) ~ 1e-6 of the energy (the mass barely moves
// near the turning point), so the amplitude ratio is second order; but the
// return starts with an extra speed 2 alpha omega^2 A delta dt, which
// shortens the half-cycle by up to 2 alpha/(1-alpha) dt: a first-order
// timing error, 1.1e-4 / 4.1e-4 / 1.8e-3 of the half-period for alpha =
// 0.1 / 0.3 / 0.7 here. Both are checked against these bounds and against
// the case's 0.5 %.
// ---------------------------------------------------------------------------
TEST(LocalDamping, OscillatorAmplitudeRatioAndHalfPeriod) {
  verif::SerialThreads serial;
  for (double alpha : {0.1, 0.3, 0.7}) {
    verif::ChainSpec cs;
    cs.n = 2;
    cs.k_axial = 0.9;
    Simulation s = verif::make_chain(cs);
    s.particles.fixed[0] = fix_all;
    s.integrator.damping = alpha;
    const double m = s.particles.mass[1], omega = std::sqrt(cs.k_axial / m);
    s.integrator.dt = 2 * pi / omega / 4000;
    const double v0 = 1e-4;
    s.particles.v[1] = {v0, 0, 0};
    s.initialise();
    // Half-cycles run between zero crossings of u (where the motion is
    // smooth to O(dt^3): the force, hence the damped force, vanishes there;
    // the turning points are kinks of the acceleration). The amplitude of a
    // half-cycle is its largest |u| sample: within (1+alpha)(omega dt)^2/8
    // = 5e-7 of the peak.
    std::vector<double> amp{0}, zero{0};
    double u_prev = 0, t_prev = 0;
    for (int k = 0; k < 40000 && zero.size() < 6; ++k) {
      s.step();
      const double u = s.particles.x[1].x - cs.L;
      if (k > 0 && (u_prev > 0) != (u > 0)) {
        zero.push_back(t_prev + (s.time - t_prev) * u_prev / (u_prev - u));
        amp.push_back(0);
      }
      amp.back() = std::max(amp.back(), std::abs(u));
      u_prev = u;
      t_prev = s.time;
    }
    ASSERT_EQ(zero.size(), 6u);
    const std::string tag = "alpha=" + std::to_string(alpha).substr(0, 3);
    const double ratio = std::sqrt((1 - alpha) / (1 + alpha));
    const double half = pi / (2 * omega) * (1 / std::sqrt(1 - alpha) + 1 / std::sqrt(1 + alpha));
    // First amplitude: Verlet started at x = 0 with v0 follows
    // x_n = A sin(n theta), cos theta = 1 - h^2/2, h = omega sqrt(1+alpha) dt,
    // A = v0 dt/sin(theta) = v0/(omega sqrt(1+alpha)) (1 + h^2/8 + ...), and
    // the largest sample is within h^2/8 below the peak: |error| <= h^2/8
    // (5.2e-7 at alpha = 0.7). Asserted: the case's 0.5 % and twice h^2/8.
    const double h1 = omega * std::sqrt(1 + alpha) * s.integrator.dt;
    const double e_amp = report(tag + " first amplitude", amp[0], v0 / (omega * std::sqrt(1 + alpha)), 5e-3);
    EXPECT_LT(std::abs(e_amp), 5e-3);
    EXPECT_LT(std::abs(e_amp), 2 * h1 * h1 / 8) << "beyond the derived bound h^2/8";
    for (std::size_t q = 0; q + 1 < 5; ++q) {
      // second order: 1e-5 covers alpha (omega dt)^2 and the peak sampling
      EXPECT_LT(std::abs(report(tag + " A" + std::to_string(q + 1) + "/A" + std::to_string(q), amp[q + 1] / amp[q],
                                ratio, 1e-5)),
                1e-5);
      const double late = 2 * alpha / (1 - alpha) * s.integrator.dt / half;  // first-order bound (see above)
      const double e = report(tag + " half-period " + std::to_string(q + 1), zero[q + 1] - zero[q], half, 5e-3);
      EXPECT_LT(std::abs(e), 5e-3);
      EXPECT_LT(e, 1e-5) << "the late switch can only shorten the half-cycle";
      EXPECT_GT(e, -late - 1e-5) << "shorter than the late switch of the damping sign explains";
    }
  }
}

// Free fall with local damping: F = -m g, v < 0, so F_d = +alpha m g and the
// particle falls at (1-alpha) g; thrown upward it decelerates at (1+alpha) g.
// The force is constant on each leg, so Verlet is exact there: the second
// difference of positions equals the acceleration to round-off (1e-9
// relative covers the cancellation in x_{n+1} - 2 x_n + x_{n-1}).
TEST(LocalDamping, FreeFallAcceleratesAtOneMinusAlphaG) {
  verif::SerialThreads serial;
  for (double alpha : {0.3, 0.7}) {
    Simulation s;
    s.particles.dim = Dim::three;
    s.particles.add(0, {0, 0, 0}, 0.5, 1.0, 1.0, 0.0);
    s.neighbors = NeighborSearch(0.1);
    s.integrator.damping = alpha;
    const double g = 9.81;
    s.integrator.gravity = {0, 0, -g};
    s.integrator.dt = 1e-3;
    s.particles.v[0] = {0, 0, 0.5};  // thrown up: reaches the top at t = 0.5/((1+alpha) g)
    s.initialise();
    std::vector<double> z;
    const int steps = 200;
    for (int k = 0; k < steps; ++k) {
      s.step();
      z.push_back(s.particles.x[0].z);
    }
    const double dt = s.integrator.dt;
    const double up = (z[5] - 2 * z[4] + z[3]) / (dt * dt);
    const double down = (z[steps - 1] - 2 * z[steps - 2] + z[steps - 3]) / (dt * dt);
    ASSERT_LT(s.particles.v[0].z, 0);
    const std::string tag = "alpha=" + std::to_string(alpha).substr(0, 3);
    EXPECT_LT(std::abs(report(tag + " rising deceleration (1+alpha) g", -up, (1 + alpha) * g, 1e-9)), 1e-9);
    EXPECT_LT(std::abs(report(tag + " falling acceleration (1-alpha) g", -down, (1 - alpha) * g, 1e-9)), 1e-9);
  }
}

// ---------------------------------------------------------------------------
// Start-up of velocity Verlet. Under a constant force, velocity Verlet is
// exact: from rest, z_n = -g (n dt)^2/2 and v_n = -g n dt, to round-off.
// This needs the acceleration at t = 0 in the first half-kick. The test
// caught an engine bug (fixed in aeb6e42: Simulation::initialise() now
// evaluates the forces and accelerations): initialise() did not evaluate
// the forces, so the first step used a(0) = 0, and a particle falling from
// rest lagged by half a step for the whole run (v_n = -g (n - 1/2) dt,
// 0.5 % in v and 1 % in z after 100 steps): an O(dt) error that also
// shifted the phase of a preloaded oscillator by omega dt/2 and dropped
// half an impulse of any force present at t = 0.
// ---------------------------------------------------------------------------
TEST(StartUp, FreeFallFromRestIsExact) {
  verif::SerialThreads serial;
  Simulation s;
  s.particles.dim = Dim::three;
  s.particles.add(0, {0, 0, 0}, 0.5, 1.0, 1.0, 0.0);
  s.neighbors = NeighborSearch(0.1);
  s.integrator.damping = 0;
  const double g = 9.81, dt = 1e-3;
  s.integrator.gravity = {0, 0, -g};
  s.integrator.dt = dt;
  s.initialise();
  const int n = 100;
  s.run(n);
  const double t = n * dt;
  EXPECT_LT(std::abs(report("free fall from rest: v(t)", s.particles.v[0].z, -g * t, 1e-12)), 1e-12);
  EXPECT_LT(std::abs(report("free fall from rest: z(t)", s.particles.x[0].z, -0.5 * g * t * t, 1e-12)), 1e-12);
}
