// Verification of the conjugate-lattice flow mode against closed forms
// (../shared/VERIFICATION.md cases 20 and 11, issue 7).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "common/test_files.hpp"
#include "io/coupled_case.hpp"

namespace hfdem {
namespace {

std::unique_ptr<BuiltCase> load_text(const std::string& name, const std::string& yaml) {
  const auto dir = test_util::scratch("lattice", name);
  std::filesystem::create_directories(dir);
  const auto path = dir / "case.yaml";
  std::ofstream(path) << yaml;
  return load_case(path.string());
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
      auto ia = static_cast<std::size_t>(lat.lattice().edges[e].a), ib = static_cast<std::size_t>(lat.lattice().edges[e].b);
      if (sim.particles.x[ia].y < sim.particles.x[ib].y) std::swap(ia, ib);
      cut.emplace_back(ia, ib);  // (above, below)
    }
  ASSERT_GT(cut.size(), 40u);
  // Quasi-static: run until the kinetic energy has decayed.
  double ke0 = 0;
  for (int s = 0; s < 6000; ++s) {
    sim.step();
    if (s == 100) ke0 = sim.particles.kinetic_energy();
  }
  // At rest: the kinetic energy has fallen by three orders of magnitude
  // from the first wave (local damping 0.7 over ~30 wave transits).
  std::printf("sneddon kinetic energy: %.3e after the first wave, %.3e at the end\n", ke0,
              sim.particles.kinetic_energy());
  EXPECT_LT(sim.particles.kinetic_energy(), 1e-3 * ke0) << "not at rest";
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
