// VERIFICATION.md cases 12 (single fracture), 13 (series, parallel, mass
// balance, symmetry) and 16 (Thiem radial flow in a dense regular network).
#include <gtest/gtest.h>

#include "flow_checks.hpp"

#include <cmath>
#include <cstdio>

#include "flow/eigen_solver.hpp"
#include "flow/steady_flow.hpp"
#include "flow_test_util.hpp"

using namespace hfdem;

namespace {
constexpr double kPi = 3.14159265358979323846;
const FluidProperties kWater{1e-3, 1000.0, 9.81};  // mu [Pa s], rho [kg/m^3], g [m/s^2]
}  // namespace

TEST(Verification12, SingleFractureCubicLaw) {
  // One fracture along y = 0 across [0, 10] x [-1, 1], e = 1e-4 m, W = 1 m,
  // heads 10 m (xmin) and 0 (xmax): unit gradient. Q = rho g e^3 W/(12 mu) =
  // 1000*9.81*1e-12/12e-3 = 8.175e-7 m^3/s exactly. An interior node is
  // inserted at x = 3.7 so that there is an unknown. Two segments in series
  // with exact arithmetic but for round-off: 1e-10 relative (as listed) is
  // ~1e5 ulps of slack, and any error in the law or the elimination is O(1).
  const DomainBox box{{0, -1, 0}, {10, 1, 0}};
  FlowNetwork net = build_network_2d(FractureSet({straight_fracture({-5, 0, 0}, {15, 0, 0}, 1e-4)}), box);
  ASSERT_EQ(net.nodes.size(), 2u);
  const int mid = insert_node_on_nearest_segment(net, {3.7, 0.3, 0}, 1e-9);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, side_xmin, kWater.pressure_from_head(10.0));
  fix_sides(bc, net, side_xmax, 0.0);
  for (const char* name : {"ldlt", "cg"}) {
    auto solver = make_flow_solver(name);
    FlowSolution sol;
    solve_steady_flow(net, bc, CubicLaw{kWater.viscosity, 1.0}, kWater, *solver, sol);
    ASSERT_TRUE(sol.report.converged);
    EXPECT_EQ(sol.report.unknowns, 1u);
    const double q = sol.balance.boundary_flow[0];
    EXPECT_NEAR(q / 8.175e-7, 1.0, 1e-10) << name;
    EXPECT_NEAR(sol.balance.boundary_flow[1] / -8.175e-7, 1.0, 1e-10) << name;
    EXPECT_NEAR(sol.head[mid], 10.0 - 3.7, 1e-10 * 10.0) << name;
    EXPECT_NEAR(sol.balance.segment_flow[0] / 8.175e-7, 1.0, 1e-10);
  }
}

TEST(Verification13, SeriesSegmentsGiveMiddleHeadOneNinth) {
  // Two equal-length segments in series, e2 = 2 e1, heads 1 and 0. Equal flow
  // C1 (1 - h) = C2 h with C2 = 8 C1 -> h = 1/9. The segment apertures are the
  // uniform apertures of the two fractures, so the conductances are given to
  // the solver directly (node apertures would make the segments wedges).
  // One unknown, direct and iterative solve: round-off only, 1e-12 relative.
  FlowNetwork net = test::chain({0.0, 1.0, 2.0}, {1e-4, 1e-4, 2e-4});
  const CubicLaw law{kWater.viscosity, 1.0};
  const std::vector<double> c = {law.conductance(1e-4, 1.0), law.conductance(2e-4, 1.0)};
  FlowBoundary bc(3);
  bc.fix(0, kWater.pressure_from_head(1.0));
  bc.fix(2, 0.0);
  for (const char* name : {"ldlt", "cg"}) {
    auto solver = make_flow_solver(name);
    std::vector<double> p;
    const SolveReport r = solver->solve(net, bc, c, p);
    ASSERT_TRUE(r.converged);
    EXPECT_NEAR(kWater.head(p[1]), 1.0 / 9.0, 1e-12 / 9.0) << name;
  }
}

TEST(Verification13, ParallelFracturesAddTheirCubes) {
  // Two separate fractures across [0,1]^2 at y = 0.25 and 0.75, e1 and 2 e1,
  // heads 1 (xmin) and 0 (xmax), top and bottom closed: the total flow is
  // rho g (e1^3 + e2^3) W dh / (12 mu L) = 9 times that of one. Each fracture
  // has uniform node apertures, so its segment is a parallel plate.
  const DomainBox box{{0, 0, 0}, {1, 1, 0}};
  const double e1 = 1e-4;
  FlowNetwork net = build_network_2d(
      FractureSet({straight_fracture({0, 0.25, 0}, {1, 0.25, 0}, e1), straight_fracture({0, 0.75, 0}, {1, 0.75, 0}, 2 * e1)}),
      box);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, side_xmin, kWater.pressure_from_head(1.0));
  fix_sides(bc, net, side_xmax, 0.0);
  LdltFlowSolver solver;
  FlowSolution sol;
  solve_steady_flow(net, bc, CubicLaw{kWater.viscosity, 1.0}, kWater, solver, sol);
  const double q1 = kWater.density * kWater.gravity * e1 * e1 * e1 / (12 * kWater.viscosity);
  EXPECT_NEAR(sol.balance.total_inflow / (9 * q1), 1.0, 1e-12);
  EXPECT_NEAR(sol.balance.total_outflow / (9 * q1), 1.0, 1e-12);
}

TEST(Verification13, MassBalanceAtEveryNodeAndSymmetricMatrix) {
  // A random network (wedge segments of varied conductance), boundary at
  // p = 0 on all sides, one pressure well and one rate well. The per-node
  // residual relative to the size of the terms of its row (componentwise
  // backward error) is ~1e-16 for LDL^T; 1e-12 leaves 4 orders of margin and
  // any wrong entry gives O(1). The global imbalance is the sum of those
  // residuals over the through-flow.
  FlowNetwork net = test::random_network(17, 0.02);
  ASSERT_GT(net.nodes.size(), 500u);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, sides_all_2d, 0.0);
  const int injector = nearest_node(net, {50, 50, 0});
  int producer = nearest_node(net, {25, 70, 0});
  ASSERT_FALSE(net.nodes[producer].sides);
  bc.fix(injector, 1.0);
  bc.add_source(producer, -1e-5);
  LdltFlowSolver solver;
  FlowSolution sol;
  solve_steady_flow(net, bc, CubicLaw{1.0, 1.0}, FluidProperties{1, 1, 1}, solver, sol);
  ASSERT_TRUE(sol.report.converged);
  EXPECT_LT(sol.balance.max_residual_relative, 1e-12);
  EXPECT_LT(sol.balance.mass_balance_relative, 1e-12);
  EXPECT_GT(sol.balance.total_inflow, 0);
  test::expect_node_balance_and_symmetric_matrix(net, bc, sol, solver);
}

TEST(Verification16, ThiemRadialFlowInADenseSquareNetwork) {
  // A square grid of fractures at spacing s = 1 m (x, y = -64..64), e = 1e-4 m,
  // W = 1 m, a well at the centre pumping Q = 1e-6 m^3/s into the network,
  // and boundary nodes (half a spacing outside the last fractures) held at the
  // Thiem heads. As a continuum the grid has transmissivity (per unit width,
  // head form) T = rho g e^3 W / (12 mu s): a line of unit length crossed by
  // the flow is cut by 1/s fractures, each carrying rho g e^3 W/(12 mu) times
  // the gradient. Thiem: h(r1) - h(r2) = Q ln(r2/r1) / (2 pi T).
  // Tolerance: the network is the 5-point lattice Laplacian, whose Green's
  // function is -(1/2pi)[ln r + const - cos(4 theta)/(12 r^2) + O(r^-4)]
  // (lattice units), so a head difference between radii r1 < r2 differs from
  // Thiem by cos(4 theta) (1/12)(1/r1^2 - 1/r2^2) / ln(r2/r1): +0.56% on the
  // axis for r1 = 4, r2 = 8, +0.14% for 8-16, -0.28% on the diagonal for
  // 5.7-11.3. The boundary, held at exact Thiem values 64 spacings away, adds
  // < 1e-4. 1% (VERIFICATION 16) bounds these with margin, while a wrong
  // transmissivity or cubic-law factor is off by far more. The test also
  // checks that the error is this lattice correction (within 30%, the
  // O(r^-4) term at r1 = 4), i.e. that what remains is discretisation only.
  const int half = 64;
  const double s = 1.0, e = 1e-4, q = 1e-6;
  const DomainBox box{{-(half + 0.5) * s, -(half + 0.5) * s, 0}, {(half + 0.5) * s, (half + 0.5) * s, 0}};
  std::vector<Fracture2D> f = regular_set({0.0, s, 0.5 * s, e, 0, std::nullopt}, box);
  const auto v = regular_set({90.0, s, 0.5 * s, e, 1, std::nullopt}, box);
  f.insert(f.end(), v.begin(), v.end());
  const FlowNetwork net = build_network_2d(FractureSet(f), box);
  ASSERT_EQ(net.nodes.size(), static_cast<std::size_t>(129 * 129 + 4 * 129));
  const double t = kWater.density * kWater.gravity * e * e * e / (12 * kWater.viscosity * s);
  auto thiem_head = [&](const Vec3& x) { return -q / (2 * kPi * t) * std::log(norm(x) / (half * s)); };
  FlowBoundary bc(net.nodes.size());
  for (std::size_t i = 0; i < net.nodes.size(); ++i)
    if (net.nodes[i].sides) bc.fix(i, kWater.pressure_from_head(thiem_head(net.nodes[i].position)));
  const int well = nearest_node(net, {0, 0, 0});
  ASSERT_LT(norm(net.nodes[well].position), 1e-9);
  bc.add_source(well, q);
  LdltFlowSolver solver;
  FlowSolution sol;
  solve_steady_flow(net, bc, CubicLaw{kWater.viscosity, 1.0}, kWater, solver, sol);
  ASSERT_TRUE(sol.report.converged);
  auto head_at = [&](double x, double y) { return sol.head[nearest_node(net, {x, y, 0})]; };
  // Lattice nodes at radii r along the x axis, (r, 0), and along the diagonal, (r, r).
  const double radii[] = {4, 8, 16, 32};
  for (const bool diagonal : {false, true}) {
    for (int a = 0; a < 3; ++a) {
      const Vec3 p1{radii[a], diagonal ? radii[a] : 0.0, 0}, p2{radii[a + 1], diagonal ? radii[a + 1] : 0.0, 0};
      const double numeric = head_at(p1.x, p1.y) - head_at(p2.x, p2.y);
      const double exact = q / (2 * kPi * t) * std::log(norm(p2) / norm(p1));
      EXPECT_NEAR(numeric / exact, 1.0, 0.01) << "r1 " << norm(p1) << " r2 " << norm(p2);
      const double lattice = (diagonal ? -1.0 : 1.0) / 12 * (1 / norm2(p1) - 1 / norm2(p2)) / std::log(norm(p2) / norm(p1));
      EXPECT_NEAR(numeric / exact - 1, lattice, 0.3 * std::abs(lattice) + 5e-5);
      std::printf("thiem %s r1=%.2f r2=%.2f rel.err=%.3e lattice=%.3e\n", diagonal ? "diag" : "axis", norm(p1),
                  norm(p2), numeric / exact - 1, lattice);
    }
  }
}
