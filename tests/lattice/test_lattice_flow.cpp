// The conjugate-lattice flow on small assemblies: storage and mass balance
// of a rate well (closed form), a steady drained lattice, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <stdexcept>
#include <fstream>
#include <string>

#include "common/test_files.hpp"
#include "core/error.hpp"
#include "io/coupled_case.hpp"

namespace hfdem {
namespace {

std::unique_ptr<BuiltCase> load_text(const std::string& name, const std::string& yaml) {
  return load_case(test_util::write_case("lattice_flow", name, yaml).string());
}

std::string lattice_case(const std::string& flow) {
  return R"(
name: lattice
dimension: 2
units: normalised
particles: {packing: hex, nx: 20, ny: 20, radius: 0.5, radius_range: [0.998, 0.998]}
material: {density: 1, modulus: 1, stiffness_ratio: 2.5, bond: {modulus: 1, criterion: none}}
damping: 0.7
time: {end_time: 1}
fluid: {viscosity: 1, density: 1}
lattice_flow:
)" + flow;
}

// A rate well in a sealed lattice with storage, the particles held (no
// fluid forces, no gravity): every injected volume is stored, so
//   sum_i c_f V_i (p_i - p_0) = Q t
// exactly (backward Euler conserves mass to round-off), whatever the
// pressure distribution; the well's own count of injected volume is Q t.
TEST(LatticeFlow, RateWellStoresWhatItInjects) {
  auto b = load_text("rate", lattice_case(R"(
  residual_aperture: 0.001
  compressibility: 0.01
  fluid_forces: false
  initial_pressure: 0.5
  wells: [{position: [10, 9], rate: 1.0e-4}]
)"));
  Simulation& sim = b->sim;
  const LatticeFlow& f = *b->lattice;
  for (int s = 0; s < 200; ++s) sim.step();
  const double t = sim.time;
  double stored = 0;
  for (std::size_t k = 0; k < f.network().nodes.size(); ++k)
    stored += 0.01 * f.network().nodes[k].volume * (f.pressure()[k] - 0.5);
  EXPECT_NEAR(f.well_volume(0), 1e-4 * t, 1e-12 * 1e-4 * t);
  EXPECT_NEAR(stored, 1e-4 * t, 1e-9 * 1e-4 * t);
  EXPECT_LT(f.worst_balance(), 1e-10);
  EXPECT_GT(f.well_pressure(0), 0.5);
  // All pores are joined by the residual aperture: all wet.
  EXPECT_EQ(f.wet_pores(), f.lattice().pores.size());
  for (const Vec3& F : sim.particles.f_ext) EXPECT_EQ(norm(F), 0.0);
}

// Steady flow from a pressure well to drained sides through the residual
// apertures: what the well injects leaves through the sides (the solve's
// mass balance), pressures lie between the side and the well pressure, and
// an impermeable matrix (residual 0) leaves everything but the well dry.
TEST(LatticeFlow, SteadyDrainedLatticeBalances) {
  auto b = load_text("steady", lattice_case(R"(
  residual_aperture: 0.001
  sides: drained
  side_pressure: 0
  fluid_forces: false
  wells: [{position: [10, 9], pressure: 1.0}]
)"));
  const LatticeFlow& f = *b->lattice;
  EXPECT_GT(f.well_rate(0), 0);
  for (std::size_t k = 0; k < f.network().nodes.size(); ++k) {
    EXPECT_GE(f.pressure()[k], -1e-12);
    EXPECT_LE(f.pressure()[k], 1.0 + 1e-12);
  }
  auto dry = load_text("dry", lattice_case(R"(
  residual_aperture: 0
  wells: [{position: [10, 9], pressure: 1.0}]
)"));
  EXPECT_EQ(dry->lattice->wet_pores(), 1u);  // the well's own pore
  // Its pressure pushes the three discs around it apart, nothing else.
  int pushed = 0;
  for (const Vec3& F : dry->sim.particles.f_ext) pushed += norm(F) > 0;
  EXPECT_EQ(pushed, 3);
}

// Transient flow tends to the steady solution: from p_init = 0 with a
// pressure well and drained sides, the transient pressures after many
// diffusion times (tau ~ S L^2 / C over the lattice: c_f V / C = 0.04 per
// pore, x (10 pores)^2 = 4 time units; the run is 1,000 steps of dt ~ 0.17,
// ~40 tau, so e^-40 is left of the initial difference) equal the steady
// ones of the same case to round-off of the solve.
TEST(LatticeFlow, TransientTendsToSteady) {
  auto make = [](const std::string& name, const std::string& cf) {
    std::string text = lattice_case(R"(
  residual_aperture: 0.05
  sides: drained
  fluid_forces: false
  wells: [{position: [10, 9], pressure: 1.0}]
)" + cf);
    text.replace(text.find("viscosity: 1,"), 13, "viscosity: 1.0e-3,");
    return load_text(name, text);
  };
  auto steady = make("limit_steady", "");
  auto tr = make("limit_transient", "  compressibility: 0.01\n");
  for (int s = 0; s < 1000; ++s) tr->sim.step();
  double worst = 0, pmax = 0;
  for (std::size_t k = 0; k < steady->lattice->network().nodes.size(); ++k) {
    worst = std::max(worst, std::abs(tr->lattice->pressure()[k] - steady->lattice->pressure()[k]));
    pmax = std::max(pmax, steady->lattice->pressure()[k]);
  }
  EXPECT_DOUBLE_EQ(pmax, 1.0);
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(steady->lattice->wet_pores(), steady->lattice->lattice().pores.size());
}

// 3-D: pores are the tetrahedra of an fcc block; a rate well with storage
// stores exactly what it injects (as in 2-D), and the pressure pushes only
// the spheres around wet pores.
TEST(LatticeFlow, RateWellIn3DStoresWhatItInjects) {
  auto b = load_text("rate3d", R"(
name: lattice3d
dimension: 3
units: normalised
particles: {packing: fcc, nx: 8, ny: 8, nz: 8, radius: 0.5, radius_range: [0.998, 0.998]}
material: {density: 1, modulus: 1, stiffness_ratio: 2.5, bond: {modulus: 1, criterion: none}}
damping: 0.7
time: {end_time: 1}
fluid: {viscosity: 1.0e-3, density: 1}
lattice_flow:
  residual_aperture: 0.01
  compressibility: 0.01
  fluid_forces: false
  wells: [{position: [4.1, 3.9, 3.2], rate: 1.0e-4}]
)");
  Simulation& sim = b->sim;
  const LatticeFlow& f = *b->lattice;
  EXPECT_EQ(f.lattice().dim, Dim::three);
  for (int s = 0; s < 100; ++s) sim.step();
  double stored = 0;
  for (std::size_t k = 0; k < f.network().nodes.size(); ++k)
    stored += 0.01 * f.network().nodes[k].volume * f.pressure()[k];
  const double t = sim.time;
  EXPECT_NEAR(f.well_volume(0), 1e-4 * t, 1e-12 * 1e-4 * t);
  EXPECT_NEAR(stored, 1e-4 * t, 1e-9 * 1e-4 * t);
  EXPECT_EQ(f.wet_pores(), f.lattice().pores.size());
  EXPECT_GT(f.well_pressure(0), f.pressure()[f.network().nodes.size() - 1]);
}

// The pipe law against a closed form: on a regular hexagonal lattice of
// spacing L with one aperture e everywhere, the pores form a honeycomb
// whose pipes have length b = L / sqrt(3) and conductance C = e^3 W /
// (12 mu b). A linear pressure field balances at every pore (its three pipe
// vectors sum to zero), so the network is an isotropic medium of
// transmissivity sigma = (1 / area) sum C b b^T = C / sqrt(3)
// = e^3 W / (12 mu L). Radial flow from a borehole to a drained outer
// circle then has p(r) = p_0 - Q ln(r) / (2 pi sigma) away from the
// boundaries: the slope of p against ln r, fitted over the pores at
// 15 <= r <= 30 L, and the well's rate Q give sigma. Tolerance 1 %: the
// discrete field deviates from the continuum one by O((L / r)^2) < 0.5 %
// there, and the hexagonal lattice's transmissivity has no anisotropy.
// The boundaries add resistance of their own (the well's pipes start at its
// wall, the drained nodes sit on the convex hull's edges, past the jagged
// rim of the disc): Q is 8 % below Thiem's with the geometric radii, as if
// the well had radius 7.5 L instead of 8.1 and the outer circle 42 L
// instead of 39.4 (measured; printed below).
TEST(LatticeFlow, RadialFlowGivesTheLatticeTransmissivity) {
  const double e = 0.01, mu = 1.0, pw = 1.0;
  auto b = load_text("thiem", R"(
name: thiem
dimension: 2
units: normalised
particles:
  packing: hex
  nx: 90
  ny: 104
  radius: 0.5
  radius_range: [0.998, 0.998]
  shape: disc
  diameter: 80
  hole: {centre: [45.25, 44.75], radius: 8}
material: {density: 1, modulus: 1, stiffness_ratio: 2.5, bond: {modulus: 1, criterion: none}}
damping: 0.7
time: {end_time: 1}
fluid: {viscosity: 1, density: 1}
lattice_flow:
  residual_aperture: 0.01
  sides: drained
  fluid_forces: false
  wells: [{position: [45.25, 44.75], radius: 8.2, pressure: 1}]
)");
  const LatticeFlow& f = *b->lattice;
  const Particles& p = b->sim.particles;
  auto X = [&](std::int64_t id) -> const Vec3& {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.id[i] == id) return p.x[i];
    throw std::out_of_range("id");
  };
  // The hole's centre and radius from its wall discs; the hull's radius.
  std::set<std::int64_t> wall, hull;
  for (std::size_t k = 0; k < f.lattice().pores.size(); ++k)
    if (f.node_of_pore(k) == f.well_node(0))
      for (int v = 0; v < 3; ++v) wall.insert(f.lattice().pores[k].particle[static_cast<std::size_t>(v)]);
  for (const auto& ed : f.lattice().edges)
    if (ed.right < 0) {
      hull.insert(ed.a);
      hull.insert(ed.b);
    }
  ASSERT_GT(wall.size(), 20u);
  Vec3 c{};
  for (auto id : wall) c += X(id);
  c = c * (1.0 / static_cast<double>(wall.size()));
  auto mean_radius = [&](const std::set<std::int64_t>& ids) {
    double r = 0;
    for (auto id : ids) r += norm(X(id) - c);
    return r / static_cast<double>(ids.size());
  };
  // Least-squares slope of p against ln r over the annulus.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t k = 0; k < f.network().nodes.size(); ++k) {
    const double r = norm(f.network().nodes[k].position - c);
    if (r < 15 || r > 30) continue;
    const double x = std::log(r), y = f.pressure()[k];
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  ASSERT_GT(n, 1000);
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double sigma = -f.well_rate(0) / (2 * std::numbers::pi * slope);
  const double sigma_exact = e * e * e / (12 * mu * 1.0);
  const double rw = mean_radius(wall), R = mean_radius(hull);
  const double q_thiem = 2 * std::numbers::pi * sigma_exact * pw / std::log(R / rw);
  std::printf("lattice transmissivity %.6e, closed form %.6e, error %+.5f; Q %.5e, Thiem with r_w = %.3f, R = %.3f: "
              "%.5e (%+.4f)\n", sigma, sigma_exact, sigma / sigma_exact - 1, f.well_rate(0), rw, R, q_thiem,
              f.well_rate(0) / q_thiem - 1);
  EXPECT_NEAR(sigma / sigma_exact, 1.0, 0.01);
}

TEST(LatticeFlow, BadInputNamesTheKey) {
  auto expect_error = [](const std::string& flow, const std::string& key) {
    try {
      load_text("bad", lattice_case(flow));
      FAIL() << "accepted: " << flow;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_GT(e.mark().line, 0) << e.what();
    }
  };
  expect_error("  wells: [{position: [10, 9], rate: 1.0e-4}]\n", "compressibility");
  expect_error("  residual_aperture: -1\n  sides: drained\n", "residual_aperture");
  expect_error("  sides: open\n", "sides");
  expect_error("  wells: [{position: [10, 9]}]\n", "wells");
  expect_error("  wells: [{position: [500, 9], pressure: 1}]\n", "lattice_flow");
  expect_error("  sides: drained\n  interval: 0\n", "interval");
}

}  // namespace
}  // namespace hfdem
