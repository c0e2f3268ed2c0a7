// The 3-D pipe network (flow/network3d.hpp) against closed forms: one
// fracture between two faces (the cubic law), fractures in series and in
// parallel, a regular orthogonal grid against the parallel-plate
// permeability; mass balance at every node, a symmetric matrix, isolated
// fractures reported, the transient solve's steady limit.
#include <gtest/gtest.h>

#include "flow_checks.hpp"

#include <cmath>
#include <cstdio>

#include "core/rng.hpp"
#include "flow/eigen_solver.hpp"
#include "flow/network3d.hpp"
#include "flow/steady_flow.hpp"
#include "flow/transient.hpp"

using namespace hfdem;

namespace {
constexpr double kPi = 3.14159265358979323846;
const FluidProperties kWater{1e-3, 1000.0, 9.81};  // mu [Pa s], rho [kg/m^3], g [m/s^2]
const CubicLaw kLaw{1e-3, 1.0};                     // the width is in the segments: thickness 1

// T = e^3 / (12 mu): transmissivity of a parallel plate [m^3 / (Pa s)].
double transmissivity(double e) { return e * e * e / (12.0 * kWater.viscosity); }

FlowSolution solve(const FlowNetwork& net, const FlowBoundary& bc, const char* solver = "ldlt") {
  auto s = make_flow_solver(solver);
  FlowSolution sol;
  solve_steady_flow(net, bc, kLaw, kWater, *s, sol);
  return sol;
}

// Net rate into the network through the nodes on `side`.
double side_inflow(const FlowNetwork& net, const FlowSolution& sol, std::uint8_t side) {
  double q = 0;
  for (std::size_t i = 0; i < net.nodes.size(); ++i)
    if (net.nodes[i].sides & side) q += sol.balance.boundary_flow[i];
  return q;
}

// A rectangle with normal along coordinate `axis` through `c`, spanning
// [lo, hi] on the two other coordinates (in the cyclic order axis+1, axis+2).
Fracture3D slab(int axis, const Vec3& lo, const Vec3& hi, double e) {
  Vec3 n{0, 0, 0}, u{0, 0, 0};
  n[axis] = 1;
  const int iu = (axis + 1) % 3, iv = (axis + 2) % 3;
  u[iu] = 1;
  return Fracture3D::rectangle((lo + hi) * 0.5, n, u, hi[iu] - lo[iu], hi[iv] - lo[iv], e);
}
}  // namespace

TEST(Network3D, ClippingAndTraces) {
  // A disc of radius 1 inside the box: area pi r^2 of the inscribed 96-gon,
  // (96/2pi) sin(2pi/96) = 0.99929 of the circle (the documented 0.07 %); a
  // rectangle half out of the box: half its area, exactly.
  const DomainBox box{{0, 0, 0}, {4, 4, 4}};
  const Fracture3D d = Fracture3D::disc({2, 2, 2}, {1, 1, 1}, 1.0, 1e-4);
  const double polygon = 0.5 * 96 * std::sin(2 * kPi / 96);
  EXPECT_NEAR(fracture_area_in_box(d, box), polygon, 1e-12);
  EXPECT_NEAR(polygon / kPi, 1.0, 7.2e-4);
  const Fracture3D r = Fracture3D::rectangle({4, 2, 2}, {0, 1, 0}, {1, 0, 0}, 2.0, 3.0, 1e-4);
  EXPECT_NEAR(fracture_area_in_box(r, box), 3.0, 1e-12);
  EXPECT_TRUE(clip_fracture_to_box(Fracture3D::disc({9, 9, 9}, {0, 0, 1}, 1.0, 1e-4), box).empty());
  // The rectangle meets the faces xmax (trace along z, length 3), zmin? no:
  // z in [0.5, 3.5]: only xmax.
  Network3DReport rep;
  FlowNetwork net = build_network_3d(FractureSet({}, {r}), box, {}, &rep);
  EXPECT_EQ(rep.face_traces, 1);
  ASSERT_EQ(net.nodes.size(), 1u);
  EXPECT_EQ(net.nodes[0].sides, side_xmax);
  EXPECT_EQ(net.nodes[0].position, (Vec3{4, 2, 2}));
  EXPECT_EQ(rep.fractures_single, std::vector<int>{0});
}

TEST(Network3D, SingleFractureBetweenTwoFacesIsTheCubicLaw) {
  // One rectangle, normal y, across the box [0,10] x [0,2] x [0,3] (it
  // overhangs on every side and is clipped to 10 x 3). Faces xmin at p = 1e4
  // Pa and xmax at 0, the others no-flow. Nodes: the traces on xmin, xmax,
  // zmin and zmax (4). The Voronoi-edge conductances are exact for the
  // linear pressure of a parallel plate, so Q = e^3 W dp / (12 mu L) with
  // W = 3, L = 10: 1e-12 * 3 * 1e4 / (12e-3 * 10) = 2.5e-7 m^3/s, and the
  // zmin/zmax nodes (x = 5) sit at dp/2. Only round-off separates the
  // discrete result from the formula (lengths from a few clippings, one
  // 2x2 solve): 1e-12 relative is ~1e4 ulps of slack; a wrong geometric
  // factor is an O(1) error.
  const DomainBox box{{0, 0, 0}, {10, 2, 3}};
  const double e = 1e-4, dp = 1e4;
  const Fracture3D f = Fracture3D::rectangle({5, 1, 1.5}, {0, 1, 0}, {1, 0, 0}, 12.0, 5.0, e);
  Network3DReport rep;
  FlowNetwork net = build_network_3d(FractureSet({}, {f}), box, {}, &rep);
  ASSERT_EQ(net.nodes.size(), 4u);
  EXPECT_EQ(rep.face_traces, 4);
  EXPECT_EQ(rep.intersections, 0);
  FlowBoundary bc(net.nodes.size());
  EXPECT_EQ(fix_sides(bc, net, side_xmin, dp), 1u);
  EXPECT_EQ(fix_sides(bc, net, side_xmax, 0.0), 1u);
  const double q_exact = e * e * e * 3.0 * dp / (12.0 * kWater.viscosity * 10.0);
  EXPECT_NEAR(q_exact, 2.5e-7, 1e-20);
  for (const char* name : {"ldlt", "cg"}) {
    const FlowSolution sol = solve(net, bc, name);
    ASSERT_TRUE(sol.report.converged) << name;
    EXPECT_NEAR(side_inflow(net, sol, side_xmin) / q_exact, 1.0, 1e-12) << name;
    EXPECT_NEAR(side_inflow(net, sol, side_xmax) / -q_exact, 1.0, 1e-12) << name;
    for (std::size_t i = 0; i < net.nodes.size(); ++i)
      if (net.nodes[i].sides & (side_zmin | side_zmax)) {
        EXPECT_NEAR(sol.pressure[i] / (0.5 * dp), 1.0, 1e-12);
      }
  }
}

TEST(Network3D, TwoFracturesInSeries) {
  // An L: fracture A (normal y, y = 0.5) from the face xmin to x = 1, and
  // fracture B (normal x, x = 1) from y = 0.5 to the face ymax (y = 2), both
  // z in [0.25, 0.75] (clear of the z faces), e_B = 2 e_A. They meet along
  // their edges: the trace x = 1, y = 0.5, length 0.5, midpoint node m with
  // the mean aperture 1.5 e_A. Nodes: xmin (0, 0.5, 0.5), m, ymax (1, 2, 0.5);
  // one pipe on each fracture of width 0.5 (the bisector across the strip)
  // and lengths 1 and 1.5, wedge apertures e_1 = wedge(e_A, 1.5 e_A),
  // e_2 = wedge(1.5 e_A, 2 e_A) (eq. 12):
  //   C_k = e_k^3 0.5 / (12 mu L_k),  Q = dp / (1/C_1 + 1/C_2),
  //   p_m = dp C_1 / (C_1 + C_2).
  // Two conductances and one unknown: round-off only, 1e-12 relative.
  const DomainBox box{{0, 0, 0}, {2, 2, 1}};
  const double e = 1e-4, dp = 1e4;
  const Fracture3D a = slab(1, {-1, 0.5, 0.25}, {1, 0.5, 0.75}, e);   // u = z, v = x
  const Fracture3D b = slab(0, {1, 0.5, 0.25}, {1, 3.5, 0.75}, 2 * e);  // u = y, v = z
  Network3DReport rep;
  FlowNetwork net = build_network_3d(FractureSet({}, {a, b}), box, {}, &rep);
  ASSERT_EQ(net.nodes.size(), 3u);
  ASSERT_EQ(net.segments.size(), 2u);
  EXPECT_EQ(rep.intersections, 1);
  const int m = nearest_node_3d(net, {1, 0.5, 0.5});
  EXPECT_NEAR(net.nodes[m].aperture, 1.5 * e, 1e-20);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, side_xmin, dp);
  fix_sides(bc, net, side_ymax, 0.0);
  const double c1 = std::pow(wedge_aperture(e, 1.5 * e), 3) * 0.5 / (12 * kWater.viscosity * 1.0);
  const double c2 = std::pow(wedge_aperture(1.5 * e, 2 * e), 3) * 0.5 / (12 * kWater.viscosity * 1.5);
  const FlowSolution sol = solve(net, bc);
  EXPECT_NEAR(side_inflow(net, sol, side_xmin) / (dp / (1 / c1 + 1 / c2)), 1.0, 1e-12);
  EXPECT_NEAR(sol.pressure[m] / (dp * c1 / (c1 + c2)), 1.0, 1e-12);
  // With e_B = e_A the pipes are parallel plates and the L is the cubic law
  // of a strip of width 0.5 and length 1 + 1.5.
  const Fracture3D b1 = slab(0, {1, 0.5, 0.25}, {1, 3.5, 0.75}, e);
  FlowNetwork net1 = build_network_3d(FractureSet({}, {a, b1}), box);
  FlowBoundary bc1(net1.nodes.size());
  fix_sides(bc1, net1, side_xmin, dp);
  fix_sides(bc1, net1, side_ymax, 0.0);
  EXPECT_NEAR(side_inflow(net1, solve(net1, bc1), side_xmin) / (transmissivity(e) * 0.5 * dp / 2.5), 1.0, 1e-12);
}

TEST(Network3D, ThreeOrthogonalFracturesInParallel) {
  // Box [0,4] x [0,1] x [0,2]; fracture Y (normal y, y = 0.5) and fracture
  // Z (normal z, z = 1) span the box and cross along the x-parallel line
  // through the centre; fracture X (normal x, x = 1) spans the box across the
  // flow. xmin at dp, xmax at 0. The exact pressure is linear in x on Y and
  // Z and uniform on X, so X carries nothing and
  //   Q = e^3 (L_z + L_y) dp / (12 mu L_x) = T (2 + 1) dp / 4.
  // The Voronoi cells of the face nodes cover their faces (checked by the
  // distances in the plane), so the pipe network reproduces the linear field
  // exactly: round-off only (a dozen nodes), 1e-12 relative. With X left
  // out the result is the same, and the trace nodes sit at dp/2 and dp*3/4.
  const DomainBox box{{0, 0, 0}, {4, 1, 2}};
  const double e = 1e-4, dp = 1e4;
  const Fracture3D fy = slab(1, {-1, 0.5, -1}, {5, 0.5, 3}, e);
  const Fracture3D fz = slab(2, {-1, -1, 1}, {5, 2, 1}, e);
  const Fracture3D fx = slab(0, {1, -1, -1}, {1, 2, 3}, e);
  const double q_exact = transmissivity(e) * 3.0 * dp / 4.0;
  for (const bool with_x : {false, true}) {
    std::vector<Fracture3D> f3 = {fy, fz};
    if (with_x) f3.push_back(fx);
    Network3DReport rep;
    FlowNetwork net = build_network_3d(FractureSet({}, f3), box, {}, &rep);
    EXPECT_EQ(rep.intersections, with_x ? 3 : 1);
    FlowBoundary bc(net.nodes.size());
    fix_sides(bc, net, side_xmin, dp);
    fix_sides(bc, net, side_xmax, 0.0);
    const FlowSolution sol = solve(net, bc);
    ASSERT_TRUE(sol.report.converged);
    EXPECT_EQ(sol.report.clusters_isolated, 0);
    EXPECT_NEAR(side_inflow(net, sol, side_xmin) / q_exact, 1.0, 1e-12) << with_x;
    EXPECT_NEAR(sol.pressure[nearest_node_3d(net, {2, 0.5, 1})] / (0.5 * dp), 1.0, 1e-12);
    if (with_x) {
      EXPECT_NEAR(sol.pressure[nearest_node_3d(net, {1, 0.5, 1})] / (0.75 * dp), 1.0, 1e-12);
    }
    EXPECT_LT(sol.balance.max_residual_relative, 1e-14);
  }
}

TEST(Network3D, RegularGridGivesParallelPlatePermeability) {
  // Three orthogonal regular sets at spacing s = 1 m in a 5 m cube (planes
  // at 0.5, 1.5, .., 4.5: 15 fractures), e = 1e-4 m. A pressure difference
  // across each pair of opposite faces in turn, the other faces no-flow.
  // Snow's parallel-plate permeability: each set conducts along its planes
  // with k = e^3 / (12 s), so k_xx = k_yy = k_zz = 2 e^3 / (12 s) and
  //   Q = k A dp / (mu L),  A = L^2 = 25 m^2, L = 5 m.
  // The exact field is linear, the face nodes' cells cover their faces, so
  // the pipe network is exact; the tolerance is round-off over ~200
  // unknowns: 1e-11 relative (measured ~1e-15), an error of the geometric
  // factor or of a missing pipe is O(1/n) = a few per cent.
  const DomainBox box{{0, 0, 0}, {5, 5, 5}};
  const double e = 1e-4, s = 1.0, dp = 1e4, L = 5.0;
  std::vector<Fracture3D> f3;
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 n{0, 0, 0};
    n[axis] = 1;
    const auto set = regular_planes_3d({n, s, -1, e, axis}, box);
    ASSERT_EQ(set.size(), 5u);
    f3.insert(f3.end(), set.begin(), set.end());
  }
  Network3DReport rep;
  const FlowNetwork net = build_network_3d(FractureSet({}, f3), box, {}, &rep);
  // 75 x-y, y-z, z-x traces (merged where midpoints coincide) and 15 x 4 face traces.
  EXPECT_EQ(rep.intersections, 75);
  EXPECT_EQ(rep.face_traces, 60);
  const double k = 2 * e * e * e / (12 * s);
  const double q_exact = k * L * L * dp / (kWater.viscosity * L);
  const std::uint8_t lo[3] = {side_xmin, side_ymin, side_zmin}, hi[3] = {side_xmax, side_ymax, side_zmax};
  for (int axis = 0; axis < 3; ++axis) {
    FlowBoundary bc(net.nodes.size());
    fix_sides(bc, net, lo[axis], dp);
    fix_sides(bc, net, hi[axis], 0.0);
    const FlowSolution sol = solve(net, bc);
    ASSERT_TRUE(sol.report.converged);
    const double q = side_inflow(net, sol, lo[axis]);
    std::printf("grid axis %d: Q = %.15g, exact %.15g, relative error %.3g\n", axis, q, q_exact, q / q_exact - 1);
    EXPECT_NEAR(q / q_exact, 1.0, 1e-11) << axis;
    EXPECT_LT(sol.balance.mass_balance_relative, 1e-12);
  }
}

TEST(Network3D, MassBalanceAtEveryNodeAndSymmetricMatrix) {
  // 60 random discs and rectangles (random normals, radii 0.5-2.5 m) in a
  // 10 m cube, faces xmin at p = 1, xmax at 0, a rate well on a fracture
  // near the centre. The per-node residual relative to
  // the size of its row's terms is ~1e-16 for LDL^T (1e-12: 4 orders of
  // margin; a wrong entry gives O(1)); the matrix is symmetric by
  // construction (one C_s added to (a,b) and (b,a)): exactly.
  const DomainBox box{{0, 0, 0}, {10, 10, 10}};
  Rng rng(7);
  std::vector<Fracture3D> f3;
  for (int k = 0; k < 60; ++k) {
    const Vec3 c{rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10)};
    Vec3 n{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    if (norm(n) < 1e-3) n = {0, 0, 1};
    const double e = 1e-4 * rng.uniform(0.5, 2.0);
    if (k % 2 == 0) f3.push_back(Fracture3D::disc(c, n, rng.uniform(1.5, 3.5), e));
    else f3.push_back(Fracture3D::rectangle(c, n, {1, 0, 0}, rng.uniform(2, 6), rng.uniform(2, 6), e));
  }
  FlowNetwork net = build_network_3d(FractureSet({}, f3), box);
  ASSERT_GT(net.nodes.size(), 100u);
  FlowBoundary bc(net.nodes.size());
  ASSERT_GT(fix_sides(bc, net, side_xmin, 1.0), 0u);
  ASSERT_GT(fix_sides(bc, net, side_xmax, 0.0), 0u);
  // A rate well at the node nearest the centre that is in a solvable cluster.
  LdltFlowSolver solver;
  FlowSolution sol;
  solve_steady_flow(net, bc, kLaw, kWater, solver, sol);
  int well = -1;
  double best = 1e300;
  for (std::size_t i = 0; i < net.nodes.size(); ++i)
    if (!bc.is_fixed(i) && std::isfinite(sol.pressure[i]) && norm(net.nodes[i].position - Vec3{5, 5, 5}) < best) {
      best = norm(net.nodes[i].position - Vec3{5, 5, 5});
      well = static_cast<int>(i);
    }
  ASSERT_GE(well, 0);
  bc.add_source(well, 1e-9);
  solve_steady_flow(net, bc, kLaw, kWater, solver, sol);
  ASSERT_TRUE(sol.report.converged);
  EXPECT_LT(sol.balance.max_residual_relative, 1e-12);
  EXPECT_LT(sol.balance.mass_balance_relative, 1e-12);
  std::printf("random 3-D network: %zu nodes, %zu pipes, %d clusters (%d isolated, %zu nodes), "
              "max node residual %.3g, mass balance %.3g\n",
              net.nodes.size(), net.segments.size(), sol.report.clusters, sol.report.clusters_isolated,
              sol.report.nodes_isolated, sol.balance.max_residual_relative, sol.balance.mass_balance_relative);
  test::expect_node_balance_and_symmetric_matrix(net, bc, sol, solver);
}

TEST(Network3D, IsolatedFractureAndClusterAreReported) {
  // One fracture across the box between xmin and xmax; a small disc that
  // meets nothing (isolated: no node); two small crossing discs that meet
  // only each other (one node on both: each a single-node fracture; the node
  // is a cluster without a fixed pressure, left out of the solve, NaN).
  const DomainBox box{{0, 0, 0}, {10, 10, 10}};
  const double e = 1e-4;
  const std::vector<Fracture3D> f3 = {
      slab(2, {-1, -1, 2}, {11, 11, 2}, e),                 // 0: z = 2, spans
      Fracture3D::disc({5, 5, 8}, {0, 0, 1}, 1.0, e),       // 1: isolated
      Fracture3D::disc({5, 5, 5}, {1, 0, 0}, 1.0, e),       // 2 and 3 cross each other only
      Fracture3D::disc({5, 5, 5}, {0, 1, 0}, 1.0, e)};
  Network3DReport rep;
  FlowNetwork net = build_network_3d(FractureSet({}, f3), box, {}, &rep);
  EXPECT_EQ(rep.fractures_isolated, std::vector<int>{1});
  EXPECT_EQ(rep.fractures_single, (std::vector<int>{2, 3}));
  EXPECT_EQ(rep.intersections, 1);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, side_xmin, 1.0);
  fix_sides(bc, net, side_xmax, 0.0);
  const FlowSolution sol = solve(net, bc);
  ASSERT_TRUE(sol.report.converged);
  EXPECT_EQ(sol.report.clusters_isolated, 1);
  EXPECT_EQ(sol.report.nodes_isolated, 1u);
  EXPECT_TRUE(std::isnan(sol.pressure[nearest_node_3d(net, {5, 5, 5})]));
  // The spanning fracture still gives the cubic law (10 wide, 10 long).
  EXPECT_NEAR(side_inflow(net, sol, side_xmin) / (transmissivity(e) * 1.0), 1.0, 1e-12);
}

TEST(Network3D, WellNodeOnTheNearestFracture) {
  // A point off the plane goes to its foot on the nearest fracture; a point
  // on the crossing line of two fractures joins both. The single fracture of
  // the cubic-law test with a rate well at its centre: the well node's
  // pressure exceeds the face pressures and all of its rate leaves.
  const DomainBox box{{0, 0, 0}, {10, 2, 3}};
  const double e = 1e-4;
  const Fracture3D f = Fracture3D::rectangle({5, 1, 1.5}, {0, 1, 0}, {1, 0, 0}, 12.0, 5.0, e);
  Network3DOptions opt;
  opt.points = {{5, 1.3, 1.5}};
  Network3DReport rep;
  FlowNetwork net = build_network_3d(FractureSet({}, {f}), box, opt, &rep);
  ASSERT_EQ(rep.point_nodes.size(), 1u);
  const int w = rep.point_nodes[0];
  EXPECT_NEAR(rep.point_distance[0], 0.3, 1e-12);
  EXPECT_NEAR(norm(net.nodes[w].position - Vec3{5, 1, 1.5}), 0.0, 1e-12);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, side_xmin | side_xmax, 0.0);
  bc.add_source(w, 1e-6);
  const FlowSolution sol = solve(net, bc);
  EXPECT_GT(sol.pressure[w], 0.0);
  EXPECT_NEAR(sol.balance.total_outflow / 1e-6, 1.0, 1e-12);
  // Symmetric about x = 5: half the rate through each face.
  EXPECT_NEAR(side_inflow(net, sol, side_xmin) / -0.5e-6, 1.0, 1e-12);

  const Fracture3D g = slab(2, {-1, -1, 1.5}, {11, 3, 1.5}, e);  // z = 1.5 crosses f along y = 1
  Network3DOptions on_line;
  on_line.points = {{3, 1, 1.5}};
  Network3DReport rep2;
  FlowNetwork net2 = build_network_3d(FractureSet({}, {f, g}), box, on_line, &rep2);
  const int w2 = rep2.point_nodes[0];
  int pipes_f = 0, pipes_g = 0;
  for (const FlowSegment& s : net2.segments)
    if (s.a == w2 || s.b == w2) (s.fracture == 0 ? pipes_f : pipes_g)++;
  EXPECT_GT(pipes_f, 0);
  EXPECT_GT(pipes_g, 0);
}

TEST(Network3D, TransientSteadyLimitAndStorageArea) {
  // The storage of a 3-D network is c_f x the pipes' areas x aperture; the
  // pipes of a fracture carry its whole area (kites plus the cells' slivers
  // along the outline), so for the single fracture the total storage is
  // c_f e A with A = 30 m^2 (round-off, 1e-12). A long step with
  // backward Euler equals the steady solve (1e-10, the transient module's
  // own gate).
  const DomainBox box{{0, 0, 0}, {10, 2, 3}};
  const double e = 1e-4;
  const Fracture3D f = Fracture3D::rectangle({5, 1, 1.5}, {0, 1, 0}, {1, 0, 0}, 12.0, 5.0, e);
  FlowNetwork net = build_network_3d(FractureSet({}, {f}), box);
  std::vector<double> storage;
  node_storage(net, 1.0, 4.5e-10, storage);
  double total = 0;
  for (double x : storage) total += x;
  EXPECT_NEAR(total / (4.5e-10 * e * 30.0), 1.0, 1e-12);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, side_xmin, 1e4);
  fix_sides(bc, net, side_xmax, 0.0);
  TransientFlow flow(net, bc, {}, kLaw, TransientOptions{4.5e-10, 1.0}, make_flow_solver("ldlt"),
                     std::vector<double>(net.nodes.size(), 0.0));
  flow.step(1e9);
  const FlowSolution steady = solve(net, bc);
  for (std::size_t i = 0; i < net.nodes.size(); ++i)
    EXPECT_NEAR(flow.pressure()[i], steady.pressure[i], 1e-10 * 1e4) << i;
}

TEST(Network3D, RefinementKeepsLinearFieldsExact) {
  // pipe_spacing h: nodes every <= h along each trace and a lattice of
  // spacing h at least h/2 inside each fracture. The grid of
  // RegularGridGivesParallelPlatePermeability with h = 0.3 m (5593
  // nodes): every cell is still a Voronoi cell and the face nodes (at most h
  // apart) still own their faces, so the result is still exact: round-off
  // over ~5000 unknowns, 1e-10 (measured 3e-14).
  const DomainBox box{{0, 0, 0}, {5, 5, 5}};
  const double e = 1e-4, dp = 1e4, L = 5.0;
  std::vector<Fracture3D> f3;
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 n{0, 0, 0};
    n[axis] = 1;
    const auto set = regular_planes_3d({n, 1.0, -1, e, axis}, box);
    f3.insert(f3.end(), set.begin(), set.end());
  }
  Network3DOptions opt;
  opt.pipe_spacing = 0.3;
  const FlowNetwork net = build_network_3d(FractureSet({}, f3), box, opt);
  ASSERT_GT(net.nodes.size(), 1500u);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, side_xmin, dp);
  fix_sides(bc, net, side_xmax, 0.0);
  const FlowSolution sol = solve(net, bc);
  const double q_exact = 2 * e * e * e / 12.0 * L * L * dp / (kWater.viscosity * L);
  const double q = side_inflow(net, sol, side_xmin);
  std::printf("refined grid: %zu nodes, Q relative error %.3g\n", net.nodes.size(), q / q_exact - 1);
  EXPECT_NEAR(q / q_exact, 1.0, 1e-10);
}

TEST(Network3D, RefinementConvergesWhereTheFieldIsNotLinear) {
  // A disc of radius 6 m centred in a 10 m x 10 m x 1 m box, in the plane
  // z = 0.5: it crosses all four vertical faces along chords, so between
  // xmin (p = dp) and xmax (0) the exact field is not linear and the
  // one-node-per-trace network (4 nodes) is an approximation. With
  // pipe_spacing h the network is the two-point flux scheme on a Voronoi
  // mesh of the disc, which converges: h = 0.25 and 0.125 m (1561 and 6161
  // nodes) agree to 1.1e-4 (gate 1e-3). The coarse network is 4.7 % low
  // (gate: within 6 %; the cost of one node per trace for this shape).
  const DomainBox box{{0, 0, 0}, {10, 10, 1}};
  const double e = 1e-4, dp = 1e4;
  const FractureSet fs({}, {Fracture3D::disc({5, 5, 0.5}, {0, 0, 1}, 6.0, e)});
  auto q_of = [&](double h) {
    Network3DOptions opt;
    opt.pipe_spacing = h;
    FlowNetwork net = build_network_3d(fs, box, opt);
    FlowBoundary bc(net.nodes.size());
    fix_sides(bc, net, side_xmin, dp);
    fix_sides(bc, net, side_xmax, 0.0);
    const FlowSolution sol = solve(net, bc);
    EXPECT_LT(sol.balance.mass_balance_relative, 1e-12);
    const double q = side_inflow(net, sol, side_xmin) / (transmissivity(e) * dp);
    std::printf("disc, h = %g: %zu nodes, Q / (T dp) = %.10g\n", h, net.nodes.size(), q);
    return q;
  };
  const double coarse = q_of(0.0), q1 = q_of(0.25), q2 = q_of(0.125);
  EXPECT_NEAR(q1 / q2, 1.0, 1e-3);
  EXPECT_NEAR(coarse / q2, 1.0, 0.06);
  EXPECT_LT(coarse, q2);
}

TEST(Network3D, VoronoiCellsTileEveryFracture) {
  // The pipes of a fracture carry its whole clipped area (kites plus the
  // cells' slivers): a check that the clipped Voronoi cells of its nodes tile
  // its polygon, on random networks of discs and rectangles, coarse and
  // refined, 5 seeds. The identity is exact but for round-off in a few
  // hundred clippings per cell: 1e-9 relative. Every pipe has a positive
  // width and length, and node degrees add up.
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const DomainBox box{{0, 0, 0}, {10, 8, 6}};
    Rng rng(seed);
    std::vector<Fracture3D> f3;
    for (int k = 0; k < 25; ++k) {
      const Vec3 c{rng.uniform(0, 10), rng.uniform(0, 8), rng.uniform(0, 6)};
      Vec3 n{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
      if (norm(n) < 1e-3) n = {0, 0, 1};
      if (k % 2 == 0) f3.push_back(Fracture3D::disc(c, n, rng.uniform(1.5, 4), 1e-4));
      else f3.push_back(Fracture3D::rectangle(c, n, {0, 1, 0}, rng.uniform(2, 8), rng.uniform(2, 8), 1e-4));
    }
    const FractureSet fs({}, f3);
    for (double h : {0.0, 0.7}) {
      Network3DOptions opt;
      opt.pipe_spacing = h;
      const FlowNetwork net = build_network_3d(fs, box, opt);
      std::vector<double> area(f3.size(), 0.0);
      std::vector<std::vector<int>> nodes(f3.size());
      for (const FlowSegment& s : net.segments) {
        EXPECT_GT(s.width, 0.0);
        EXPECT_GT(s.length, 0.0);
        area[s.fracture] += s.fracture_area();
        nodes[s.fracture].push_back(s.a);
        nodes[s.fracture].push_back(s.b);
      }
      int checked = 0;
      for (std::size_t f = 0; f < f3.size(); ++f) {
        if (nodes[f].empty()) continue;
        const double a = fracture_area_in_box(f3[f], box);
        EXPECT_NEAR(area[f] / a, 1.0, 1e-9) << "seed " << seed << " h " << h << " fracture " << f;
        ++checked;
      }
      EXPECT_GT(checked, 10) << seed;
    }
  }
}

TEST(Network3D, StochasticDiscsCountsOrientationsAndRadii) {
  // Poisson discs in a 10 m cube. (1) P30 = 0.02 /m^3: N ~ Poisson(20);
  // over 400 seeds the mean count has standard error sqrt(20/400) = 0.22:
  // gate 4 SE = 0.9. (2) P32 = 0.3 m^2/m^3 with power-law radii (exponent
  // 3 on [1, 5] m): E[r^2] = F(-1)/F(-3) = ln 5 / ((1 - 1/25)/2) = 3.353 m^2,
  // lambda = 0.3 * 1000 / (pi E[r^2]) = 28.5; the measured area per volume
  // (whole discs) averaged over 400 seeds within 4 % (its relative SE is
  // sqrt(E[A^2]/E[A]^2 / (400 lambda)) with E[r^4]/E[r^2]^2 = 25/11.24:
  // 1.4 %, so 4 % is ~3 SE; measured -2.1 %). (3) Fisher, kappa
  // = 20 about (1, 1, 0)/sqrt 2: E[cos theta] = coth(20) - 1/20 = 0.95 and
  // Var = 1/kappa^2 - 1/sinh^2 = 0.0025; the mean of 4000 samples within
  // 0.004 (5 SE). (4) The same seed gives the same discs.
  const DomainBox box{{0, 0, 0}, {10, 10, 10}};
  StochasticDiscsSpec s;
  s.density = 0.02;
  s.radius = {LengthLaw::constant, 1.0, 0, 0, 0, 0, 0};
  s.aperture = 1e-4;
  s.orientation = Orientation3DLaw::uniform;
  double count = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    s.seed = seed;
    count += static_cast<double>(stochastic_discs_3d(s, box).size());
  }
  std::printf("P30 0.02: mean count %.4g (expected 20)\n", count / 400);
  EXPECT_NEAR(count / 400, 20.0, 0.9);

  StochasticDiscsSpec a;
  a.measure = Density3D::p32;
  a.density = 0.3;
  a.radius = {LengthLaw::power_law, 0, 3.0, 1.0, 5.0, 0, 0};
  a.aperture = 1e-4;
  EXPECT_NEAR(mean_square_length(a.radius), std::log(5.0) / ((1 - 1.0 / 25) / 2), 1e-12);
  double p32 = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    a.seed = seed;
    for (const Fracture3D& f : stochastic_discs_3d(a, box)) {
      EXPECT_GE(f.half_u, 1.0);
      EXPECT_LE(f.half_u, 5.0);
      p32 += f.area() / 1000.0;
    }
  }
  std::printf("P32 0.3: measured %.4g\n", p32 / 400);
  EXPECT_NEAR(p32 / 400 / 0.3, 1.0, 0.04);

  Rng rng(5);
  const Vec3 m = Vec3{1, 1, 0} / std::sqrt(2.0);
  double cos_sum = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 n = sample_fisher(rng, m, 20.0);
    EXPECT_NEAR(norm(n), 1.0, 1e-12);
    cos_sum += dot(n, m);
  }
  std::printf("Fisher kappa 20: mean cos %.5g (expected %.5g)\n", cos_sum / 4000, 1.0 / std::tanh(20.0) - 0.05);
  EXPECT_NEAR(cos_sum / 4000, 1.0 / std::tanh(20.0) - 1.0 / 20.0, 0.004);

  s.seed = 9;
  const auto x = stochastic_discs_3d(s, box), y = stochastic_discs_3d(s, box);
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    EXPECT_EQ(x[k].centre, y[k].centre);
    EXPECT_EQ(x[k].normal, y[k].normal);
  }
}

TEST(Network3D, RefinedFractureReproducesThiem) {
  // VERIFICATION 16 on one 3-D fracture: the plane z = 1 across a 40 m x
  // 40 m x 2 m box, e = 0.1 mm, its four edges on the faces at p = 0, a well
  // injecting Q = 1e-6 m^3/s at the centre, pipe_spacing 0.5 m (6561
  // nodes). Between interior radii r1 = 3 m and r2 = 9 m (6 and 18 spacings
  // from the well) the mean pressure of the nodes of thin rings (+-0.3 m)
  // follows Thiem, dp = Q (ln r2 - ln r1) / (2 pi T), T = e^3/(12 mu), with
  // ln r averaged over each ring's nodes; the ring mean also removes the
  // square boundary's correction (harmonic, cos 4 theta and up: its ring
  // mean is its value at the centre). Tolerance 1 % (VERIFICATION.md);
  // measured -2.3e-4, the lattice's O((h/r)^2) anisotropy.
  const DomainBox box{{0, 0, 0}, {40, 40, 2}};
  const double e = 1e-4, q = 1e-6;
  const Fracture3D f = slab(2, {-1, -1, 1}, {41, 41, 1}, e);
  Network3DOptions opt;
  opt.pipe_spacing = 0.5;
  opt.points = {{20, 20, 1}};
  Network3DReport rep;
  FlowNetwork net = build_network_3d(FractureSet({}, {f}), box, opt, &rep);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, sides_all_3d, 0.0);
  bc.add_source(rep.point_nodes[0], q);
  const FlowSolution sol = solve(net, bc);
  ASSERT_TRUE(sol.report.converged);
  // Mean pressure and mean ln r of the nodes of a ring.
  auto ring = [&](double r) {
    double sum = 0, lnr = 0;
    int n = 0;
    for (std::size_t i = 0; i < net.nodes.size(); ++i) {
      const double d = norm(net.nodes[i].position - Vec3{20, 20, 1});
      if (std::abs(d - r) < 0.3) {
        sum += sol.pressure[i];
        lnr += std::log(d);
        ++n;
      }
    }
    EXPECT_GT(n, 8);
    return std::make_pair(sum / n, lnr / n);
  };
  const auto [p1, l1] = ring(3.0);
  const auto [p2, l2] = ring(9.0);
  const double dp = p1 - p2;
  const double thiem = q * (l2 - l1) / (2 * kPi * transmissivity(e));
  std::printf("Thiem in 3-D: %zu nodes, dp(3 m, 9 m) = %.6g Pa, Thiem %.6g Pa, relative %.3g\n", net.nodes.size(), dp,
              thiem, dp / thiem - 1);
  EXPECT_NEAR(dp / thiem, 1.0, 0.01);
}
