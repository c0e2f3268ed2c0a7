// Porosity and pressure interpolation of the coupling, against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rng.hpp"
#include "coupling/porosity.hpp"
#include "coupling/pressure_field.hpp"

using namespace hfdem;

namespace {
// Area of the circular segment cut off at distance d from the centre.
double segment_area(double r, double d) { return r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d); }
}  // namespace

TEST(DiscRectangleOverlap, ClosedFormCuts) {
  // The quadrature is split at the kinks, so each piece is smooth and the
  // 8-point Gauss rule is exact to ~1e-13 for these trigonometric integrands.
  const double r = 0.7, pi = std::numbers::pi;
  const Vec3 c{1.0, 2.0, 0};
  EXPECT_NEAR(disc_rectangle_overlap(c, r, -5, 5, -5, 5), pi * r * r, 1e-12);
  EXPECT_NEAR(disc_rectangle_overlap(c, r, 1.0, 5, -5, 5), 0.5 * pi * r * r, 1e-12);
  EXPECT_NEAR(disc_rectangle_overlap(c, r, 1.0, 5, 2.0, 5), 0.25 * pi * r * r, 1e-12);
  EXPECT_NEAR(disc_rectangle_overlap(c, r, 1.3, 5, -5, 5), segment_area(r, 0.3), 1e-12);
  EXPECT_NEAR(disc_rectangle_overlap(c, r, -5, 5, -5, 2.0 - 0.45), segment_area(r, 0.45), 1e-12);
  // A strip through the middle: disc minus two segments.
  EXPECT_NEAR(disc_rectangle_overlap(c, r, 0.8, 1.1, -5, 5), pi * r * r - segment_area(r, 0.2) - segment_area(r, 0.1),
              1e-12);
  EXPECT_EQ(disc_rectangle_overlap(c, r, 2.0, 3.0, -5, 5), 0.0);
}

TEST(DiscRectangleOverlap, AgreesWithNumericalIntegrationOnRandomCases) {
  // Midpoint rule over x in [max(x0, c.x - r), min(x1, c.x + r)] of the
  // clipped chord length, 200000 panels: its error (dominated by the
  // square-root ends and the kinks) is below 1e-8 of pi r^2.
  Rng rng(11);
  for (int t = 0; t < 200; ++t) {
    const double r = rng.uniform(0.2, 1.0);
    const Vec3 c{rng.uniform(-1, 1), rng.uniform(-1, 1), 0};
    double x0 = rng.uniform(-1.5, 1.5), x1 = x0 + rng.uniform(0.01, 2), y0 = rng.uniform(-1.5, 1.5),
           y1 = y0 + rng.uniform(0.01, 2);
    const int n = 200000;
    const double a = std::max(x0, c.x - r), b = std::min(x1, c.x + r);
    double sum = 0, dx = (b - a) / n;
    for (int k = 0; k < n && b > a; ++k) {
      double x = a + (k + 0.5) * dx;
      double s = std::sqrt(std::max(0.0, r * r - (x - c.x) * (x - c.x)));
      sum += std::max(0.0, std::min(c.y + s, y1) - std::max(c.y - s, y0)) * dx;
    }
    EXPECT_NEAR(disc_rectangle_overlap(c, r, x0, x1, y0, y1), sum, 1e-6 * std::numbers::pi * r * r) << t;
  }
}

TEST(LocalPorosity, SquareLatticeIsOneMinusPiOverFour) {
  // Discs of radius R on a square grid of spacing 2R: solid fraction pi/4 in
  // any window made of whole lattice cells, whatever particles it cuts.
  Particles p;
  p.dim = Dim::two;
  const double R = 0.5;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) p.add(j * 20 + i, {2 * R * i, 2 * R * j, 0}, R, 1, 1, 0);
  // Windows of 4 x 4 cells centred on a particle and on a cell corner.
  PorosityProbe probe({{9.0, 9.0, 0}, {9.5, 9.5, 0}}, 4.0);
  std::vector<double> phi;
  probe.evaluate(p, phi);
  ASSERT_EQ(phi.size(), 2u);
  EXPECT_NEAR(phi[0], 1 - std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(phi[1], 1 - std::numbers::pi / 4, 1e-12);
}

TEST(PressureStencils, ReproduceLinearFieldExactly) {
  // A least-squares linear fit is exact for a linear field, on any node set.
  Rng rng(5);
  std::vector<Vec3> nodes;
  for (int k = 0; k < 400; ++k) nodes.push_back({rng.uniform(0, 20), rng.uniform(0, 20), 0});
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i <= 10; ++i) nodes.push_back({2.0 * i, 2.0 * j, 0});
  std::vector<std::uint8_t> valid(nodes.size(), 1);
  std::vector<double> p(nodes.size());
  auto field = [](const Vec3& x) { return 3.0 + 2.0 * x.x - 5.0 * x.y; };
  for (std::size_t k = 0; k < nodes.size(); ++k) p[k] = field(nodes[k]);
  std::vector<Vec3> pts;
  for (int k = 0; k < 200; ++k) pts.push_back({rng.uniform(0.5, 19.5), rng.uniform(0.5, 19.5), 0});
  PressureStencils st;
  st.build(pts, nodes, valid, 2.5);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_TRUE(st.has(i));
    EXPECT_NEAR(st.value(i, p), field(pts[i]), 1e-10);
    Vec3 g = st.gradient(i, p);
    EXPECT_NEAR(g.x, 2.0, 1e-10);
    EXPECT_NEAR(g.y, -5.0, 1e-10);
  }
}

TEST(PressureStencils, SkipsInvalidNodesAndCollinearSets) {
  // Only the nodes of one line are valid near the point: the radius grows
  // until a non-collinear set is found.
  std::vector<Vec3> nodes = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 5, 0}, {9, 9, 0}};
  std::vector<std::uint8_t> valid = {1, 1, 1, 1, 0};
  std::vector<double> p = {0, 1, 2, 10, 1e9};  // p = x + 2 y on the valid nodes
  PressureStencils st;
  std::vector<Vec3> pts = {{1, 0.5, 0}};
  st.build(pts, nodes, valid, 1.5);
  ASSERT_TRUE(st.has(0));
  EXPECT_NEAR(st.value(0, p), 2.0, 1e-12);
  EXPECT_NEAR(st.gradient(0, p).y, 2.0, 1e-12);
}
