// Verification of bonded assemblies against closed forms (VERIFICATION.md
// cases 8-10): elasticity of a regular hexagonal lattice, a cantilever of
// bonded particles, and the wave speed of a bonded chain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <numbers>
#include <string>
#include <vector>

#include "sim/setup.hpp"
#include "verification_util.hpp"

using namespace hfdem;
using hfdem::verif::report;
using hfdem::verif::report_value;

namespace {
constexpr double pi = std::numbers::pi;
}

// ---------------------------------------------------------------------------
// Case 8. Elasticity of a regular 2-D hexagonal lattice (per unit thickness).
// Bonds of total normal and shear stiffness K_n = kn_bar A, K_s = ks_bar A;
// a homogeneous strain eps with no particle rotation relative to the
// lattice gives per bond the stretch L n.eps.n and the sliding L n.eps.t, so
// the strain energy per cell (area sqrt(3)/2 L^2, three bonds) is
//   W = 2/sqrt(3) sum_{theta = 0, 60, 120} [K_n (n.eps.n)^2 + K_s (n.eps.t)^2]/2,
// whence C11 = 2/sqrt(3) (9 K_n + 3 K_s)/8, C12 = 2/sqrt(3) 3 (K_n - K_s)/8,
// C66 = (C11 - C12)/2 (hexagonal symmetry: isotropic), and
//   E = 2 sqrt(3) K_n (K_n + K_s)/(3 K_n + K_s),  nu = (K_n - K_s)/(3 K_n + K_s),
//   G = E/(2(1 + nu)) = sqrt(3)/4 (K_n + K_s).
// The affine state is an exact equilibrium of every particle with a full
// ring of six bonds: the lattice is centrosymmetric, so the bond forces and
// the moments of the shear forces (sum of sin 2 theta, cos 2 theta over the
// six directions vanish) cancel; each particle spins with the lattice
// rotation (the contact point sits at L/2 from both centres). So the
// particles with fewer than six bonds (the outer ring) are driven along the
// affine field (fix_all, velocity H x and spin of the lattice rotation) in
// a slow ramp, then held, and the interior relaxes under local damping.
// The stress is the bond virial sigma = -1/V sum F_j (x) l over the central
// particles (half of each bond to each end, V = N sqrt(3)/2 L^2).
// Tolerance 0.5 % (the case's). Errors: geometric nonlinearity O(eps) = 1e-4,
// the reference cell area (O(eps)), relaxation left after the run (< 1e-5,
// the test checks the residual velocity). The particles have radius
// 0.998 L/2 (a gap of 0.2 % of L, bonded through the gap tolerance): the
// strains are 1e-4, so contact springs never engage, which the test checks.
// ---------------------------------------------------------------------------
namespace {
struct LatticeResult {
  double sxx = 0, syy = 0, sxy = 0, syx = 0;
  double max_v = 0;        // residual interior speed / (eps L / t_wave)
  double max_dev = 0;      // interior deviation from the affine field / |H| L
  std::size_t contacts = 0;
};

LatticeResult strain_hex_lattice(double Hxx, double Hxy, double Hyx, double Hyy, double Eb, double lam,
                                 double kappa_b) {
  CaseConfig c;
  c.packing.nx = 20;
  c.packing.ny = 20;
  c.packing.radius = 0.5;
  c.packing.radius_factor = {0.998, 0.998};
  c.material.bond.modulus = Eb;
  c.material.bond.radius_multiplier = lam;
  c.material.bond.stiffness_ratio = kappa_b;
  c.material.bond.gap_tolerance = 0.01;
  c.damping = 0.7;
  Simulation s;
  build_simulation(c, s);
  auto& p = s.particles;
  const std::size_t n = p.size();
  std::vector<int> nb(n, 0);
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    ++nb[s.bonds.i[k]];
    ++nb[s.bonds.j[k]];
  }
  Vec3 xc{};
  for (std::size_t i = 0; i < n; ++i) xc += p.x[i];
  xc = xc / static_cast<double>(n);
  // Central particles: more than 3 spacings inside the outer ring.
  double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    xlo = std::min(xlo, p.x[i].x); xhi = std::max(xhi, p.x[i].x);
    ylo = std::min(ylo, p.x[i].y); yhi = std::max(yhi, p.x[i].y);
  }
  std::vector<char> central(n, 0);
  std::size_t ncentral = 0;
  const double L = 1.0;
  for (std::size_t i = 0; i < n; ++i)
    if (p.x[i].x > xlo + 3.5 * L && p.x[i].x < xhi - 3.5 * L && p.x[i].y > ylo + 3.5 * L && p.x[i].y < yhi - 3.5 * L) {
      central[i] = 1;
      ++ncentral;
    }
  const int ramp = 1500, hold = 2500;
  const double dt = s.integrator.dt;
  const double rate = 1.0 / (ramp * dt);  // the strain H is reached at the end of the ramp
  const double spin = 0.5 * (Hyx - Hxy) * rate;
  std::vector<Vec3> x_start = p.x;
  for (std::size_t i = 0; i < n; ++i)
    if (nb[i] < 6) {
      p.fixed[i] = fix_all;
      const Vec3 r = p.x[i] - xc;
      p.v[i] = Vec3{Hxx * r.x + Hxy * r.y, Hyx * r.x + Hyy * r.y, 0} * rate;
      p.w[i] = {0, 0, spin};
    }
  LatticeResult res;
  for (int k = 0; k < ramp + hold; ++k) {
    if (k == ramp)
      for (std::size_t i = 0; i < n; ++i)
        if (nb[i] < 6) {
          p.v[i] = {};
          p.w[i] = {};
        }
    s.step();
    res.contacts = std::max(res.contacts, s.contacts.active());
  }
  const double Hn = std::max({std::abs(Hxx), std::abs(Hxy), std::abs(Hyx), std::abs(Hyy)});
  const double c_wave = std::sqrt(Eb / 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (nb[i] < 6) continue;
    const Vec3 r = x_start[i] - xc;
    const Vec3 affine = x_start[i] + Vec3{Hxx * r.x + Hxy * r.y, Hyx * r.x + Hyy * r.y, 0};
    res.max_dev = std::max(res.max_dev, norm(p.x[i] - affine) / (Hn * L));
    res.max_v = std::max(res.max_v, norm(p.v[i]) / (Hn * c_wave));
  }
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    const double wgt = 0.5 * (central[s.bonds.i[k]] + central[s.bonds.j[k]]);
    if (wgt == 0) continue;
    const Vec3 F = s.bond_forces.force_j[k];
    const Vec3 l = p.x[s.bonds.j[k]] - p.x[s.bonds.i[k]];
    res.sxx -= wgt * F.x * l.x;
    res.syy -= wgt * F.y * l.y;
    res.sxy -= wgt * F.x * l.y;
    res.syx -= wgt * F.y * l.x;
  }
  const double V = static_cast<double>(ncentral) * std::sqrt(3.0) / 2 * L * L;
  res.sxx /= V;
  res.syy /= V;
  res.sxy /= V;
  res.syx /= V;
  return res;
}

struct LatticeCase {
  double Eb, lam, kappa_b;
};
[[maybe_unused]] void PrintTo(const LatticeCase& c, std::ostream* os) {
  *os << "E_b=" << c.Eb << " lambda=" << c.lam << " kappa_b=" << c.kappa_b;
}
}  // namespace

class HexLatticeElasticity : public ::testing::TestWithParam<LatticeCase> {};

TEST_P(HexLatticeElasticity, YoungPoissonShearModulus) {
  verif::SerialThreads serial;
  const LatticeCase lc = GetParam();
  // K_n = kn_bar A with kn_bar = E_b/(R_A + R_B) = E_b/(2r), A = 2 lambda r:
  // K_n = lambda E_b per unit thickness, independent of r.
  const double Kn = lc.lam * lc.Eb, Ks = Kn / lc.kappa_b;
  const double E = 2 * std::sqrt(3.0) * Kn * (Kn + Ks) / (3 * Kn + Ks);
  const double nu = (Kn - Ks) / (3 * Kn + Ks);
  const double G = E / (2 * (1 + nu));
  const double eps = 1e-4;
  const std::string tag = "hex kappa_b=" + std::to_string(lc.kappa_b).substr(0, 3) + " ";
  const double tol = 5e-3;
  // The derived bound: the errors listed above are O(eps) = 1e-4 (geometric
  // nonlinearity, reference area) and < 1e-5 (relaxation), so E and nu stay
  // within 5e-4 (measured +1.0e-4 .. +1.9e-4 and -1.3e-4 .. -2.2e-4); the
  // simple shear has no first-order nonlinearity (the bond stretches are
  // odd in gamma and cancel over the lattice): G within 1e-5 (measured
  // <= 2.7e-9). Both asserted beside the case's 0.5 %.
  const double bound = 5e-4, bound_g = 1e-5;
  for (int dir = 0; dir < 2; ++dir) {  // uniaxial strain along x, then along y (tension)
    LatticeResult r = dir == 0 ? strain_hex_lattice(eps, 0, 0, 0, lc.Eb, lc.lam, lc.kappa_b)
                               : strain_hex_lattice(0, 0, 0, eps, lc.Eb, lc.lam, lc.kappa_b);
    const double s_axial = dir == 0 ? r.sxx : r.syy, s_lat = dir == 0 ? r.syy : r.sxx;
    const double nu_m = s_lat / s_axial, E_m = s_axial * (1 - nu_m * nu_m) / eps;
    const std::string d = dir == 0 ? "(x) " : "(y) ";
    const double e_E = report(tag + d + "E_2D", E_m, E, tol);
    EXPECT_LT(std::abs(e_E), tol);
    EXPECT_LT(std::abs(e_E), bound) << "beyond the derived bound";
    if (nu != 0) {
      const double e_nu = report(tag + d + "nu", nu_m, nu, tol);
      EXPECT_LT(std::abs(e_nu), tol);
      EXPECT_LT(std::abs(e_nu), bound) << "beyond the derived bound";
    } else {  // K_s = K_n: nu = 0; compared absolutely, on the scale 1/3 of the K_s = 0 case
      EXPECT_LT(std::abs(report_value(tag + d + "nu (closed form 0)", nu_m, tol / 3)), tol / 3);
      EXPECT_LT(std::abs(nu_m), bound / 3) << "beyond the derived bound";
    }
    EXPECT_LT(std::abs(r.sxy), 1e-6 * std::abs(s_axial));
    EXPECT_EQ(r.contacts, 0u) << "a contact spring engaged";
    EXPECT_LT(report_value(tag + d + "interior deviation from affine /(eps L)", r.max_dev, 1e-3), 1e-3);
    EXPECT_LT(r.max_v, 1e-4);
  }
  {  // simple shear u_x = gamma y: sigma_xy = G gamma (isotropy of the lattice)
    LatticeResult r = strain_hex_lattice(0, eps, 0, 0, lc.Eb, lc.lam, lc.kappa_b);
    const double e_G = report(tag + "simple shear G", r.sxy / eps, G, tol);
    EXPECT_LT(std::abs(e_G), tol);
    EXPECT_LT(std::abs(e_G), bound_g) << "beyond the derived bound";
    EXPECT_LT(std::abs(r.sxy - r.syx), 1e-3 * std::abs(r.sxy)) << "stress not symmetric";
    EXPECT_EQ(r.contacts, 0u) << "a contact spring engaged";
    EXPECT_LT(report_value(tag + "shear: interior deviation /(gamma L)", r.max_dev, 1e-3), 1e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, HexLatticeElasticity,
                         ::testing::Values(LatticeCase{1.0, 1.0, 1.0}, LatticeCase{2.0, 0.7, 2.5},
                                           LatticeCase{1.0, 1.0, 1e12}),
                         [](const auto& tp) {
                           return tp.param.kappa_b > 1e6 ? std::string("NoShear")
                                                         : "Kappa" + std::to_string(static_cast<int>(tp.param.kappa_b * 10));
                         });

// ---------------------------------------------------------------------------
// Case 9. Cantilever of N + 1 bonded particles (N bonds of length L,
// particle 0 clamped, tip load P on particle N, transverse).
// Derivation for the engine's bond law (checks VERIFICATION.md's formula):
// the contact point of bond k (joining particles k-1 and k) is the bond
// midpoint x_k = (k - 1/2) L. Statics: every bond carries the shear force P
// and the bending moment M_k = P (N L - x_k) = P L (N - k + 1/2). Per bond,
// the law gives (small rotations theta, deflections y)
//   bending : theta_k - theta_{k-1} = M_k / (kn_bar I)
//   shear   : (y_k - theta_k L/2) - (y_{k-1} + theta_{k-1} L/2) = P/(ks_bar A)
// (the contact point of particle k sits at -L/2 from its centre, that of
// k-1 at +L/2). With theta_0 = y_0 = 0, summing:
//   y_N = sum_k (theta_k + theta_{k-1}) L/2 + N P/(ks_bar A)
//       = P L^2/(kn_bar I) [sum_{j<N} (j+1/2)(j+1) - N^2/4] + N P/k_sb
//       = P L^2/(kn_bar I) (N^3/3 - N/12) + N P/k_sb
//       = P l^3/(3 EI) (1 - 1/(4 N^2)) + N P/k_sb,
// with l = N L, EI = kn_bar I L, k_sb = ks_bar A: VERIFICATION.md's formula
// holds for this law. Small N makes both corrections visible: for N = 2,
// 1/(4N^2) = 6 % and the shear term is 5-8 % of the total, so dropping either
// fails the 1 % tolerance of the case. Errors left: geometric nonlinearity
// (rotations theta ~ 1e-4: the small-rotation forms above are wrong by
// O(theta^2) ~ 1e-8 relative) and the residual of the damped relaxation,
// which the run drives below 1e-7 of the deflection per 2000 steps. So
// the tip deflection is asserted within 1e-6 (measured <= 2.8e-8) besides
// the case's 1 %. The chain has a gap
// (R = 0.45 L), so no contact springs act; the bond's contact point is
// still the midpoint (equal radii).
// ---------------------------------------------------------------------------
struct CantileverCase {
  Dim dim;
  int nbonds;
  double kappa_b, lambda;
};
[[maybe_unused]] void PrintTo(const CantileverCase& c, std::ostream* os) {
  *os << (c.dim == Dim::two ? "2-D" : "3-D") << " N=" << c.nbonds << " kappa_b=" << c.kappa_b << " lambda=" << c.lambda;
}

class Cantilever : public ::testing::TestWithParam<CantileverCase> {};

TEST_P(Cantilever, TipDeflectionMatchesDiscreteEulerBernoulliPlusShear) {
  verif::SerialThreads serial;
  const CantileverCase cc = GetParam();
  verif::ChainSpec cs;
  cs.dim = cc.dim;
  cs.n = cc.nbonds + 1;
  cs.k_axial = 1.0;
  cs.shear_ratio = 1 / cc.kappa_b;
  cs.lambda = cc.lambda;
  Simulation s = verif::make_chain(cs);
  s.particles.fixed[0] = fix_all;
  s.integrator.damping = 0.7;
  s.integrator.dt = 0.8 * s.critical_timestep().dt_crit;
  const BondSection sec = verif::closed_form_section(cc.dim, cc.lambda * cs.r);
  const double kn = cs.k_axial / sec.A, ks = kn * cs.shear_ratio, L = cs.L;
  const int N = cc.nbonds;
  const double EI = kn * sec.I * L, ksb = ks * sec.A, ell = N * L;
  const double P = 1e-4 * ell * 3 * EI / (ell * ell * ell);  // bending deflection ~ 1e-4 l
  const double bending = P * ell * ell * ell / (3 * EI) * (1 - 1.0 / (4.0 * N * N));
  const double shear = N * P / ksb;
  const double delta = bending + shear;
  const std::size_t tip = static_cast<std::size_t>(N);
  s.particles.f_ext[tip] = {0, P, 0};
  double prev = 0, change = 1;
  long steps = 0;
  while (change > 1e-7 && steps < 400000) {
    s.run(2000);
    steps += 2000;
    const double y = s.particles.x[tip].y;
    change = std::abs(y - prev) / delta;
    prev = y;
  }
  const std::string tag = std::string(cc.dim == Dim::two ? "2-D" : "3-D") + " cantilever N=" + std::to_string(N) +
                          " kappa=" + std::to_string(cc.kappa_b).substr(0, 3) + " ";
  report_value(tag + "relaxation steps", static_cast<double>(steps), 400000);
  ASSERT_LE(change, 1e-7) << "not static after " << steps << " steps";
  std::printf("[verification] %s shear term / total = %.4f, 1/(4N^2) = %.4f\n", tag.c_str(), shear / delta,
              1.0 / (4.0 * N * N));
  const double e_tip = report(tag + "tip deflection", s.particles.x[tip].y, delta, 1e-2);
  EXPECT_LT(std::abs(e_tip), 1e-2);
  EXPECT_LT(std::abs(e_tip), 1e-6) << "beyond the derived bound";
  // The statics behind the derivation: each bond carries the shear force P
  // and the moment P L (N - k + 1/2) (static to 1e-7; 1e-4 allows for the
  // geometric nonlinearity of the rotated bonds).
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    EXPECT_NEAR(norm(s.bonds.state[k].fs) / P, 1.0, 1e-4) << "bond " << k;
    EXPECT_NEAR(norm(s.bonds.state[k].ms) / (P * L * (N - static_cast<double>(k) - 0.5)), 1.0, 1e-4)
        << "bond " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, Cantilever,
                         ::testing::Values(CantileverCase{Dim::two, 2, 1.0, 1.0}, CantileverCase{Dim::two, 4, 1.0, 1.0},
                                           CantileverCase{Dim::two, 10, 1.0, 1.0},
                                           CantileverCase{Dim::two, 3, 2.5, 0.6},
                                           CantileverCase{Dim::three, 2, 1.0, 1.0},
                                           CantileverCase{Dim::three, 5, 1.5, 0.8}),
                         [](const auto& tp) {
                           return std::string(tp.param.dim == Dim::two ? "TwoD" : "ThreeD") + "N" +
                                  std::to_string(tp.param.nbonds) + "Kappa" +
                                  std::to_string(static_cast<int>(tp.param.kappa_b * 10));
                         });

// ---------------------------------------------------------------------------
// Case 10. Wave speed of a bonded chain, c = L sqrt(k/m).
// Particle 0 of a chain of 301 (at rest) is driven at constant speed V (a
// piston: fix_all keeps its velocity); the step front travels at c. The
// discrete chain is dispersive: in the continuum limit with the first
// dispersive term (u_tt = c^2 u_xx + c^2 L^2/12 u_xxxx) the front is an
// Airy integral, v/V = int_xi^inf Ai, xi = (x - c t)/(c t L^2/8)^(1/3): the
// level V/2 lags x = c t by 0.47 (c t L^2/8)^(1/3), i.e. 0.9 L at 50 L and
// 1.25 L at 150 L. So the speed from the arrival of V/2 at particles 50
// and 150 is biased by 0.4 %, and the arrival at 150 alone by 0.8 %; Verlet
// at dt = 0.1 sqrt(m/k) adds ~(omega dt)^2/24 < 1e-3. Tolerance 3 % (the
// case's) covers these with room; a wrong stiffness or mass (a factor 2
// in k, or the disc/sphere mass) moves c by >= 29 %.
// ---------------------------------------------------------------------------
TEST(WaveSpeed, BondedChainPulseArrival) {
  verif::SerialThreads serial;
  for (Dim dim : {Dim::two, Dim::three}) {
    verif::ChainSpec cs;
    cs.dim = dim;
    cs.n = 301;
    cs.k_axial = 2.0;
    cs.shear_ratio = 0.5;  // transverse springs present; the pulse is axial
    Simulation s = verif::make_chain(cs);
    const double m = s.particles.mass[1];
    const double c = cs.L * std::sqrt(cs.k_axial / m);
    s.integrator.dt = 0.1 * std::sqrt(m / cs.k_axial);
    s.particles.fixed[0] = fix_all;
    const double V = 1e-5;
    s.particles.v[0] = {V, 0, 0};
    const std::size_t n1 = 50, n2 = 150;
    double t1 = -1, t2 = -1, v1p = 0, v2p = 0, tp = 0;
    while (t2 < 0 && s.time < 3 * static_cast<double>(n2) * cs.L / c) {
      s.step();
      const double v1 = s.particles.v[n1].x, v2 = s.particles.v[n2].x;
      if (t1 < 0 && v1 >= V / 2) t1 = tp + (s.time - tp) * (V / 2 - v1p) / (v1 - v1p);
      if (t2 < 0 && v2 >= V / 2) t2 = tp + (s.time - tp) * (V / 2 - v2p) / (v2 - v2p);
      v1p = v1;
      v2p = v2;
      tp = s.time;
    }
    ASSERT_GT(t1, 0);
    ASSERT_GT(t2, 0);
    const std::string tag = dim == Dim::two ? "2-D chain " : "3-D chain ";
    EXPECT_LT(std::abs(report(tag + "wave speed, stations 50-150", (n2 - n1) * cs.L / (t2 - t1), c, 3e-2)), 3e-2);
    EXPECT_LT(std::abs(report(tag + "wave speed, arrival at 150", n2 * cs.L / t2, c, 3e-2)), 3e-2);
  }
}
