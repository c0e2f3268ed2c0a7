// Fracture geometry, the bond-cutting predicate, generators and CSV input.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "fractures/fracture.hpp"
#include "fractures/generators.hpp"

using namespace hfdem;

namespace {
constexpr double kPi = 3.14159265358979323846;
const DomainBox kBox{{0, 0, 0}, {100, 100, 0}};
}  // namespace

TEST(SegmentGeometry, IntersectionAndClipping) {
  const auto x = intersect_segments_xy({0, 0, 0}, {2, 2, 0}, {0, 2, 0}, {2, 0, 0});
  ASSERT_TRUE(x);
  EXPECT_NEAR(x->t, 0.5, 1e-15);
  EXPECT_NEAR(x->point.x, 1.0, 1e-15);
  EXPECT_FALSE(intersect_segments_xy({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}));  // parallel
  EXPECT_FALSE(intersect_segments_xy({0, 0, 0}, {1, 0, 0}, {2, -1, 0}, {2, 1, 0}));  // beyond the end
  const auto c = clip_segment_xy({-10, 50, 0}, {50, 50, 0}, kBox);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->t0, 10.0 / 60.0, 1e-15);
  EXPECT_EQ(c->side0, side_xmin);
  EXPECT_EQ(c->t1, 1.0);
  EXPECT_FALSE(clip_segment_xy({-10, -10, 0}, {-1, 50, 0}, kBox));
}

TEST(FractureSet, CrossesAStraightFracture) {
  // A vertical fracture x = 5 from y = 0 to 10.
  const FractureSet set({straight_fracture({5, 0, 0}, {5, 10, 0}, 0.1)});
  EXPECT_TRUE(set.crosses({4, 5, 0}, {6, 5, 0}));
  EXPECT_TRUE(set.crosses({6, 5, 0}, {4, 6, 0}));      // either direction, oblique
  EXPECT_FALSE(set.crosses({4, 5, 0}, {4.9, 5, 0}));   // stops short
  EXPECT_FALSE(set.crosses({4, 11, 0}, {6, 11, 0}));   // passes beyond the tip
  EXPECT_TRUE(set.crosses({4, 10, 0}, {6, 10, 0}));    // through the tip: the fracture is closed
  EXPECT_FALSE(set.crosses({5, 2, 0}, {5, 8, 0}));     // along the fracture
  // A centre exactly on the fracture counts as lying on its left (x < 5 for
  // the direction (0,1)): one of the two bonds from it is cut, not both.
  const bool left = set.crosses({5, 5, 0}, {4, 5, 0}), right = set.crosses({5, 5, 0}, {6, 5, 0});
  EXPECT_NE(left, right);
}

TEST(FractureSet, CrossesAPolylineAndFindsWhichFracture) {
  Fracture2D f;
  f.points = {{0, 0, 0}, {10, 10, 0}, {20, 0, 0}};
  f.aperture = 1;
  const FractureSet set({straight_fracture({50, 0, 0}, {50, 100, 0}, 1), f});
  EXPECT_EQ(set.crossed_2d({14, 2, 0}, {16, 3, 0}), -1);  // under the second edge (x + y < 20)
  EXPECT_EQ(set.crossed_2d({14, 4, 0}, {16, 8, 0}), 1);   // through it
  EXPECT_EQ(set.crossed_2d({49, 70, 0}, {51, 70, 0}), 0);
}

TEST(FractureSet, BinnedQueryAgreesWithBruteForce) {
  // 400 random fractures and 5000 random short bonds: the binned predicate
  // must give exactly the brute-force answer (it only prunes candidates).
  StochasticSetSpec s;
  s.orientation = {OrientationLaw::uniform, 0, 0, 0};
  s.length = {LengthLaw::power_law, 0, 2.5, 2.0, 40.0, 0, 0};
  s.density = 0.04;
  s.aperture = 1;
  s.seed = 7;
  const auto fr = stochastic_set(s, kBox);
  ASSERT_GT(fr.size(), 300u);
  const FractureSet set(fr);
  Rng rng(11);
  int hits = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec3 a{rng.uniform(-5, 105), rng.uniform(-5, 105), 0};
    const double th = rng.uniform(0, 2 * kPi);
    const Vec3 b = a + Vec3{std::cos(th), std::sin(th), 0} * rng.uniform(0.1, 3.0);
    bool brute = false;
    for (const auto& f : fr) brute = brute || segment_crosses_edge_xy(a, b, f.points[0], f.points[1]);
    ASSERT_EQ(set.crosses(a, b), brute) << k;
    hits += brute;
  }
  EXPECT_GT(hits, 100);  // the test exercises both answers
}

TEST(Fracture3D, DiscAndRectangleCrossings) {
  const auto disc = Fracture3D::disc({0, 0, 0}, {0, 0, 2}, 1.0, 0.01);
  EXPECT_NEAR(norm(disc.normal), 1.0, 1e-15);
  const auto hit = disc.segment_crossing({0.5, 0, -1}, {0.5, 0, 1});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->z, 0.0, 1e-15);
  EXPECT_FALSE(disc.segment_crossing({1.5, 0, -1}, {1.5, 0, 1}));  // outside the radius
  EXPECT_FALSE(disc.segment_crossing({0.5, 0, 0.1}, {0.5, 0, 1}));  // same side
  const auto rect = Fracture3D::rectangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 4.0, 2.0, 0.01);
  EXPECT_TRUE(rect.segment_crossing({-1, 1.9, 0}, {1, 1.9, 0}));   // |v| <= 2 along axis_u = y
  EXPECT_FALSE(rect.segment_crossing({-1, 2.1, 0}, {1, 2.1, 0}));
  EXPECT_TRUE(rect.segment_crossing({-1, 0, 0.9}, {1, 0, 0.9}));
  EXPECT_FALSE(rect.segment_crossing({-1, 0, 1.1}, {1, 0, 1.1}));
  EXPECT_NEAR(rect.area(), 8.0, 1e-15);
  const auto [lo, hi] = disc.bounds();
  EXPECT_NEAR(hi.x - lo.x, 2.0, 1e-15);
  EXPECT_NEAR(hi.z - lo.z, 0.0, 1e-15);
  const FractureSet set({}, {disc, rect});
  EXPECT_TRUE(set.crosses({0.5, 0.5, -1}, {0.5, 0.5, 1}));
  EXPECT_EQ(set.crossed_3d({-1, 1.9, 0.5}, {1, 1.9, 0.5}), 1);
  EXPECT_FALSE(set.crosses({5, 5, -1}, {5, 5, 1}));
}

TEST(Fracture3D, IntersectionTraceOfTwoDiscs) {
  // Unit disc in z = 0 and a disc of radius 1 in x = 0.5 centred at (0.5,0,0):
  // the planes meet on the line x = 0.5, z = 0. Inside the first disc
  // |y| <= sqrt(1 - 0.25) = 0.866; inside the second |y| <= 1: trace length 1.732.
  const auto f = Fracture3D::disc({0, 0, 0}, {0, 0, 1}, 1.0, 0.01);
  const auto g = Fracture3D::disc({0.5, 0, 0}, {1, 0, 0}, 1.0, 0.01);
  const auto t = intersection_trace(f, g);
  ASSERT_TRUE(t);
  EXPECT_NEAR(norm(t->first - t->second), 2 * std::sqrt(0.75), 1e-12);
  EXPECT_NEAR(t->first.x, 0.5, 1e-12);
  EXPECT_NEAR(t->first.z, 0.0, 1e-12);
  EXPECT_FALSE(intersection_trace(f, Fracture3D::disc({0, 0, 1}, {0, 0, 1}, 1, 0.01)));  // parallel
  EXPECT_FALSE(intersection_trace(f, Fracture3D::disc({3, 0, 0}, {1, 0, 0}, 1, 0.01)));  // apart
  // A rectangle across the disc: x = 0 plane, |y| <= 0.25 -> trace of length 0.5.
  const auto r = Fracture3D::rectangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0.5, 4.0, 0.01);
  const auto tr = intersection_trace(f, r);
  ASSERT_TRUE(tr);
  EXPECT_NEAR(norm(tr->first - tr->second), 0.5, 1e-12);
}

TEST(RegularSet, OrthogonalSetsAtKnownPositions) {
  RegularSetSpec h{0.0, 10.0, 5.0, 0.5, 0, std::nullopt};
  RegularSetSpec v{90.0, 10.0, 5.0, 0.5, 1, std::nullopt};
  const auto hs = regular_set(h, kBox), vs = regular_set(v, kBox);
  ASSERT_EQ(hs.size(), 10u);
  ASSERT_EQ(vs.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(hs[k].points[0].y, 5.0 + 10.0 * k, 1e-12);
    EXPECT_NEAR(hs[k].length(), 100.0, 1e-12);
    EXPECT_NEAR(vs[k].points[0].x, 5.0 + 10.0 * k, 1e-12);
    EXPECT_EQ(vs[k].set, 1);
  }
  // A 45-degree set: lines x - y = c every 10*sqrt(2)/... spacing measured
  // along the normal; each is clipped to the box, none outside it.
  const auto d = regular_set({45.0, 10.0, 5.0, 0.5, 2, std::nullopt}, kBox);
  EXPECT_EQ(d.size(), static_cast<std::size_t>(std::floor((100 * std::sqrt(2.0) - 5) / 10) + 1));
  for (const auto& f : d) {
    EXPECT_NEAR(std::abs(f.points[1].y - f.points[0].y), std::abs(f.points[1].x - f.points[0].x), 1e-9);
    EXPECT_TRUE(kBox.contains_xy(f.points[0], 1e-9) && kBox.contains_xy(f.points[1], 1e-9));
  }
}

TEST(StochasticSet, ReproducibleWithASeed) {
  StochasticSetSpec s;
  s.orientation = {OrientationLaw::von_mises, 30.0, 5.0, 0};
  s.length = {LengthLaw::log_normal, 0, 0, 0, 0, 8.0, 3.0};
  s.density = 0.02;
  s.aperture = 0.1;
  s.seed = 123;
  const auto a = stochastic_set(s, kBox), b = stochastic_set(s, kBox);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].points, b[i].points);
  s.seed = 124;
  const auto c = stochastic_set(s, kBox);
  EXPECT_TRUE(c.size() != a.size() || c[0].points != a[0].points);
}

TEST(StochasticSet, DensityOrientationAndLengthStatistics) {
  // One large realisation; each statistic is compared with its expectation
  // within 4 standard errors (a correct generator fails this with
  // probability ~6e-5 per statistic; the seed is fixed, so the test is
  // deterministic, and a biased law shifts it by many standard errors).
  const DomainBox box{{0, 0, 0}, {1000, 1000, 0}};
  StochasticSetSpec s;
  s.orientation = {OrientationLaw::von_mises, 60.0, 4.0, 0};
  s.length = {LengthLaw::power_law, 0, 2.5, 1.0, 50.0, 0, 0};
  s.measure = DensityMeasure::p21;
  s.density = 0.05;  // length per unit area
  s.aperture = 0.1;
  s.seed = 2024;
  const auto fr = stochastic_set(s, box);
  // N ~ Poisson(P21 A / E[l]).
  const double lambda = 0.05 * 1e6 / mean_length(s.length);
  EXPECT_NEAR(static_cast<double>(fr.size()), lambda, 4 * std::sqrt(lambda));
  const double n = static_cast<double>(fr.size());
  // Orientation: E[cos(theta - mu)] = I1(kappa)/I0(kappa), Var = (1 + E[cos 2(th-mu)])/2 - E^2,
  // E[cos 2(th-mu)] = I2/I0.
  double c1 = 0, len = 0, len2 = 0;
  for (const auto& f : fr) {
    const Vec3 d = f.points[1] - f.points[0];
    c1 += std::cos(std::atan2(d.y, d.x) - 60.0 * kPi / 180.0);
    const double l = norm(d);
    len += l;
    len2 += l * l;
  }
  const double m1 = std::cyl_bessel_i(1.0, 4.0) / std::cyl_bessel_i(0.0, 4.0);
  const double m2 = std::cyl_bessel_i(2.0, 4.0) / std::cyl_bessel_i(0.0, 4.0);
  EXPECT_NEAR(c1 / n, m1, 4 * std::sqrt(((1 + m2) / 2 - m1 * m1) / n));
  // Length: sample mean within 4 sample standard errors of E[l].
  const double mean = len / n, sd = std::sqrt(len2 / n - mean * mean);
  EXPECT_NEAR(mean, mean_length(s.length), 4 * sd / std::sqrt(n));
  // Centres uniform: the mean centre is the box centre within 4 sigma (sigma = 1000/sqrt(12 n)).
  double cx = 0;
  for (const auto& f : fr) cx += 0.5 * (f.points[0].x + f.points[1].x);
  EXPECT_NEAR(cx / n, 500.0, 4 * 1000 / std::sqrt(12 * n));
}

TEST(StochasticSet, SamplersMatchClosedForms) {
  // Power-law mean in closed form against numerical quadrature of l f(l).
  const LengthSpec p{LengthLaw::power_law, 0, 2.5, 1.0, 50.0, 0, 0};
  double num = 0, den = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double l = 1.0 + 49.0 * (k + 0.5) / n;
    num += l * std::pow(l, -2.5);
    den += std::pow(l, -2.5);
  }
  EXPECT_NEAR(mean_length(p), num / den, 1e-6 * num / den);  // midpoint rule, h^2 error ~1e-8
  // Log-normal parameterised by the mean and sd of l itself.
  Rng rng(5);
  const LengthSpec ln{LengthLaw::log_normal, 0, 0, 0, 0, 10.0, 4.0};
  double s = 0, s2 = 0;
  const int m = 100000;
  for (int k = 0; k < m; ++k) {
    const double l = sample_length(rng, ln);
    s += l;
    s2 += l * l;
  }
  EXPECT_NEAR(s / m, 10.0, 4 * 4.0 / std::sqrt(m));
  EXPECT_NEAR(std::sqrt(s2 / m - (s / m) * (s / m)), 4.0, 0.1);  // sd of the sd estimate ~0.03 here
  // Poisson: mean and variance lambda.
  double pm = 0, pv = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x = static_cast<double>(sample_poisson(rng, 7.5));
    pm += x;
    pv += x * x;
  }
  pm /= 20000;
  pv = pv / 20000 - pm * pm;
  EXPECT_NEAR(pm, 7.5, 4 * std::sqrt(7.5 / 20000));
  EXPECT_NEAR(pv, 7.5, 0.3);
}

TEST(FractureCsv, ParsesPolylinesAndDefaults) {
  std::istringstream in(
      "# two fractures\n"
      "id,x,y,aperture\n"
      "a,10,10,0.5\n"
      "a,40,20,\n"
      "a,60,20\n"
      "\n"
      "b,0,50\n"
      "b,100,50\n");
  const auto f = parse_fracture_csv(in, "f.csv", 0.25);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].points.size(), 3u);
  EXPECT_EQ(f[0].aperture, 0.5);
  EXPECT_EQ(f[1].aperture, 0.25);  // default
  EXPECT_NEAR(f[1].length(), 100.0, 1e-12);
}

TEST(FractureCsv, ErrorsNameFileAndLine) {
  auto line_of = [](const std::string& text, double def) {
    std::istringstream in(text);
    try {
      parse_fracture_csv(in, "f.csv", def, "fractures.sets[0].file");
    } catch (const InputError& e) {
      EXPECT_EQ(e.mark().file, "f.csv");
      EXPECT_EQ(e.key_path(), "fractures.sets[0].file");
      return e.mark().line;
    }
    return -1;
  };
  EXPECT_EQ(line_of("id,x,y\n1,0,0\n1,zz,1\n", 1.0), 3);          // not a number
  EXPECT_EQ(line_of("id,x,q\n", 1.0), 1);                         // unknown column
  EXPECT_EQ(line_of("id,x,y\n1,0,0\n2,1,1\n2,3,3\n", 1.0), 2);    // single vertex
  EXPECT_EQ(line_of("id,x,y\n1,0,0\n1,1,1\n2,0,0\n2,1,1\n1,5,5\n", 1.0), 6);  // id again
  EXPECT_EQ(line_of("id,x,y,aperture\n1,0,0,-1\n", 1.0), 2);      // negative aperture
  EXPECT_EQ(line_of("id,x,y\n1,0,0\n1,1,1\n", 0.0), 2);           // no aperture at all
  EXPECT_EQ(line_of("# only a comment\n", 1.0), 1);               // no header
  try {
    read_fracture_csv("/nonexistent/fractures.csv", 1.0, "k");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.mark().file, "/nonexistent/fractures.csv");
  }
}
