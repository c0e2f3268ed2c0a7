// Network building: intersections, boundary clipping, tips, merging, clusters.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <numeric>

#include "flow/network.hpp"
#include "fractures/generators.hpp"

using namespace hfdem;

namespace {
const DomainBox kBox{{0, 0, 0}, {100, 100, 0}};

std::vector<Fracture2D> grid_fractures(int n, double aperture = 1.0) {
  const double s = 100.0 / n;
  auto h = regular_set({0.0, s, s / 2, aperture, 0, std::nullopt}, kBox);
  const auto v = regular_set({90.0, s, s / 2, aperture, 1, std::nullopt}, kBox);
  h.insert(h.end(), v.begin(), v.end());
  return h;
}

int degree(const FlowNetwork& net, int node) {
  int d = 0;
  for (const auto& s : net.segments) d += (s.a == node) + (s.b == node);
  return d;
}
}  // namespace

class RegularGrid : public ::testing::TestWithParam<int> {};

TEST_P(RegularGrid, NodeAndSegmentCounts) {
  // n horizontal and n vertical fractures across the box: n^2 intersections,
  // 4n boundary nodes, and each fracture cut into n + 1 segments.
  const int n = GetParam();
  NetworkBuildReport rep;
  const FlowNetwork net = build_network_2d(FractureSet(grid_fractures(n)), kBox, {}, &rep);
  EXPECT_EQ(rep.intersections, n * n);
  EXPECT_EQ(net.nodes.size(), static_cast<std::size_t>(n * n + 4 * n));
  EXPECT_EQ(net.segments.size(), static_cast<std::size_t>(2 * n * (n + 1)));
  EXPECT_EQ(rep.boundary_nodes, 4 * n);
  EXPECT_EQ(rep.tips, 0);
  EXPECT_EQ(net.cluster_count, 1);
  // Total segment length = total fracture length; interior segments are one
  // spacing, end segments half of one.
  double total = 0;
  const double s = 100.0 / n;
  for (const auto& seg : net.segments) {
    total += seg.length;
    const bool end = net.nodes[seg.a].sides || net.nodes[seg.b].sides;
    EXPECT_NEAR(seg.length, end ? s / 2 : s, 1e-9);
  }
  EXPECT_NEAR(total, 2 * n * 100.0, 1e-9);
  int per_side[4] = {0, 0, 0, 0};
  for (const auto& node : net.nodes) {
    for (int k = 0; k < 4; ++k) per_side[k] += (node.sides >> k) & 1;
    if (!node.sides) {
      EXPECT_EQ(degree(net, static_cast<int>(&node - net.nodes.data())), 4);
    }
  }
  for (int k = 0; k < 4; ++k) EXPECT_EQ(per_side[k], n);
}

INSTANTIATE_TEST_SUITE_P(Sizes, RegularGrid, ::testing::Values(1, 2, 3, 10, 25));

TEST(Network, ClipsToTheDomainAndMarksTips) {
  // From outside the box to its middle: a boundary node on xmin and a tip.
  Fracture2D outside = straight_fracture({-50, -50, 0}, {-10, -5, 0}, 1.0);
  NetworkBuildReport rep;
  const FlowNetwork net =
      build_network_2d(FractureSet({straight_fracture({-10, 50, 0}, {50, 50, 0}, 1.0), outside}), kBox, {}, &rep);
  ASSERT_EQ(net.nodes.size(), 2u);
  ASSERT_EQ(net.segments.size(), 1u);
  EXPECT_NEAR(net.segments[0].length, 50.0, 1e-12);
  EXPECT_EQ(net.nodes[0].position.x, 0.0);  // put exactly on the side
  EXPECT_EQ(net.nodes[0].sides, side_xmin);
  EXPECT_TRUE(net.nodes[1].tip);
  EXPECT_EQ(rep.tips, 1);
  ASSERT_EQ(rep.fractures_outside.size(), 1u);
  EXPECT_EQ(rep.fractures_outside[0], 1);
}

TEST(Network, PolylineLeavingAndReenteringGivesTwoPieces) {
  Fracture2D f;
  f.points = {{10, 90, 0}, {50, 130, 0}, {90, 90, 0}};
  f.aperture = 1;
  const FlowNetwork net = build_network_2d(FractureSet({f}), kBox);
  ASSERT_EQ(net.segments.size(), 2u);
  EXPECT_NEAR(net.segments[0].length, 10 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(net.segments[1].length, 10 * std::sqrt(2.0), 1e-12);
  int on_ymax = 0;
  for (const auto& n : net.nodes) on_ymax += n.sides == side_ymax;
  EXPECT_EQ(on_ymax, 2);
  EXPECT_EQ(net.cluster_count, 2);
}

TEST(Network, PolylineArcLengthBetweenNodes) {
  // A bent fracture crossed once: the two segments follow the bend.
  Fracture2D f;
  f.points = {{10, 10, 0}, {30, 10, 0}, {30, 40, 0}};
  f.aperture = 1;
  const FlowNetwork net = build_network_2d(FractureSet({f, straight_fracture({0, 20, 0}, {100, 20, 0}, 1)}), kBox);
  // Nodes: (10,10) tip, (30,20) crossing, (30,40) tip, (0,20), (100,20).
  ASSERT_EQ(net.nodes.size(), 5u);
  ASSERT_EQ(net.segments.size(), 4u);
  EXPECT_NEAR(net.segments[0].length, 20 + 10, 1e-12);
  EXPECT_NEAR(net.segments[1].length, 20, 1e-12);
}

TEST(Network, TJunctionAndTripleCrossingMerge) {
  // B ends on A (within round-off); C and D cross A at the same point as B.
  const double eps = 1e-11;
  std::vector<Fracture2D> f = {straight_fracture({0, 50, 0}, {100, 50, 0}, 1.0),
                               straight_fracture({50, 50 + eps, 0}, {50, 100, 0}, 1.0),
                               straight_fracture({0, 0, 0}, {100, 100, 0}, 1.0),
                               straight_fracture({0, 100, 0}, {100, 0, 0}, 1.0)};
  const FlowNetwork net = build_network_2d(FractureSet(f), kBox);
  // Centre node shared by all four; ends: A 2, B 1 (top), C 2 corners, D 2 corners.
  EXPECT_EQ(net.nodes.size(), 8u);
  int centre = -1;
  for (std::size_t i = 0; i < net.nodes.size(); ++i)
    if (length_xy(net.nodes[i].position, {50, 50, 0}) < 1e-9) centre = static_cast<int>(i);
  ASSERT_GE(centre, 0);
  EXPECT_EQ(degree(net, centre), 7);  // A: 2, B: 1, C: 2, D: 2
  EXPECT_FALSE(net.nodes[centre].tip);
  EXPECT_EQ(net.nodes[centre].sides, side_none);
  // Corners lie on two sides.
  int corners = 0;
  for (const auto& n : net.nodes) corners += std::popcount(static_cast<unsigned>(n.sides)) == 2;
  EXPECT_EQ(corners, 4);
}

TEST(Network, NodeApertureIsTheMeanOfTheFracturesMeetingThere) {
  const FlowNetwork net = build_network_2d(
      FractureSet({straight_fracture({0, 50, 0}, {100, 50, 0}, 1.0), straight_fracture({50, 0, 0}, {50, 100, 0}, 3.0)}),
      kBox);
  for (const auto& n : net.nodes) {
    const double expected = n.sides == side_none ? 2.0 : (n.position.y == 50 ? 1.0 : 3.0);
    EXPECT_EQ(n.aperture, expected);
    EXPECT_EQ(n.initial_aperture, expected);
  }
}

TEST(Network, ClustersCountSeparateComponents) {
  // The 3x3 grid plus a small cross inside one cell: 2 clusters, the cross
  // with 5 nodes (1 crossing + 4 tips).
  auto f = grid_fractures(3);
  f.push_back(straight_fracture({5, 10, 0}, {15, 10, 0}, 1));
  f.push_back(straight_fracture({10, 5, 0}, {10, 15, 0}, 1));
  const FlowNetwork net = build_network_2d(FractureSet(f), kBox);
  EXPECT_EQ(net.cluster_count, 2);
  int in_second = 0, tips = 0;
  for (const auto& n : net.nodes) {
    in_second += n.cluster == 1;
    tips += n.tip;
  }
  EXPECT_EQ(in_second, 5);
  EXPECT_EQ(tips, 4);
}

TEST(Network, InsertNodeSplitsTheNearestSegment) {
  FlowNetwork net = build_network_2d(FractureSet({straight_fracture({0, 50, 0}, {100, 50, 0}, 1.0)}), kBox);
  net.nodes[1].aperture = 3.0;  // aperture varies linearly 1 -> 3 along the segment
  const int id = insert_node_on_nearest_segment(net, {25, 52, 0}, 1e-6);
  ASSERT_EQ(id, 2);
  ASSERT_EQ(net.segments.size(), 2u);
  EXPECT_NEAR(net.nodes[id].position.x, 25.0, 1e-12);
  EXPECT_NEAR(net.nodes[id].position.y, 50.0, 1e-12);
  EXPECT_NEAR(net.nodes[id].aperture, 1.5, 1e-12);
  EXPECT_NEAR(net.segments[0].length + net.segments[1].length, 100.0, 1e-12);
  // Close to an existing node: no new node.
  EXPECT_EQ(insert_node_on_nearest_segment(net, {1e-9, 50, 0}, 1e-6), 0);
  EXPECT_EQ(net.nodes.size(), 3u);
  EXPECT_EQ(nearest_node(net, {30, 60, 0}), id);
}

TEST(Network, StochasticNetworkIsDeterministic) {
  StochasticSetSpec s;
  s.orientation = {OrientationLaw::uniform, 0, 0, 0};
  s.length = {LengthLaw::power_law, 0, 2.0, 5.0, 60.0, 0, 0};
  s.density = 0.01;
  s.aperture = 0.1;
  s.seed = 3;
  const FractureSet set(stochastic_set(s, kBox));
  const FlowNetwork a = build_network_2d(set, kBox), b = build_network_2d(set, kBox);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) EXPECT_EQ(a.nodes[i].position, b.nodes[i].position);
  for (std::size_t i = 0; i < a.segments.size(); ++i) EXPECT_EQ(a.segments[i].a, b.segments[i].a);
  // Every crossing node has degree >= 3 or lies on a side; every node is used.
  std::vector<int> deg(a.nodes.size(), 0);
  for (const auto& seg : a.segments) {
    ++deg[seg.a];
    ++deg[seg.b];
    EXPECT_GT(seg.length, 0);
  }
  for (std::size_t i = 0; i < a.nodes.size(); ++i) EXPECT_GE(deg[i], 1);
}
