// Every stiffness of the contact and bond laws against a closed-form
// response (issue 11): the period of a one-degree-of-freedom oscillator
// made of one spring of the law. Normal and shear of a contact (2-D and
// 3-D); normal (axial), shear, bending and twist (3-D) of a parallel bond.
// Each period is compared with the exact period of velocity Verlet for that
// oscillator, so the tolerance can be tight: a 1 % change of any one
// stiffness moves its period by 0.5 %, 5,000 times the tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "verification_util.hpp"

using namespace hfdem;
using hfdem::verif::report;

namespace {
constexpr double pi = std::numbers::pi;

enum class Spring { contact_normal, contact_shear, bond_axial, bond_shear, bond_bending, bond_twist };

struct StiffnessCase {
  const char* name;
  Dim dim;
  Spring spring;
};
[[maybe_unused]] void PrintTo(const StiffnessCase& c, std::ostream* os) { *os << c.name; }

// Written out here, independently of the engine: mass and moment of
// inertia of a disc (unit thickness) and a sphere of density rho.
double mass_of(Dim d, double r, double rho) { return d == Dim::two ? rho * pi * r * r : rho * 4.0 / 3.0 * pi * r * r * r; }
double inertia_of(Dim d, double r, double m) { return (d == Dim::two ? 0.5 : 0.4) * m * r * r; }

// The exact period of velocity Verlet for x'' = -omega^2 x at step dt:
// x_{n+1} - 2 x_n + x_{n-1} = -h^2 x_n, h = omega dt, whose solutions are
// sin(n theta) with cos(theta) = 1 - h^2/2; period 2 pi dt/theta.
double verlet_period(double omega, double dt) {
  const double h = omega * dt;
  return 2 * pi * dt / std::acos(1 - h * h / 2);
}

}  // namespace

class SpringStiffness : public ::testing::TestWithParam<StiffnessCase> {};

// Bonds: particle 0 fixed (fix_all) at the origin, particle 1 at L = 1
// along x, radii 0.45 (a gap: no contact spring), bond radius R_bar = 0.36,
// kn_bar = 1.3, ks_bar = 0.52 (0 in the bending case), rho = 1. Particle 1
// keeps one kind of freedom, the others held, so that one spring acts:
//   axial   (rotation held, moves along n):        omega^2 = kn_bar A/m
//   shear   (rotation held, moves across n):       omega^2 = ks_bar A/m
//           (the bond is at its rest length, so its normal force and the
//           tilt of n give no transverse stiffness at first order)
//   bending (translation held, spins about z):     omega^2 = kn_bar I/I_p
//           (ks_bar = 0: the spin also slides the contact point, which
//           would load the shear spring)
//   twist   (3-D, translation held, spins about n): omega^2 = ks_bar J/I_p
// with A, I, J the closed forms of verification_util.hpp.
// Contacts: particle 0 fixed, particle 1 (R = 0.5 both, E = 1, kappa =
// K_n/K_s = 1.7, mu = 0.5) resting on it under gravity g along -y with
// rotation held; K_n = A E/(R/E + R/E) with A = 2R (2-D, unit thickness) or
// pi R^2 (3-D):
//   normal  (from rest at half the static overlap U0 = m g/K_n = 1e-4 R):
//           omega^2 = K_n/m, in contact throughout (overlap 0.5 .. 1.5 U0);
//   shear   (at the static overlap U0 = 1e-5 R, thrown along x with an
//           amplitude of 0.3 of the Coulomb limit mu F_n/K_s): the normal
//           force F_n = m g tilts with the normal by x/d and pushes outward,
//           a negative stiffness F_n/d: omega^2 = (K_s - F_n/d)/m, with
//           F_n/d = 1.7e-5 K_s here, kept in the closed form.
// Tolerance 1e-6 of the period. Errors left: the zero crossings are
// interpolated linearly where the signal is straight (x'' = 0 there), an
// error O(h^3) of a step, h = omega dt <= 0.02, i.e. < 1e-5 dt on a
// period of > 300 steps, averaged over 8 periods: < 1e-8; the geometric
// nonlinearity of amplitudes <= 1e-4 (bonds: rotations 1e-4 rad) or below
// 1e-5 R (contacts), O(amplitude^2) ~ 1e-8; the shear case's tilt
// correction is exact to first order. Measured: |error| <= 4.3e-9. A 1 %
// change of the stiffness moves the period by 0.5 %, 5,000 times the
// tolerance.
TEST_P(SpringStiffness, OscillationPeriodIsVerletsExactPeriod) {
  verif::SerialThreads serial;
  const StiffnessCase sc = GetParam();
  const Dim dim = sc.dim;
  const bool bond = sc.spring == Spring::bond_axial || sc.spring == Spring::bond_shear ||
                    sc.spring == Spring::bond_bending || sc.spring == Spring::bond_twist;
  Simulation s;
  s.particles.dim = dim;
  s.integrator.damping = 0;
  double omega = 0, omega_max = 0;
  std::function<double(const Simulation&)> signal;
  if (bond) {
    const double r = 0.45, rho = 1.0, L = 1.0;
    const double kn = 1.3, ks = sc.spring == Spring::bond_bending ? 0.0 : 0.52;
    s.particles.add(0, {0, 0, 0}, r, rho, 1.0, 0.0);
    s.particles.add(1, {L, 0, 0}, r, rho, 1.0, 0.0);
    s.particles.fixed[0] = fix_all;
    const BondSection sec = verif::closed_form_section(dim, 0.8 * r);
    s.bonds.add(0, 1, kn, ks, L, sec, BondLimits{BreakCriterion::strength, 1e300, 1e300});
    s.neighbors = NeighborSearch(0.02);
    const double m = mass_of(dim, r, rho), Ip = inertia_of(dim, r, m);
    const double v0 = 1e-4, w0 = 1e-4;
    auto& p = s.particles;
    switch (sc.spring) {
      case Spring::bond_axial:
        p.fixed[1] = fix_rotation;
        p.v[1] = {v0, 0, 0};
        omega = std::sqrt(kn * sec.A / m);
        signal = [L](const Simulation& q) { return q.particles.x[1].x - L; };
        break;
      case Spring::bond_shear:
        p.fixed[1] = fix_rotation;
        p.v[1] = {0, v0, 0};
        omega = std::sqrt(ks * sec.A / m);
        signal = [](const Simulation& q) { return q.particles.x[1].y; };
        break;
      case Spring::bond_bending:
        p.fixed[1] = fix_translation;
        p.w[1] = {0, 0, w0};
        omega = std::sqrt(kn * sec.I / Ip);
        signal = [](const Simulation& q) { return q.bonds.state[0].ms.z; };
        break;
      default:  // twist
        p.fixed[1] = fix_translation;
        p.w[1] = {w0, 0, 0};
        omega = std::sqrt(ks * sec.J / Ip);
        signal = [](const Simulation& q) { return q.bonds.state[0].mn; };
        break;
    }
    // The fastest of the free modes (the held ones do not move).
    omega_max = std::max({omega, std::sqrt(kn * sec.A / m), std::sqrt(ks * sec.A / m)});
    if (sc.spring == Spring::bond_bending || sc.spring == Spring::bond_twist)
      omega_max = std::max({omega, std::sqrt(kn * sec.I / Ip), std::sqrt(ks * sec.J / Ip)});
  } else {
    const double r = 0.5, rho = 1.0, E = 1.0, kappa = 1.7, mu = 0.5;
    const double A = dim == Dim::two ? 2 * r : pi * r * r;
    const double Kn = A * E / (r / E + r / E), Ks = Kn / kappa;
    const double m = mass_of(dim, r, rho);
    const bool normal = sc.spring == Spring::contact_normal;
    const double U0 = (normal ? 1e-4 : 1e-5) * r;
    const double g = Kn * U0 / m;
    const double y_eq = 2 * r - U0;
    s.particles.add(0, {0, 0, 0}, r, rho, E, mu);
    s.particles.add(1, {0, normal ? 2 * r - 0.5 * U0 : y_eq, 0}, r, rho, E, mu);
    s.particles.fixed[0] = fix_all;
    s.particles.fixed[1] = fix_rotation;
    s.contact_params.stiffness_ratio = kappa;
    s.integrator.gravity = {0, -g, 0};
    s.neighbors = NeighborSearch(0.05 * r);
    if (normal) {
      omega = std::sqrt(Kn / m);
      signal = [y_eq](const Simulation& q) { return q.particles.x[1].y - y_eq; };
    } else {
      omega = std::sqrt((Ks - m * g / y_eq) / m);
      const double amp = 0.3 * mu * Kn * U0 / Ks;
      s.particles.v[1] = {amp * omega, 0, 0};
      signal = [](const Simulation& q) { return q.particles.x[1].x; };
    }
    omega_max = std::max(omega, std::sqrt(Kn / m));
  }
  s.initialise();
  const double dt = 0.02 / omega_max;
  s.integrator.dt = dt;
  // Zero crossings of the signal over about 8 periods.
  std::vector<double> cross;
  double prev = signal(s), t_prev = 0;
  const double T = 2 * pi / omega;
  bool slid = false;
  while (s.time < 8.2 * T) {
    s.step();
    const double now = signal(s);
    if ((prev > 0) != (now > 0) && prev != 0) cross.push_back(t_prev + (s.time - t_prev) * prev / (prev - now));
    prev = now;
    t_prev = s.time;
    if (!bond && s.contacts.fn[0] > 0 && norm(s.contacts.fs[0]) >= 0.999 * 0.5 * s.contacts.fn[0]) slid = true;
    if (!bond) {
      ASSERT_GT(s.contacts.fn[0], 0) << "the contact opened";
    }
  }
  EXPECT_FALSE(slid) << "the contact reached its Coulomb limit";
  ASSERT_GE(cross.size(), 14u);
  const double period = 2 * (cross.back() - cross.front()) / static_cast<double>(cross.size() - 1);
  const double e = report(std::string(sc.name) + " period", period, verlet_period(omega, dt), 1e-6);
  EXPECT_LT(std::abs(e), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SpringStiffness,
    ::testing::Values(StiffnessCase{"2-D contact normal", Dim::two, Spring::contact_normal},
                      StiffnessCase{"3-D contact normal", Dim::three, Spring::contact_normal},
                      StiffnessCase{"2-D contact shear", Dim::two, Spring::contact_shear},
                      StiffnessCase{"3-D contact shear", Dim::three, Spring::contact_shear},
                      StiffnessCase{"2-D bond axial", Dim::two, Spring::bond_axial},
                      StiffnessCase{"3-D bond axial", Dim::three, Spring::bond_axial},
                      StiffnessCase{"2-D bond shear", Dim::two, Spring::bond_shear},
                      StiffnessCase{"3-D bond shear", Dim::three, Spring::bond_shear},
                      StiffnessCase{"2-D bond bending", Dim::two, Spring::bond_bending},
                      StiffnessCase{"3-D bond bending", Dim::three, Spring::bond_bending},
                      StiffnessCase{"3-D bond twist", Dim::three, Spring::bond_twist}),
    [](const auto& tp) {
      std::string n = tp.param.name;
      std::string out;
      bool up = true;
      for (char ch : n) {
        if (ch == '-' || ch == ' ') {
          up = true;
          continue;
        }
        out += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(ch))) : ch;
        up = false;
      }
      return out;
    });
