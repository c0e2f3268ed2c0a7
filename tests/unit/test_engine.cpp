// Unit tests of the engine's pieces against closed-form numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contact/micro_params.hpp"
#include "particles/packing.hpp"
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
