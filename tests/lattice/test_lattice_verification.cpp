// Verification of the conjugate-lattice flow mode against closed forms
// (../shared/VERIFICATION.md cases 20 and 11, issue 7).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>

#include "common/test_files.hpp"
#include "io/coupled_case.hpp"

namespace hfdem {
namespace {

// Index of the particle with stable id `id` (memory order may differ).
std::size_t index_of(const Particles& p, std::int64_t id) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  return p.size();
}

std::unique_ptr<BuiltCase> load_text(const std::string& name, const std::string& yaml) {
  return load_case(test_util::write_case("lattice", name, yaml).string());
}

// ---------------------------------------------------------------------------
// Case 20, Sneddon: a straight crack of half-length a in a bonded plate,
// pressure p inside, no far-field stress. In a 2-D elastic medium with
// in-plane constants (E, nu) the opening is w(x) = 4 p sqrt(a^2 - x^2) / E
// (the plane-strain form 4 (1 - nu3^2) p sqrt(a^2 - x^2) / E3 written with
// the 2-D constants E = E3 / (1 - nu3^2), nu = nu3 / (1 - nu3)).
// The plate: a hexagonal lattice of discs (spacing L = 1, radius 0.499: the
// contact springs never engage at these strains) bonded with K_n = 1, K_s =
// 0.4 per unit thickness, whose in-plane constants are E = 2 sqrt(3) K_n
// (K_n + K_s)/(3 K_n + K_s) = 1.4264, nu = 0.176 (VERIFICATION.md case 8:
// measured on this lattice by test_verification_assemblies, within 0.5 %).
// The crack is a natural fracture between two rows: it cuts the 51 bonds
// that cross it (midpoints x = 37.25 .. 62.25, every L/2), and the pores
// joined across them, 36.75 .. 62.75, are the crack's: a = 12.75 +- 0.25; the pores along it are joined by open pipes,
// the rest of the lattice is impermeable (residual aperture 0), and a well
// holds p in the crack (steady flow: the crack is at p throughout). The
// pressure acts on the crack faces through the pore-pressure forces.
// Opening: the relative normal displacement of the two discs of each cut
// bond, at the bond's midpoint x.
// Tolerance 10 % (the issue's) on the opening at |x| <= 0.8 a; expected
// errors: the crack length is defined to within half a pore (the last pore
// at each tip is half inside: +-0.25 L on a = 12.75, 2 % on w), the finite plate
// (half-width b = 50: K rises by ~sqrt(sec(pi a / 2 b)) - 1 = 1.0 %), and the
// lattice's discreteness near the tips (why |x| > 0.8 a is left out).
// ---------------------------------------------------------------------------
TEST(LatticeVerification, SneddonCrackOpening) {
  const double p = 1e-3, a = 12.75;
  const double E = 2 * std::sqrt(3.0) * 1.0 * 1.4 / 3.4;
  auto b = load_text("sneddon", R"(
name: sneddon
dimension: 2
units: normalised
particles: {packing: hex, nx: 100, ny: 116, radius: 0.5, radius_range: [0.998, 0.998]}
material:
  density: 1
  modulus: 1
  stiffness_ratio: 2.5
  bond: {modulus: 1, stiffness_ratio: 2.5, criterion: none}
damping: 0.7
time: {end_time: 1}
fluid: {viscosity: 1, density: 1}
fractures:
  aperture: 0.01
  sets:
    - type: list
      fractures:
        - {points: [[37.0, 50.296], [62.5, 50.296]]}
lattice_flow:
  residual_aperture: 0
  wells:
    - {position: [49.75, 50.296], pressure: 0.001}
)");
  Simulation& sim = b->sim;
  const LatticeFlow& lat = *b->lattice;
  // Centre of the crack and the pairs that straddle it.
  const double xc = 49.75;
  std::vector<std::pair<std::size_t, std::size_t>> cut;
  for (std::size_t e = 0; e < lat.lattice().edges.size(); ++e)
    if (lat.edge_kind(e) == 3) {
      auto ia = index_of(sim.particles, lat.lattice().edges[e].a), ib = index_of(sim.particles, lat.lattice().edges[e].b);
      if (sim.particles.x[ia].y < sim.particles.x[ib].y) std::swap(ia, ib);
      cut.emplace_back(ia, ib);  // (above, below)
    }
  ASSERT_GT(cut.size(), 40u);
  // Quasi-static: run until the opening at the centre has settled (its
  // change over the last 1,000 of 12,000 steps below 0.5 %; local damping
  // 0.7 relaxes the plate's slowest mode in ~10,000 steps: at 6,000 the
  // opening is still 1 % short and rising; from 10,000 to 24,000 it moves
  // by 3e-5 relative). SNEDDON_STEPS overrides the count.
  auto centre_opening = [&] {
    double w = 0, best = 1e300;
    for (auto [i, j] : cut) {
      const double x = std::abs(0.5 * (sim.particles.x0[i].x + sim.particles.x0[j].x) - xc);
      if (x < best) {
        best = x;
        w = sim.particles.displacement(i).y - sim.particles.displacement(j).y;
      }
    }
    return w;
  };
  double w_before = 0;
  const int steps = std::getenv("SNEDDON_STEPS") ? std::atoi(std::getenv("SNEDDON_STEPS")) : 12000;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    if (s == steps - 1001) w_before = centre_opening();
    if (s % 2000 == 1999) std::printf("sneddon step %d centre opening %.6e\n", s + 1, centre_opening());
  }
  const double settle = std::abs(centre_opening() / w_before - 1);
  std::printf("sneddon centre opening changed by %.2e over the last 1000 steps\n", settle);
  EXPECT_LT(settle, 5e-3) << "not at rest";
  std::ofstream csv(test_util::scratch("lattice", "sneddon_profile.csv"));
  csv << "x,w,w_sneddon\n";
  double worst = 0;
  int compared = 0;
  for (auto [i, j] : cut) {
    const Vec3 mid = (sim.particles.x0[i] + sim.particles.x0[j]) * 0.5;
    const double x = mid.x - xc;
    const double w = sim.particles.displacement(i).y - sim.particles.displacement(j).y;
    if (std::abs(x) > 0.8 * a) {
      csv << x << ',' << w << ',' << 4 * p * std::sqrt(std::max(0.0, a * a - x * x)) / E << '\n';
      continue;
    }
    const double w_exact = 4 * p * std::sqrt(a * a - x * x) / E;
    const double err = w / w_exact - 1;
    worst = std::max(worst, std::abs(err));
    ++compared;
    std::printf("sneddon x=%8.3f w=%.6e exact=%.6e err=%+.4f\n", x, w, w_exact, err);
    csv << x << ',' << w << ',' << w_exact << '\n';
  }
  EXPECT_GT(compared, 30);
  std::printf("sneddon worst |error| over |x| <= 0.8 a: %.4f (%d pairs)\n", worst, compared);
  EXPECT_LT(worst, 0.10);
}

}  // namespace
}  // namespace hfdem

namespace hfdem {
namespace {

// ---------------------------------------------------------------------------
// Case 19, Hubbert-Willis breakdown: a borehole of radius R in a bonded plate
// under unequal far-field stresses S_H (along y) > S_h (along x), no pore
// pressure (P_0 = 0), the hole pressurised by a slow ramp with the matrix
// impermeable (residual aperture 0: the classical non-penetrating case).
// Kirsch: the hoop stress at the wall, tension positive, is
// p - (3 S_h - S_H) at the points facing S_H (x = 0, y = +-R), so the wall
// cracks there, and the crack runs along S_H (perpendicular to S_h), when
//   p_b = 3 S_h - S_H - P_0 + T.
// T is the plate's tensile strength: bonds along x (the hoop direction at
// those points) fail at the bond stress sigma_c, i.e. at the strain
// sigma_c / E_b of the lattice (K_n = E_b, A = 2R: sigma_b = E_b eps), so
// T = E sigma_c / E_b with the lattice's E = 1.4264 E_b (case 8).
// Breakdown: the well pressure at the first bond failure after the ramp
// started. Tolerance 15 % and 15 deg (the issue's). Expected deviations: the
// lattice's strain criterion also feels the radial stress at the wall
// (eps_theta E = sigma_theta + nu p: -nu/(1+nu) = -15 % on p_b), against the
// averaging of the hoop-stress peak over the first bond (+(1 + L/2R)^2 - 1
// = +13 % for R = 8 L): the measured value says how these combine.
// ---------------------------------------------------------------------------
TEST(LatticeVerification, HubbertWillisBreakdown) {
  const double Sh = 1e-4, SH = 2e-4, sigma_c = 2e-4;
  const double E = 2 * std::sqrt(3.0) * 1.0 * 1.4 / 3.4;
  const double T = E * sigma_c / 1.0;
  const double pb_exact = 3 * Sh - SH + T;
  const double t_ramp = 300, rate = 3e-7;
  auto b = load_text("hubbert_willis", R"(
name: hubbert_willis
dimension: 2
units: normalised
particles:
  packing: hex
  nx: 70
  ny: 80
  radius: 0.5
  radius_range: [0.998, 0.998]
  hole: {centre: [35.25, 34.65], radius: 8}
material:
  density: 1
  modulus: 1
  stiffness_ratio: 2.5
  bond: {modulus: 1, stiffness_ratio: 2.5, criterion: strength, tensile_strength: 2.0e-4, shear_strength: 1.0e-2}
damping: 0.7
boundary_stress: {x: 1.0e-4, y: 2.0e-4}
time: {end_time: 1}
fluid: {viscosity: 1, density: 1}
lattice_flow:
  residual_aperture: 0
  wells:
    - {position: [35.25, 34.65], radius: 8.2, pressure: 0, pressure_rate: 3.0e-7, ramp_start: 300}
)");
  Simulation& sim = b->sim;
  const LatticeFlow& lat = *b->lattice;
  ASSERT_GT(lat.well_pores(0), 20u);  // the hole: a polygon of ~30 wall discs, ~28 triangles
  double pb = -1;
  std::size_t first = 0;
  while (sim.time < t_ramp + 2.0 * pb_exact / rate) {
    sim.step();
    if (sim.time < t_ramp) {
      ASSERT_TRUE(sim.bonds.breaks.empty()) << "a bond broke under the far-field stress alone";
      continue;
    }
    if (pb < 0 && !sim.bonds.breaks.empty()) {
      pb = lat.well_pressure(0);
      first = sim.bonds.breaks.size();
    }
    if (pb > 0) {  // until both wings have grown (5 breaks above and below the hole) or 200 breaks
      int up = 0, down = 0;
      for (const auto& br : sim.bonds.breaks) (br.position.y > 34.65 ? up : down)++;
      if ((up >= 5 && down >= 5) || sim.bonds.breaks.size() >= first + 200) break;
    }
  }
  ASSERT_GT(pb, 0) << "no breakdown";
  // Orientation of the fracture: the principal axis of the break positions
  // (both wings; the line an observer draws through the fracture), as an
  // angle in [0, 180) deg; S_H is along y (90 deg). Each wing follows one of
  // the lattice's cleavage directions (60 or 120 deg: the hexagonal lattice
  // has no bond path along y), so single breaks lie up to 30 deg off.
  std::ofstream csv(test_util::scratch("lattice", "hubbert_willis.csv"));
  csv << "x,y,mode\n";
  double sxx = 0, syy = 0, sxy = 0, mx = 0, my = 0;
  const auto& brs = sim.bonds.breaks;
  for (const auto& br : brs) {
    mx += br.position.x / static_cast<double>(brs.size());
    my += br.position.y / static_cast<double>(brs.size());
  }
  for (const auto& br : brs) {
    const double dx = br.position.x - mx, dy = br.position.y - my;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
    csv << br.position.x - 35.25 << ',' << br.position.y - 34.65 << ',' << static_cast<int>(br.mode) << '\n';
    std::printf("hubbert-willis break at (%.2f, %.2f), mode %d\n", br.position.x, br.position.y,
                static_cast<int>(br.mode));
  }
  double axis = 0.5 * std::atan2(2 * sxy, sxx - syy) * 180 / std::numbers::pi;
  if (axis < 0) axis += 180;
  const double worst_angle = std::abs(axis - 90);
  const double err = pb / pb_exact - 1;
  std::printf("hubbert-willis p_b = %.5e, 3 S_h - S_H + T = %.5e, error %+.4f; fracture axis %.1f deg (%zu breaks), "
              "%.1f deg from S_H\n", pb, pb_exact, err, axis, brs.size(), worst_angle);
  EXPECT_LT(std::abs(err), 0.15);
  EXPECT_LT(worst_angle, 15.0);
}

}  // namespace
}  // namespace hfdem

namespace hfdem {
namespace {

// ---------------------------------------------------------------------------
// Case 21, KGD in the toughness-dominated regime: fluid injected at a rate Q
// (per unit thickness) into a notch in a bonded plate drives a straight
// crack; with negligible viscosity the pressure is uniform in the crack and
//   l(t) = 0.9324 (E' Q t / K')^(2/3),   K' = 4 sqrt(2/pi) K_Ic,
// E' = E (the lattice's in-plane modulus, case 8; the plane-strain
// E/(1 - nu^2) of the issue written with 2-D constants). This is the volume
// balance Q t = 2 pi p l^2 / E' with the propagation condition p sqrt(pi l)
// = K_Ic, so it also holds from the moment a notch of half-length a0 starts
// to grow (the time origin is the start of injection).
// K_Ic of the lattice is measured first, on the same plate and notch: a
// slow pressure ramp in the notch (steady flow, impermeable matrix) until
// the first bond breaks, K_Ic = p_c sqrt(pi a0).
// The plate: a hexagonal lattice (as in the Sneddon test) with bonds of
// tensile strength 2e-4 E (shear strength high: the crack runs in tension
// along a row, the lattice direction 0 deg); the notch a0 = 6.75 d; the
// fluid: viscosity 1e-9 E t0 (pipes of aperture >= 1e-3 d carry Q with a
// pressure drop along the crack below 1e-3 of p: toughness-dominated; at
// 1e-6 the well pressure was 10 x p_c, a viscous regime), compressibility 2/E (stored volume c_f V p of the
// wet pores ~1 % of the crack volume, counted by the balance test of the
// unit suite), no leak-off (residual aperture 0).
// Tolerance 10 % on l over at least half a decade of time (the issue's).
// Expected errors: the crack length is known to half a pore at each tip
// (+-0.25 d on l >= 7 d: 4 % on l), it grows a bond at a time (steps of
// 0.5 d), the finite plate (l / b <= 0.34: K up ~4 %, l up ~3 %), and the
// lattice's K_Ic may depend on the crack length (a size effect the test
// measures rather than assumes away).
// ---------------------------------------------------------------------------
const char* kPlate = R"(
name: kgd
dimension: 2
units: normalised
particles: {packing: hex, nx: 100, ny: 116, radius: 0.5, radius_range: [0.998, 0.998]}
material:
  density: 1
  modulus: 1
  stiffness_ratio: 2.5
  bond: {modulus: 1, stiffness_ratio: 2.5, criterion: strength, tensile_strength: 2.0e-4, shear_strength: 1.0e-2}
damping: 0.7
time: {end_time: 1}
fluid: {viscosity: 1.0e-9, density: 1}
fractures:
  aperture: 0.001
  sets:
    - type: list
      fractures:
        - {points: [[43.0, 50.296], [56.5, 50.296]]}
)";

// Half-length of the crack: the extent along x of the cut and broken bonds
// (midpoints every 0.5 d) plus the half pore beyond each end (as for a0).
double crack_half_length(const BuiltCase& b) {
  const LatticeFlow& lat = *b.lattice;
  const Particles& p = b.sim.particles;
  double lo = 1e300, hi = -1e300;
  for (std::size_t e = 0; e < lat.lattice().edges.size(); ++e) {
    if (lat.edge_kind(e) < 2) continue;
    const double x = 0.5 * (p.x0[index_of(p, lat.lattice().edges[e].a)].x + p.x0[index_of(p, lat.lattice().edges[e].b)].x);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return 0.5 * (hi - lo) + 0.25;
}

TEST(LatticeVerification, KgdToughnessDominatedLength) {
  const double E = 2 * std::sqrt(3.0) * 1.0 * 1.4 / 3.4;
  const double a0 = 6.75;
  // 1. K_Ic from a slow ramp.
  double Kic = 0;
  {
    auto b = load_text("kgd_toughness", std::string(kPlate) + R"(
lattice_flow:
  residual_aperture: 0
  wells: [{position: [49.75, 50.296], pressure: 0, pressure_rate: 3.0e-8}]
)");
    ASSERT_NEAR(crack_half_length(*b), a0, 1e-9);
    while (b->sim.bonds.breaks.empty() && b->sim.time < 2e4) b->sim.step();
    ASSERT_FALSE(b->sim.bonds.breaks.empty()) << "the notch never grew";
    const double pc = b->lattice->well_pressure(0);
    Kic = pc * std::sqrt(std::numbers::pi * a0);
    std::printf("kgd toughness: p_c = %.5e at t = %.1f, K_Ic = %.5e\n", pc, b->sim.time, Kic);
  }
  // 2. Injection at a constant rate.
  const double Q = 2e-5;
  const double Kp = 4 * std::sqrt(2 / std::numbers::pi) * Kic;
  auto b = load_text("kgd", std::string(kPlate) + R"(
lattice_flow:
  residual_aperture: 0
  compressibility: 2
  wells: [{position: [49.75, 50.296], rate: 2.0e-5}]
)");
  std::ofstream csv(test_util::scratch("lattice", "kgd_length.csv"));
  csv << "t,l,l_kgd,p,p_kgd\n";
  double t_first = -1, t_last = -1, worst = 0;
  int n = 0;
  while (b->sim.time < 6000) {
    for (int s = 0; s < 50; ++s) b->sim.step();
    const double t = b->sim.time, l = crack_half_length(*b);
    const double l_kgd = 0.9324 * std::pow(E * Q * t / Kp, 2.0 / 3.0);
    const double p_kgd = 0.1831 * std::cbrt(std::pow(Kp, 4) / (E * Q * t));
    csv << t << ',' << l << ',' << l_kgd << ',' << b->lattice->well_pressure(0) << ',' << p_kgd << '\n';
    if (l > a0 + 0.5) {  // the crack has grown: compare
      if (t_first < 0) t_first = t;
      t_last = t;
      worst = std::max(worst, std::abs(l / l_kgd - 1));
      if (++n % 20 == 0) std::printf("kgd t = %7.1f l = %6.2f l_kgd = %6.2f  p = %.4e\n", t, l, l_kgd,
                                      b->lattice->well_pressure(0));
    }
    if (l > 17) break;
  }
  ASSERT_GT(t_first, 0) << "the crack never grew";
  std::printf("kgd: compared over t = %.1f .. %.1f (%.2f decades), worst |l / l_kgd - 1| = %.4f\n", t_first,
              t_last, std::log10(t_last / t_first), worst);
  EXPECT_GE(std::log10(t_last / t_first), 0.5);
  EXPECT_LT(worst, 0.10);
}

}  // namespace
}  // namespace hfdem
