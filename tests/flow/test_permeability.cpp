// The effective permeability tensor of a fracture network (flow/permeability.hpp)
// against closed forms: Snow's parallel-plate k = e^3/(12 s) per regular set,
// in 2-D and 3-D; the rotated sets give the rotated tensor; a random network
// gives a symmetric positive-definite tensor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "flow/network3d.hpp"
#include "flow/permeability.hpp"
#include "flow/stimulated_region.hpp"
#include "fractures/generators.hpp"

using namespace hfdem;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Sets at angle_deg (spacing s1) and angle_deg + 90 (spacing s2), aperture e.
FlowNetwork grid_2d(double angle_deg, double s1, double s2, double e, const DomainBox& box) {
  auto a = regular_set({angle_deg, s1, -1, e, 0, std::nullopt}, box);
  const auto b = regular_set({angle_deg + 90.0, s2, -1, e, 1, std::nullopt}, box);
  a.insert(a.end(), b.begin(), b.end());
  return build_network_2d(FractureSet(a), box);
}

}  // namespace

TEST(Permeability, TwoOrthogonalSets2DGiveSnowDiagonal) {
  // Two orthogonal sets, spacing s = 1, aperture e = 1e-3, in a 6 x 6 box
  // with the box edges s/2 from the nearest fractures (lines at 0.5 .. 5.5).
  // Under p = x_j on the boundary the exact field is p = x_j everywhere
  // (each straight fracture of uniform aperture carries a uniform flux, so
  // every crossing balances); the n = L/s fractures along j carry
  // e^3/(12 mu) each and <q> = n e^3/(12 mu L) = e^3/(12 s mu): K =
  // diag(e^3/(12 s)) exactly. Tolerance: round-off of a ~100-unknown LDL^T
  // solve and of the flux sums, 1e-12 relative (an error of a node's share
  // or of the flux sign is O(1)).
  const DomainBox box{{0, 0, 0}, {6, 6, 0}};
  const double s = 1.0, e = 1e-3, k = e * e * e / (12 * s);
  const FlowNetwork net = grid_2d(0.0, s, s, e, box);
  const PermeabilityTensor t = network_permeability(net);
  ASSERT_TRUE(t.valid);
  std::printf("2-D grid: kxx/k - 1 = %.3g, kyy/k - 1 = %.3g, kxy/k = %.3g, asymmetry %.3g\n", t.raw[0][0] / k - 1,
              t.raw[1][1] / k - 1, t.raw[0][1] / k, t.asymmetry);
  EXPECT_NEAR(t.raw[0][0] / k, 1.0, 1e-12);
  EXPECT_NEAR(t.raw[1][1] / k, 1.0, 1e-12);
  EXPECT_NEAR(t.raw[0][1] / k, 0.0, 1e-12);
  EXPECT_NEAR(t.raw[1][0] / k, 0.0, 1e-12);
  EXPECT_LT(t.asymmetry, 1e-12);
  const auto rows = t.rows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].size(), 2u);
}

TEST(Permeability, RotatedSets2DGiveRotatedTensor) {
  // The two sets at theta and theta + 90 deg, aperture e, spacings s1 = 1
  // and s2 = 2 (so the principal axes are defined), in a 20 x 20 box. (Equal
  // apertures: a node takes the mean e0 of the fractures meeting there, so
  // sets of unequal apertures do not give Snow's value in this model.)
  // The exact field is still linear (every fracture is straight and ends on
  // the boundary), so K = sum_f e_f^3 l_f t_f t_f^T / (12 A) with l_f the
  // clipped lengths: checked to round-off (1e-11). Against the infinite
  // network K_inf = R diag(1/s1, 1/s2) R^T e^3 / 12 the only error is the
  // length of each set in the box: s sum_k c(u_k) vs the area A, c(u) the
  // chord of the box at normal coordinate u, a midpoint sum of a continuous
  // piecewise-linear function: exact on each cell but the 4 holding a kink
  // of c, each off by at most s^2 |dc'| / 8 with |dc'| = 1 / (sin t cos t).
  // So each principal value is within s_i^2 / (L^2 sin 2t) relative of
  // e^3/(12 s_i) (0.0025/sin 2t for s1: the O(s/L) error of a finite box is in
  // fact O((s/L)^2) for through-going sets), and since the error is one
  // factor per set along its own direction, the principal directions are
  // those of the sets to round-off (asserted to 1e-6 deg, far inside 0.5).
  const DomainBox box{{0, 0, 0}, {20, 20, 0}};
  const double s1 = 1.0, s2 = 2.0, e = 1e-3, L = 20.0;
  const double k1 = e * e * e / (12 * s1), k2 = e * e * e / (12 * s2);
  for (const double theta : {10.0, 30.0, 45.0, 62.0}) {
    const FlowNetwork net = grid_2d(theta, s1, s2, e, box);
    const PermeabilityTensor t = network_permeability(net);
    ASSERT_TRUE(t.valid);
    double kb[2][2] = {{0, 0}, {0, 0}};
    for (std::size_t g = 0; g < net.segments.size(); ++g) {
      const FlowSegment& seg = net.segments[g];
      const Vec3 d = net.nodes[seg.b].position - net.nodes[seg.a].position;
      const double len = std::hypot(d.x, d.y), ea = net.segment_aperture(g);
      const double tx = d.x / len, ty = d.y / len, w = ea * ea * ea * len / (12 * box.width() * box.height());
      kb[0][0] += w * tx * tx, kb[0][1] += w * tx * ty, kb[1][0] += w * ty * tx, kb[1][1] += w * ty * ty;
    }
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) EXPECT_NEAR(t.raw[i][j] / k1, kb[i][j] / k1, 1e-11) << theta << " " << i << j;
    const double sin2t = std::sin(2 * theta * kDeg);
    const double bound1 = s1 * s1 / (L * L * sin2t), bound2 = s2 * s2 / (L * L * sin2t);
    const auto dir = t.directions_deg();
    std::printf("theta %g: k1 err %.3g, k2 err %.3g (bound %.3g), directions %.12g %.12g, asymmetry %.3g\n", theta,
                t.principal[0] / k1 - 1, t.principal[1] / k2 - 1, bound2, dir[0][0], dir[1][0], t.asymmetry);
    EXPECT_LE(std::abs(t.principal[0] / k1 - 1), bound1) << theta;
    EXPECT_LE(std::abs(t.principal[1] / k2 - 1), bound2) << theta;
    EXPECT_NEAR(dir[0][0], theta, 1e-6);
    EXPECT_NEAR(dir[1][0], theta - 90.0, 1e-6);
    EXPECT_LT(t.asymmetry, 1e-11);
  }
}

TEST(Permeability, RandomNetworkIsSymmetricPositiveDefinite) {
  // A Poisson network of 400 fractures (uniform orientation, length 3) in a
  // 20 x 20 box: well above percolation, so both principal values are
  // positive; K = X^T S X / V with S the symmetric Schur complement, so the
  // computed raw tensor is symmetric to round-off (1e-10 relative over
  // ~3000 unknowns; a flux taken from a face instead of the moment sum, or a
  // wrong sign, breaks it at O(1)).
  const DomainBox box{{0, 0, 0}, {20, 20, 0}};
  StochasticSetSpec spec;
  spec.orientation.law = OrientationLaw::uniform;
  spec.length.value = 3.0;
  spec.density = 1.0;  // P20
  spec.aperture = 1e-3;
  spec.seed = 7;
  const FlowNetwork net = build_network_2d(FractureSet(stochastic_set(spec, box)), box);
  const PermeabilityTensor t = network_permeability(net);
  ASSERT_TRUE(t.valid);
  std::printf("random: k = [[%.6g, %.6g], [%.6g, %.6g]], principal %.6g %.6g, asymmetry %.3g\n", t.raw[0][0],
              t.raw[0][1], t.raw[1][0], t.raw[1][1], t.principal[0], t.principal[1], t.asymmetry);
  EXPECT_LT(t.asymmetry, 1e-10);
  EXPECT_GT(t.principal[1], 0.0);
  EXPECT_GE(t.principal[0], t.principal[1]);
  // Uniform orientations: the tensor is near isotropic, the larger value
  // within 1.5 x the mean (a missing axis, or one counted twice, fails).
  const double mean = 0.5 * (t.principal[0] + t.principal[1]);
  EXPECT_LT(t.principal[0] / mean, 1.5);
}

TEST(Permeability, ThreeOrthogonalSets3DGiveTwiceSnow) {
  // Three orthogonal sets, s = 1, e = 1e-4, in a 5 m cube, planes s/2 from
  // the faces: each axis is conducted by two sets, K = diag(2 e^3/(12 s));
  // the pipe network reproduces the linear field exactly (flow/network3d.hpp),
  // so round-off only: 1e-11 relative over ~200 unknowns.
  const DomainBox box{{0, 0, 0}, {5, 5, 5}};
  const double e = 1e-4, s = 1.0, k = 2 * e * e * e / (12 * s);
  std::vector<Fracture3D> f3;
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 n{0, 0, 0};
    n[axis] = 1;
    const auto set = regular_planes_3d({n, s, -1, e, axis}, box);
    f3.insert(f3.end(), set.begin(), set.end());
  }
  const FlowNetwork net = build_network_3d(FractureSet({}, f3), box);
  const PermeabilityTensor t = network_permeability(net, {3});
  ASSERT_TRUE(t.valid);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(t.raw[i][j] / k, i == j ? 1.0 : 0.0, 1e-11) << i << j;
    }
  }
  std::printf("3-D grid: diag/k - 1 = %.3g %.3g %.3g, asymmetry %.3g\n", t.raw[0][0] / k - 1, t.raw[1][1] / k - 1,
              t.raw[2][2] / k - 1, t.asymmetry);
  EXPECT_EQ(t.rows().size(), 3u);
  EXPECT_EQ(t.directions_deg()[0].size(), 2u);
}

TEST(StimulatedRegion, UnionOfCellsCountsOverlapsOnce) {
  // Three nodes on a line, 1 apart, cells of side 2, factor 2. With the
  // third node's k up by 1.44 only (out), the union of the squares [-1, 1]
  // and [0, 2] (x) x [-1, 1] (y) is 3 x 2 = 6 (a sum of cells: 8); with all
  // three in (k up by 2.25), 4 x 2 = 8 (sum: 12). Exact arithmetic on
  // small integers: DOUBLE_EQ.
  FlowNetwork net;
  for (int i = 0; i < 3; ++i) {
    FlowNode n;
    n.position = {double(i), 0, 0};
    n.initial_aperture = 1.0;
    n.aperture = i == 2 ? 1.2 : 1.5;  // k / k0 = 1.44 (out) or 2.25 (in)
    net.nodes.push_back(n);
  }
  StimulatedRegion r = stimulated_region(net, 2.0, 2.0, 2);
  EXPECT_EQ(r.nodes, 2u);
  EXPECT_DOUBLE_EQ(r.measure, 6.0);  // [-1, 2] x [-1, 1]
  EXPECT_DOUBLE_EQ(r.lo.x, -1.0);
  EXPECT_DOUBLE_EQ(r.hi.x, 2.0);
  net.nodes[2].aperture = 1.5;
  r = stimulated_region(net, 2.0, 2.0, 2);
  EXPECT_DOUBLE_EQ(r.measure, 8.0);
  // 3-D: the line of three cubes, 4 x 2 x 2; then cubes of side 2 at
  // (0,0,0) and (1,1,1) only, overlapping in a unit cube: 8 + 8 - 1.
  r = stimulated_region(net, 2.0, 2.0, 3);
  EXPECT_DOUBLE_EQ(r.measure, 16.0);
  net.nodes[1].position = {1, 1, 1};
  net.nodes[2].aperture = 1.0;
  r = stimulated_region(net, 2.0, 2.0, 3);
  EXPECT_DOUBLE_EQ(r.measure, 15.0);
}
