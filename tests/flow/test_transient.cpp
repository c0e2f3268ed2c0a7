// Transient flow (flow/transient.hpp): storage, theta time stepping, wells
// (rate, pressure limit, shut-in, prescribed pressure), mass balance, and the
// verification cases against closed-form results:
//   (a) pressure diffusion from a step at one end of a long fracture (erfc),
//       first order in dt for backward Euler; a cosine mode that is an exact
//       eigenvector of the discrete system (BE first, CN second order);
//   (b) constant-rate injection into a closed fracture: dp/dt = q / S_total;
//   (c) shut-in: decay rate of the slowest mode, mass balance;
//   (d) the steady limit: a long transient converges to solve_steady_flow.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "flow/eigen_solver.hpp"
#include "flow/steady_flow.hpp"
#include "flow/transient.hpp"
#include "flow_test_util.hpp"
#include "api/flow_run.hpp"
#include "io/flow_case.hpp"

using namespace hfdem;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Water in a 0.1 mm fracture of unit thickness (SI): D = e^2 / (12 mu c_f).
constexpr double kE = 1e-4;       // aperture [m]
constexpr double kMu = 1e-3;      // viscosity [Pa s]
constexpr double kCf = 4.5e-10;   // compressibility [1/Pa]
constexpr double kW = 1.0;        // thickness [m]
const double kD = kE * kE / (12 * kMu * kCf);  // 1851.9 m^2/s
const double kK = kE * kE * kE * kW / (12 * kMu);  // conductance x length [m^4/(Pa s)]
const double kS = kE * kW * kCf;                 // storage per unit length [m^2/Pa]

// N uniform segments of length h from x = 0, aperture kE.
FlowNetwork uniform_chain(int segments, double h) {
  std::vector<double> x(segments + 1), e(segments + 1, kE);
  for (int i = 0; i <= segments; ++i) x[i] = i * h;
  return test::chain(x, e);
}

TransientOptions options(double theta = 1.0) { return {kCf, theta}; }

}  // namespace

TEST(TransientStorage, HalfOfEachAdjacentSegmentVolume) {
  // Two segments (lengths 2 and 3) with node apertures 1, 2, 4: segment
  // volumes L W (e_a + e_b)/2 = 3 and 9, W = 0.5 -> 1.5, 4.5; half to each end.
  FlowNetwork net = test::chain({0.0, 2.0, 5.0}, {1.0, 2.0, 4.0});
  std::vector<double> s;
  node_storage(net, 0.5, 2.0, s);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0], 2.0 * 0.75);
  EXPECT_DOUBLE_EQ(s[1], 2.0 * (0.75 + 2.25));
  EXPECT_DOUBLE_EQ(s[2], 2.0 * 2.25);
}

TEST(TransientVerification, StepPressureDiffusesAsErfc) {
  // (a) x = 0 held at p0 from t = 0+, the rest at 0, the far end closed:
  // p(x, t) = p0 erfc(x / (2 sqrt(D t))) in the semi-infinite fracture. The
  // grid: h = l(T)/100 with l(t) = 2 sqrt(D t), length 4 l(T) (erfc(4) =
  // 1.5e-8: the closed end is not felt). Lumped storage with uniform
  // segments is the standard second-order scheme: its error is
  // ~(h/l)^2 < 1e-3 at t >= T/4. Backward Euler's error is ~dt/(2t) times
  // the curvature in time, measured below at 0.2 % of p0 with dt = T/800.
  // Gate: 1 % of p0 everywhere, 2 % relative where p >= 0.1 p0.
  const double T = 10.0, l = 2 * std::sqrt(kD * T), h = l / 100;
  const int n = 400;
  const double p0 = 1e6;
  FlowNetwork net = uniform_chain(n, h);
  auto run = [&](int steps_per_T, std::vector<double>& err, double& max_rel) {
    FlowBoundary bc(net.nodes.size());
    bc.fix(0, p0);
    TransientFlow flow(net, bc, {}, CubicLaw{kMu, kW}, options());
    const double dt = T / steps_per_T;
    err.clear();
    max_rel = 0;
    for (int k = 1; k <= steps_per_T; ++k) {
      const TransientStepReport r = flow.step(dt);
      EXPECT_LT(r.balance_relative, 1e-12);
      if (k % (steps_per_T / 4) != 0 || k == steps_per_T / 4 * 3) continue;  // t = T/4, T/2, T
      const double t = k * dt, lt = 2 * std::sqrt(kD * t);
      for (double f : {0.25, 0.5, 1.0, 1.5}) {
        const int i = static_cast<int>(std::lround(f * lt / h));
        const double exact = p0 * std::erfc(i * h / lt);
        const double e = flow.pressure()[i] - exact;
        err.push_back(e);
        EXPECT_LT(std::abs(e), 0.01 * p0) << "t " << t << " x " << i * h;
        if (exact >= 0.1 * p0) max_rel = std::max(max_rel, std::abs(e) / exact);
      }
    }
  };
  std::vector<double> e1, e2, e4;
  double r1, r2, r4;
  run(200, e1, r1);
  run(400, e2, r2);
  run(800, e4, r4);
  EXPECT_LT(r4, 0.02);
  double m1 = 0, m2 = 0, m4 = 0;
  for (std::size_t k = 0; k < e1.size(); ++k) {
    m1 = std::max(m1, std::abs(e1[k]));
    m2 = std::max(m2, std::abs(e2[k]));
    m4 = std::max(m4, std::abs(e4[k]));
  }
  std::printf("erfc: max |error|/p0 at dt = T/200, T/400, T/800: %.3e %.3e %.3e (max rel %.3e)\n", m1 / p0, m2 / p0,
              m4 / p0, r4);
  // First order: halving dt halves the (time-dominated) error. The spatial
  // part (~1e-4 p0) shifts the ratio slightly from 2.
  EXPECT_NEAR(m1 / m2, 2.0, 0.25);
  EXPECT_NEAR(m2 / m4, 2.0, 0.3);
  // Self-convergence on the same grid (space error cancels): ratio of successive
  // differences -> 2 for a first-order scheme.
  double d12 = 0, d24 = 0;
  for (std::size_t k = 0; k < e1.size(); ++k) {
    d12 = std::max(d12, std::abs(e1[k] - e2[k]));
    d24 = std::max(d24, std::abs(e2[k] - e4[k]));
  }
  EXPECT_NEAR(d12 / d24, 2.0, 0.1);
}

TEST(TransientVerification, CosineModeDecaysAtTheSchemesRate) {
  // A closed fracture with p_j = P + A cos(j theta), theta = pi k/N: with
  // uniform segments and half storage at the end nodes this is an exact
  // eigenvector of S^-1 T, lambda_h = (4 D/h^2) sin^2(theta/2). Each step
  // multiplies A by 1/(1 + lambda dt) (BE) or (1 - lambda dt/2)/(1 + lambda dt/2)
  // (CN): checked to 1e-10 (round-off on 50 steps of a 1e7 Pa level with a 1e5
  // amplitude, increments solved directly). Against exp(-lambda_h t) BE's error
  // halves and CN's quarters with dt; against the continuous exp(-D (pi k/L)^2 t),
  // lambda_h / lambda = 1 - theta^2/12 + ...: 1e-3 for theta = pi/20.
  const int n = 40, mode = 2;
  const double h = 1.0, L = n * h, theta = kPi * mode / n;
  const double lambda_h = 4 * kD / (h * h) * std::pow(std::sin(theta / 2), 2);
  const double lambda = kD * std::pow(kPi * mode / L, 2);
  EXPECT_NEAR(lambda_h / lambda, 1.0, theta * theta / 12 * 1.01);
  FlowNetwork net = uniform_chain(n, h);
  const double P = 1e7, A = 1e5, t_end = 1.0 / lambda_h;
  auto amplitude_error = [&](double th, int steps) {
    std::vector<double> p0(n + 1);
    for (int j = 0; j <= n; ++j) p0[j] = P + A * std::cos(j * theta);
    TransientFlow flow(net, FlowBoundary(n + 1), {}, CubicLaw{kMu, kW}, options(th), nullptr, p0);
    const double dt = t_end / steps;
    const double x = lambda_h * dt;
    const double g = th == 1.0 ? 1 / (1 + x) : (1 - x / 2) / (1 + x / 2);
    for (int k = 0; k < steps; ++k) flow.step(dt);
    const double a_scheme = A * std::pow(g, steps);
    double worst = 0;
    for (int j = 0; j <= n; ++j) {
      if (std::abs(std::cos(j * theta)) < 0.5) continue;
      const double a = (flow.pressure()[j] - P) / std::cos(j * theta);
      worst = std::max(worst, std::abs(a - a_scheme) / A);
    }
    EXPECT_LT(worst, 1e-10) << "theta " << th << " steps " << steps;
    // Nothing comes in or goes out: the steps only move stored fluid around
    // (the balance is relative to sum |S_i dp_i|).
    EXPECT_LT(flow.max_step_balance_relative(), 1e-12);
    EXPECT_LT(std::abs(flow.stored_volume()), 1e-12 * A * kS * L);
    return a_scheme / A - std::exp(-lambda_h * t_end);
  };
  const double be1 = amplitude_error(1.0, 25), be2 = amplitude_error(1.0, 50);
  const double cn1 = amplitude_error(0.5, 25), cn2 = amplitude_error(0.5, 50);
  std::printf("cosine mode: BE error %.3e -> %.3e, CN %.3e -> %.3e\n", be1, be2, cn1, cn2);
  EXPECT_NEAR(be1 / be2, 2.0, 0.05);
  EXPECT_NEAR(cn1 / cn2, 4.0, 0.05);
}

TEST(TransientVerification, ConstantRateIntoAClosedFractureRisesLinearly) {
  // (b) A closed fracture (no fixed node) of length L fed at x = 0 at rate q:
  // every step stores q dt, so the storage-weighted mean pressure is q t /
  // S_total from the first step (to round-off), and once the transient has
  // died (first mode: (1 + lambda_1 dt)^-n, here 1.5^-120 ~ 1e-21) the whole
  // profile rises at dp/dt = q / S_total with S_total = c_f e W L + C_w.
  // The well then sits above the mean by the discrete quasi-steady offset
  // (q L / K) (1/3 - 1/(12 N^2)) (trapezoid rule on the quadratic profile
  // q L/(3K) of the continuous problem). Gates 1e-9: round-off over 120 steps.
  const int n = 50;
  // q [m^3/s]; wellbore storage cw [m^3/Pa], half the fracture's 4.5e-12.
  const double h = 2.0, L = n * h, q = 1e-5, cw = 2.25e-12;
  FlowNetwork net = uniform_chain(n, h);
  TransientWell w;
  w.node = 0;
  w.rate = q;
  w.storage = cw;
  TransientFlow flow(net, FlowBoundary(n + 1), {w}, CubicLaw{kMu, kW}, options());
  const double s_total = kS * L + cw;
  double sum_s = 0;
  for (double s : flow.storage()) sum_s += s;
  EXPECT_NEAR(sum_s / s_total, 1.0, 1e-14);
  const double lambda1 = 4 * kD / (h * h) * std::pow(std::sin(kPi / (2 * n)), 2);
  const double dt = 0.5 / lambda1;
  double p_prev = 0;
  for (int k = 1; k <= 120; ++k) {
    const TransientStepReport r = flow.step(dt);
    EXPECT_LT(r.balance_relative, 1e-12);
    EXPECT_NEAR(r.stored / (q * dt), 1.0, 1e-12);
    double mean = 0;
    for (std::size_t i = 0; i < flow.pressure().size(); ++i) mean += flow.storage()[i] * flow.pressure()[i];
    mean /= s_total;
    EXPECT_NEAR(mean / (q * k * dt / s_total), 1.0, 1e-10);
    if (k == 120) {
      const double rate_ratio = (flow.well_pressure(0) - p_prev) / dt / (q / s_total);
      std::printf("closed fracture: dp/dt / (q/S_total) - 1 = %.3e\n", rate_ratio - 1);
      EXPECT_NEAR(rate_ratio, 1.0, 1e-9);
      // The offset with wellbore storage at node 0: the segment fluxes carry
      // q (1 - cw/S_total) into the fracture, then as without it.
      const double qf = q * (1 - cw / s_total);
      const double mean_fracture = (mean * s_total - cw * flow.well_pressure(0)) / (kS * L);
      EXPECT_NEAR((flow.well_pressure(0) - mean_fracture) / (qf * L / kK * (1.0 / 3 - 1.0 / (12.0 * n * n))), 1.0,
                  1e-9);
    }
    p_prev = flow.well_pressure(0);
  }
  EXPECT_NEAR(flow.injected_volume() / (q * 120 * dt), 1.0, 1e-14);
  EXPECT_NEAR(flow.well_volume(0), flow.injected_volume(), 1e-14 * flow.injected_volume());
  EXPECT_LT(flow.cumulative_balance_relative(), 1e-12);
  EXPECT_EQ(flow.outflow_volume(), 0.0);
  // Constant dt, conductances and storage: factorised once.
  EXPECT_EQ(flow.factorizations(), 1u);
}

TEST(TransientWells, PressureLimitHoldsAndReleases) {
  // A closed fracture fed at rate q with a pressure limit. The well switches
  // to the limit when the rate would push past it and stays there; the rate
  // decays and, the fracture being closed, everything ends at the limit: the
  // injected volume tends to S_total p_lim (to 1e-9 once the slowest mode,
  // lambda = (4D/h^2) sin^2(pi/(4N)), has decayed by 1.125^-600).
  // Then the pore volume starts to grow at 2 q (a fracture opening): at
  // first the fluid stored in the fracture feeds it and the well, still at
  // the limit, injects more and more; once holding the limit takes more
  // than q the well goes back to rate control, once, and the pressure falls,
  // at late time at (q - 2q)/S_total.
  const int n = 50;
  const double h = 2.0, L = n * h, q = 1e-5, p_lim = 2e5;
  FlowNetwork net = uniform_chain(n, h);
  TransientWell w;
  w.node = 0;
  w.rate = q;
  w.pressure_limit = p_lim;
  TransientFlow flow(net, FlowBoundary(n + 1), {w}, CubicLaw{kMu, kW}, options());
  const double s_total = kS * L;
  const double lambda1 = 4 * kD / (h * h) * std::pow(std::sin(kPi / (2 * n)), 2);
  const double dt = 0.5 / lambda1;
  bool switched = false;
  double rate_prev = q;
  for (int k = 0; k < 600; ++k) {
    const TransientStepReport r = flow.step(dt);
    EXPECT_LT(r.balance_relative, 1e-12);
    EXPECT_LE(flow.well_pressure(0), p_lim * (1 + 1e-12));
    EXPECT_LE(flow.well_rate(0), q * (1 + 1e-12));
    if (flow.well_state(0) == WellState::limited) {
      EXPECT_NEAR(flow.well_pressure(0), p_lim, 1e-9 * p_lim);
      EXPECT_LE(flow.well_rate(0), rate_prev * (1 + 1e-12));  // declining
      if (!switched) {
        EXPECT_EQ(r.solves, 2);  // the switching step was solved again
      }
      switched = true;
    } else {
      EXPECT_FALSE(switched) << "left the limit at step " << k;
    }
    rate_prev = flow.well_rate(0);
  }
  ASSERT_TRUE(switched);
  EXPECT_NEAR(flow.injected_volume() / (s_total * p_lim), 1.0, 1e-9);
  EXPECT_NEAR(flow.well_peak_pressure(0), p_lim, 1e-9 * p_lim);

  std::vector<double> r(n + 1, 2 * q / n);
  r[0] = r[n] = q / n;  // sum 2 q
  flow.set_pore_volume_rate(r);
  double p_prev = flow.well_pressure(0);
  rate_prev = flow.well_rate(0);
  int released = -1;
  for (int k = 0; k < 200; ++k) {
    const TransientStepReport rep = flow.step(dt);
    EXPECT_LT(rep.balance_relative, 1e-12);
    EXPECT_NEAR(rep.pore / (2 * q * dt), 1.0, 1e-12);
    if (released < 0 && flow.well_state(0) == WellState::limited) {
      EXPECT_GE(flow.well_rate(0), rate_prev);
      EXPECT_LE(flow.well_rate(0), q * (1 + 1e-12));
    } else {
      if (released < 0) released = k;
      EXPECT_EQ(flow.well_state(0), WellState::rate);
      EXPECT_NEAR(flow.well_rate(0), q, 1e-12 * q);
      EXPECT_LT(flow.well_pressure(0), p_prev);
    }
    rate_prev = flow.well_rate(0);
    if (k == 199) {
      EXPECT_NEAR((flow.well_pressure(0) - p_prev) / dt / (-q / s_total), 1.0, 1e-8);
    }
    p_prev = flow.well_pressure(0);
  }
  std::printf("pressure limit: released after %d steps of pore growth\n", released);
  EXPECT_GT(released, 0);
  EXPECT_LT(released, 100);
  EXPECT_LT(flow.cumulative_balance_relative(), 1e-12);
  EXPECT_NEAR(flow.pore_volume_change(), 2 * q * 200 * dt, 1e-12 * q * 200 * dt);
}

TEST(TransientVerification, ShutInDecaysWithTheSlowestMode) {
  // (c) Fed at x = 0 at rate q, x = L held at 0, shut in at t_s (inside a
  // step, so the open part is counted): injected volume q t_s exactly; every
  // step balances to 1e-12. After shut-in the fracture drains through x = L;
  // its slowest discrete mode cos(j pi/(2N)) (closed end with half storage at
  // node 0, zero at node N) decays by 1/(1 + lambda_1 dt) per step with
  // lambda_1 = (4 D/h^2) sin^2(theta/2), theta = pi/(2N); the well pressure's
  // step ratio approaches it once the next mode (9 lambda_1) has died:
  // checked to 1e-9. lambda_1 / (D pi^2/(4 L^2)) = 1 - theta^2/12 + ...
  const int n = 40;
  const double h = 2.5, L = n * h, q = 2e-5;
  FlowNetwork net = uniform_chain(n, h);
  FlowBoundary bc(n + 1);
  bc.fix(n, 0.0);
  const double lambda1 = 4 * kD / (h * h) * std::pow(std::sin(kPi / (4 * n)), 2);
  EXPECT_NEAR(lambda1 / (kD * kPi * kPi / (4 * L * L)), 1.0, std::pow(kPi / (2 * n), 2) / 12 * 1.01);
  const double dt = 0.2 / lambda1, ts = 10.37 * dt;
  TransientWell w;
  w.node = 0;
  w.rate = q;
  w.shut_in_time = ts;
  TransientFlow flow(net, bc, {w}, CubicLaw{kMu, kW}, options());
  EXPECT_EQ(flow.next_event(0.0), ts);
  EXPECT_TRUE(std::isinf(flow.next_event(ts)));
  double p_prev = 0, ratio = 0;
  for (int k = 1; k <= 200; ++k) {
    const TransientStepReport r = flow.step(dt);
    EXPECT_LT(r.balance_relative, 1e-12);
    if (k > 11) {
      EXPECT_EQ(flow.well_state(0), WellState::shut_in);
      EXPECT_EQ(flow.well_rate(0), 0.0);
    }
    if (k == 11) {
      EXPECT_NEAR(flow.well_rate(0), q * 0.37, 1e-12 * q);
    }
    if (k > 11) ratio = flow.well_pressure(0) / p_prev;
    p_prev = flow.well_pressure(0);
  }
  std::printf("shut-in: step ratio x (1 + lambda_1 dt) - 1 = %.3e\n", ratio * (1 + lambda1 * dt) - 1);
  EXPECT_NEAR(ratio * (1 + lambda1 * dt), 1.0, 1e-9);
  EXPECT_NEAR(flow.injected_volume() / (q * ts), 1.0, 1e-13);
  EXPECT_LT(flow.cumulative_balance_relative(), 1e-12);
  // Drained: nearly all of it has left through x = L.
  EXPECT_LT(flow.stored_volume() / flow.injected_volume(), 1e-6);
  EXPECT_NEAR(flow.outflow_volume() / flow.injected_volume(), 1.0, 1e-6);
}

TEST(TransientWells, PressureWellShutsInAtItsTime) {
  // A pressure well at x = 0 drives steady flow to x = L; shut in, it stops
  // feeding and the node pressure decays. Its injected volume is what the
  // held pressure fed (storage + outflow), and the balance holds throughout.
  const int n = 20;
  const double h = 5.0, pw = 1e5;
  FlowNetwork net = uniform_chain(n, h);
  FlowBoundary bc(n + 1);
  bc.fix(n, 0.0);
  TransientWell w;
  w.node = 0;
  w.control = TransientWellControl::pressure;
  w.pressure = pw;
  w.shut_in_time = 20.0;
  TransientFlow flow(net, bc, {w}, CubicLaw{kMu, kW}, options());
  double t = 0, rate_before = 0;
  while (t < 25.0 - 1e-12) {
    const double dt = std::min(0.05, flow.next_event(t) - t);
    const TransientStepReport r = flow.step(dt);
    t = r.time;
    EXPECT_LT(r.balance_relative, 1e-12);
    if (t <= 20.0 + 1e-12) {
      EXPECT_EQ(flow.well_pressure(0), pw);
      EXPECT_EQ(flow.well_state(0), WellState::pressure);
      rate_before = flow.well_rate(0);
    } else {
      EXPECT_LT(flow.well_pressure(0), pw);
      EXPECT_EQ(flow.well_state(0), WellState::shut_in);
      EXPECT_EQ(flow.well_rate(0), 0.0);
    }
  }
  // By the shut-in (D t / L^2 = 3.7, slowest mode down by exp(-pi^2/4 3.7) =
  // 1e-4) the flow is steady: the rate is K pw / L.
  EXPECT_NEAR(rate_before / (kK * pw / (n * h)), 1.0, 1e-3);
  EXPECT_LT(flow.cumulative_balance_relative(), 1e-12);
  EXPECT_GT(flow.injected_volume(), 0.0);
  EXPECT_NEAR(flow.injected_volume(), flow.stored_volume() + flow.outflow_volume(), 1e-12 * flow.injected_volume());
}

TEST(TransientVerification, LongTransientReachesTheSteadySolution) {
  // (d) A random network with fixed sides at different pressures, a pressure
  // well and a rate well; dt grows by 1.5 per step from 1e-3 of the diffusion
  // time of a segment to 1e9 of it, so the slowest mode is damped by far more
  // than 1e10. The pressures then equal those of solve_steady_flow to 1e-10
  // relative (max-norm over the solved nodes; the steady solve's own accuracy
  // is ~1e-13 on this network). Isolated clusters of the steady solve keep
  // their initial pressure here (they have storage): left out.
  FlowNetwork net = test::random_network(23, 0.02);
  const CubicLaw law{1e-3, 1.0};
  FlowBoundary sides(net.nodes.size());
  fix_sides(sides, net, side_xmin, 2e5);
  fix_sides(sides, net, side_xmax, 0.0);
  fix_sides(sides, net, side_ymin | side_ymax, 5e4);
  const int pw = nearest_node(net, {30, 60, 0}), qw = nearest_node(net, {70, 40, 0});
  ASSERT_FALSE(sides.is_fixed(pw));
  ASSERT_FALSE(sides.is_fixed(qw));
  FlowBoundary steady_bc = sides;
  steady_bc.fix(pw, 3e5);
  steady_bc.add_source(qw, 1e-6);
  for (const char* name : {"ldlt", "cg"}) {
    FlowSolution steady;
    auto steady_solver = make_flow_solver(name, CgOptions{1e-14, 0});
    solve_steady_flow(net, steady_bc, law, FluidProperties{1e-3, 1000, 9.81}, *steady_solver, steady);
    ASSERT_TRUE(steady.report.converged);
    ASSERT_TRUE(std::isfinite(steady.pressure[qw]));
    TransientWell a, b;
    a.node = pw;
    a.control = TransientWellControl::pressure;
    a.pressure = 3e5;
    b.node = qw;
    b.rate = 1e-6;
    TransientFlow flow(net, sides, {a, b}, law, TransientOptions{4.5e-10, 1.0}, make_flow_solver(name, CgOptions{1e-14, 0}),
                       std::vector<double>(net.nodes.size(), 1e5));
    // D = e^2/(12 mu c_f) = 1.9e9 for e = 0.1: from 1e-3 h^2/D (h ~ 1) to
    // dt ~ 8, while the slowest mode's time L^2/D is ~5e-6.
    double dt = 1e-3 / (0.1 * 0.1 / (12 * 1e-3 * 4.5e-10));
    for (int k = 0; k < 75; ++k, dt *= 1.5) {
      const TransientStepReport r = flow.step(dt);
      ASSERT_TRUE(r.solve.converged) << name;
      EXPECT_LT(r.balance_relative, 1e-10) << name << " step " << k;
    }
    double diff = 0, scale = 0;
    for (std::size_t i = 0; i < net.nodes.size(); ++i) {
      if (!std::isfinite(steady.pressure[i])) continue;
      diff = std::max(diff, std::abs(flow.pressure()[i] - steady.pressure[i]));
      scale = std::max(scale, std::abs(steady.pressure[i]));
    }
    std::printf("steady limit (%s): max |p - p_steady| / max |p_steady| = %.3e\n", name, diff / scale);
    EXPECT_LT(diff / scale, 1e-10) << name;
    // The well rate of the pressure well is then the steady boundary flow.
    EXPECT_NEAR(flow.well_rate(0), steady.balance.boundary_flow[pw], 1e-8 * std::abs(steady.balance.boundary_flow[pw]));
    EXPECT_LT(flow.cumulative_balance_relative(), 1e-10);
  }
}

TEST(TransientFlow, NoStorageStepIsTheSteadySolve) {
  // c_f = 0: each step is a steady solve (exactly, for any dt), with the
  // isolated clusters reported and left at their last pressure.
  FlowNetwork net = test::random_network(5, 0.02);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, sides_all_2d, 0.0);
  const int well = nearest_node(net, {50, 50, 0});
  FlowBoundary steady_bc = bc;
  steady_bc.add_source(well, 2.0);
  LdltFlowSolver solver;
  FlowSolution steady;
  const CubicLaw law{1.0, 1.0};
  solve_steady_flow(net, steady_bc, law, FluidProperties{}, solver, steady);
  TransientWell w;
  w.node = well;
  w.rate = 2.0;
  TransientFlow flow(net, bc, {w}, law, TransientOptions{0.0, 1.0});
  const TransientStepReport r = flow.step(0.37);
  EXPECT_EQ(r.solve.clusters_isolated, steady.report.clusters_isolated);
  for (std::size_t i = 0; i < net.nodes.size(); ++i) {
    if (std::isfinite(steady.pressure[i])) {
      EXPECT_TRUE(flow.solved(i));
      EXPECT_NEAR(flow.pressure()[i], steady.pressure[i], 1e-12 * std::abs(steady.pressure[well]));
    } else {
      EXPECT_FALSE(flow.solved(i));
      EXPECT_EQ(flow.pressure()[i], 0.0);
    }
  }
  EXPECT_LT(r.balance_relative, 1e-12);
}

TEST(TransientFlow, RefactorisesOnlyWhenDtOrConductancesChange) {
  // LDL^T and CG (whose incomplete Cholesky is reused the same way) agree
  // to the CG tolerance on every step.
  FlowNetwork net = test::random_network(8);
  FlowBoundary bc(net.nodes.size());
  fix_sides(bc, net, sides_all_2d, 0.0);
  TransientWell w;
  w.node = nearest_node(net, {50, 50, 0});
  w.rate = 1.0;
  TransientFlow flow(net, bc, {w}, CubicLaw{1.0, 1.0}, TransientOptions{1.0, 1.0});
  TransientFlow cg(net, bc, {w}, CubicLaw{1.0, 1.0}, TransientOptions{1.0, 1.0}, make_flow_solver("cg", {1e-14, 0}));
  auto agree = [&](double dt) {
    const TransientStepReport rc = cg.step(dt);
    EXPECT_TRUE(rc.solve.converged);
    double d = 0, m = 0;
    for (std::size_t i = 0; i < net.nodes.size(); ++i) {
      d = std::max(d, std::abs(cg.pressure()[i] - flow.pressure()[i]));
      m = std::max(m, std::abs(flow.pressure()[i]));
    }
    EXPECT_LT(d, 1e-10 * m);
    return rc;
  };
  TransientStepReport r = flow.step(0.1);
  agree(0.1);
  EXPECT_TRUE(r.solve.pattern_rebuilt);
  EXPECT_TRUE(r.refactorized);
  for (int k = 0; k < 5; ++k) {
    r = flow.step(0.1);
    EXPECT_FALSE(r.solve.pattern_rebuilt);
    EXPECT_FALSE(r.refactorized);
    EXPECT_FALSE(agree(0.1).refactorized);
  }
  EXPECT_EQ(flow.factorizations(), 1u);
  r = flow.step(0.2);  // new dt
  EXPECT_TRUE(r.refactorized);
  EXPECT_FALSE(r.solve.pattern_rebuilt);
  agree(0.2);
  r = flow.step(0.2);
  EXPECT_FALSE(r.refactorized);
  agree(0.2);
  net.nodes[3].aperture *= 1.1;  // new conductances (and storage)
  r = flow.step(0.2);
  EXPECT_TRUE(r.refactorized);
  EXPECT_TRUE(agree(0.2).refactorized);
  EXPECT_EQ(flow.factorizations(), 3u);
  EXPECT_EQ(cg.factorizations(), 3u);
}

TEST(TransientFlow, BalanceHoldsWhileAperturesAndPoreVolumesChange) {
  // A coupled-like run: apertures change each step, pore volumes grow and
  // shrink, dt varies, CG and LDL^T: every step balances (injected = stored +
  // pore + outflow) to 1e-10 relative.
  for (const char* name : {"ldlt", "cg"}) {
    FlowNetwork net = test::random_network(31, 0.015);
    FlowBoundary bc(net.nodes.size());
    fix_sides(bc, net, side_xmin | side_xmax, 0.0);
    TransientWell w;
    w.node = nearest_node(net, {50, 50, 0});
    w.rate = 0.5;
    w.pressure_limit = 3.0;
    TransientFlow flow(net, bc, {w}, CubicLaw{1.0, 1.0}, TransientOptions{0.5, 1.0},
                       make_flow_solver(name, CgOptions{1e-14, 0}));
    Rng rng(4);
    std::vector<double> r(net.nodes.size());
    for (int k = 0; k < 40; ++k) {
      for (auto& nd : net.nodes) nd.aperture = nd.initial_aperture * rng.uniform(0.8, 1.25);
      for (auto& x : r) x = rng.uniform(-0.01, 0.01);
      flow.set_pore_volume_rate(r);
      const TransientStepReport rep = flow.step(rng.uniform(0.5, 2.0));
      ASSERT_TRUE(rep.solve.converged);
      EXPECT_LT(rep.balance_relative, 1e-10) << name << " step " << k;
    }
    EXPECT_LT(flow.cumulative_balance_relative(), 1e-10) << name;
    EXPECT_GT(flow.injected_volume(), 0.0);
    EXPECT_NE(flow.outflow_volume(), 0.0);
    EXPECT_NE(flow.pore_volume_change(), 0.0);
  }
}

TEST(TransientWells, RateScheduleAndControlChangeBySetWell) {
  // A closed fracture: 10 steps at q, 10 at 2 q (a step-rate schedule), then
  // the well held at its current pressure: every injected volume is stored
  // (to round-off), and held at a constant pressure the closed fracture
  // equalises, so the well's rate falls towards 0.
  const int n = 20;
  FlowNetwork net = uniform_chain(n, 5.0);
  TransientWell w;
  w.node = 0;
  w.rate = 1e-6;
  TransientFlow flow(net, FlowBoundary(n + 1), {w}, CubicLaw{kMu, kW}, options());
  const double dt = 0.01;
  for (int k = 0; k < 10; ++k) flow.step(dt);
  w.rate = 2e-6;
  flow.set_well(0, w);
  for (int k = 0; k < 10; ++k) flow.step(dt);
  EXPECT_NEAR(flow.injected_volume() / (30 * 1e-6 * dt), 1.0, 1e-13);
  EXPECT_NEAR(flow.stored_volume() / flow.injected_volume(), 1.0, 1e-12);
  w.control = TransientWellControl::pressure;
  w.pressure = flow.well_pressure(0);
  flow.set_well(0, w);
  // The slowest mode (closed far end, held well) decays by (1 + lambda dt)^-200
  // with lambda = D pi^2/(4 L^2) = 0.46/s and dt = 0.2 s: 2.5e-8.
  double rate = 2e-6;
  for (int k = 0; k < 200; ++k) {
    flow.step(0.2);
    EXPECT_EQ(flow.well_state(0), WellState::pressure);
    EXPECT_EQ(flow.well_pressure(0), w.pressure);
    EXPECT_LE(flow.well_rate(0), rate);
    rate = flow.well_rate(0);
  }
  EXPECT_LT(rate, 1e-3 * 2e-6);
  EXPECT_LT(flow.cumulative_balance_relative(), 1e-12);
  TransientWell moved = w;
  moved.node = 3;
  EXPECT_THROW(flow.set_well(0, moved), std::invalid_argument);
}

TEST(TransientFlow, RejectsBadInput) {
  FlowNetwork net = uniform_chain(4, 1.0);
  FlowBoundary bc(5);
  bc.fix(4, 0.0);
  const CubicLaw law{kMu, kW};
  TransientWell on_fixed;
  on_fixed.node = 4;
  EXPECT_THROW(TransientFlow(net, bc, {on_fixed}, law, options()), std::invalid_argument);
  TransientWell outside;
  outside.node = 7;
  EXPECT_THROW(TransientFlow(net, bc, {outside}, law, options()), std::invalid_argument);
  TransientWell a;
  a.node = 1;
  EXPECT_THROW(TransientFlow(net, bc, {a, a}, law, options()), std::invalid_argument);
  EXPECT_THROW(TransientFlow(net, bc, {}, law, options(0.3)), std::invalid_argument);
  EXPECT_THROW(TransientFlow(net, bc, {}, law, TransientOptions{-1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(TransientFlow(net, bc, {}, law, options(), nullptr, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(TransientFlow(net, FlowBoundary(3), {}, law, options()), std::invalid_argument);
  TransientFlow flow(net, bc, {}, law, options());
  EXPECT_THROW(flow.step(0.0), std::invalid_argument);
  EXPECT_THROW(flow.step(std::nan("")), std::invalid_argument);
  const std::vector<double> short_rate(2, 0.0);
  EXPECT_THROW(flow.set_pore_volume_rate(short_rate), std::invalid_argument);
}

TEST(FlowSolverDiagonal, DiagonalMakesAClosedClusterSolvable) {
  // Without a fixed node the plain system is singular (isolated); with a
  // positive diagonal it is solved: D p + T p = q, checked by its residual.
  FlowNetwork net = uniform_chain(3, 1.0);
  const std::vector<double> c = {1.0, 2.0, 3.0};
  FlowBoundary bc(4);
  bc.add_source(0, 1.0);
  LdltFlowSolver solver;
  std::vector<double> p;
  SolveReport r = solver.solve(net, bc, c, p);
  EXPECT_EQ(r.clusters_isolated, 1);
  EXPECT_TRUE(std::isnan(p[0]));
  const std::vector<double> d = {0.0, 0.5, 0.0, 0.25};
  r = solver.solve_with_diagonal(net, bc, c, d, p);
  EXPECT_EQ(r.clusters_isolated, 0);
  EXPECT_EQ(r.unknowns, 4u);
  const double res0 = 1.0 - c[0] * (p[0] - p[1]);
  const double res1 = -d[1] * p[1] - c[0] * (p[1] - p[0]) - c[1] * (p[1] - p[2]);
  const double res3 = -d[3] * p[3] - c[2] * (p[3] - p[2]);
  EXPECT_NEAR(res0, 0.0, 1e-14);
  EXPECT_NEAR(res1, 0.0, 1e-14);
  EXPECT_NEAR(res3, 0.0, 1e-14);
  // Sum: all of q goes into the diagonal term.
  EXPECT_NEAR(d[1] * p[1] + d[3] * p[3], 1.0, 1e-14);
  const std::vector<double> bad = {0.0, -1.0, 0.0, 0.0};
  EXPECT_THROW(solver.solve_with_diagonal(net, bc, c, bad, p), std::domain_error);
}

// --- `hfdem flow` with a transient section ---------------------------------

namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return flow_case_files::scratch("transient_test_scratch", name); }
using flow_case_files::read_text;
using flow_case_files::write_case;

// Rows of a CSV file (header first), split at commas.
std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(f, line);) {
    std::stringstream ss(line);
    rows.emplace_back();
    for (std::string v; std::getline(ss, v, ',');) rows.back().push_back(v);
  }
  return rows;
}

// One closed 80 m fracture (two tips, no fixed node) fed at one tip, SI.
const char* kClosedFracture =
    "units: SI\n"
    "domain: {min: [0 m, -1 m], max: [100 m, 1 m], thickness: 1 m}\n"
    "fluid: {viscosity: 1 mPa*s, density: 1000 kg/m^3}\n"
    "fractures: {aperture: 0.1 mm, sets: [{type: list, fractures: [{points: [[10, 0], [90, 0]]}]}]}\n"
    "flow:\n"
    "  boundary: none\n"
    "  wells: [{position: [10 m, 0 m], rate: 1e-6 m^3/s}]\n"
    "transient: {compressibility: 4.5e-10 Pa^-1, end_time: 30 s, time_step: 0.5 s}\n";
}  // namespace

TEST(TransientCase, ClosedFractureThroughTheCaseFile) {
  // (b) end to end: S_total = c_f e W L = 4.5e-10 * 1e-4 * 80 = 3.6e-12 m^3/Pa,
  // dp/dt = q / S_total = 2.78e5 Pa/s once the transient has died (lambda_1 dt
  // >= 1.4 over 60 steps). The CSV keeps 15 digits; the difference of two
  // pressures ~8e6 Pa apart by 1.4e5: ~1e-13 relative. Gate 1e-9.
  const fs::path dir = scratch("closed");
  const std::string out = (dir / "out").string();
  testing::internal::CaptureStdout();
  const int rc = run_flow_command(write_case(dir, kClosedFracture), out, false);
  const std::string printed = testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0) << printed;
  EXPECT_NE(printed.find("transient (backward_euler"), std::string::npos) << printed;
  const auto rows = read_csv(dir / "out" / "well_history.csv");
  ASSERT_EQ(rows.size(), 62u);  // header, t = 0, 60 steps
  EXPECT_EQ(rows[0][0], "time");
  EXPECT_EQ(rows[0][2], "well0_pressure");
  EXPECT_EQ(rows[0][4], "well0_volume");
  const auto& a = rows[rows.size() - 2];
  const auto& b = rows.back();
  EXPECT_DOUBLE_EQ(std::stod(b[0]), 30.0);
  const double s_total = 4.5e-10 * 1e-4 * 80, q = 1e-6;
  EXPECT_NEAR((std::stod(b[2]) - std::stod(a[2])) / 0.5 / (q / s_total), 1.0, 1e-9);
  EXPECT_NEAR(std::stod(b[4]) / (q * 30), 1.0, 1e-13);  // well volume
  EXPECT_NEAR(std::stod(b[7]) / (q * 30), 1.0, 1e-12);  // stored = injected (closed)
  EXPECT_EQ(b[5], "rate");
  const auto j = nlohmann::json::parse(read_text(dir / "out" / "flow_summary.json"));
  EXPECT_EQ(j["mode"], "transient");
  EXPECT_EQ(j["steps"], 60);
  EXPECT_EQ(j["factorizations"], 1);
  EXPECT_LT(j["cumulative_balance_relative"].get<double>(), 1e-12);
  EXPECT_EQ(j["wells"][0]["state"], "rate");
  EXPECT_TRUE(fs::exists(dir / "out" / "nodes.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "network.vtp"));
}

TEST(TransientCase, ExampleCaseHitsTheLimitAndShutsIn) {
  // cases/flow_transient.yaml: the rate well rises to its 2 MPa limit, is held
  // there, and is shut in at 150 s (a step ends on it); the history shows it.
  const fs::path dir = scratch("example");
  const std::string out = (dir / "out").string();
  testing::internal::CaptureStdout();
  const int rc = run_flow_command(std::string(HFDEM_SOURCE_DIR) + "/cases/flow_transient.yaml", out, false);
  testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0);
  const auto j = nlohmann::json::parse(read_text(dir / "out" / "flow_summary.json"));
  EXPECT_EQ(j["mode"], "transient");
  EXPECT_DOUBLE_EQ(j["time"].get<double>(), 300.0);
  EXPECT_LT(j["max_step_balance_relative"].get<double>(), 1e-12);
  EXPECT_EQ(j["wells"][0]["state"], "shut_in");
  EXPECT_NEAR(j["wells"][0]["peak_pressure"].get<double>(), 2e6, 1e-6);
  EXPECT_EQ(j["well_switches"], 1);
  const auto rows = read_csv(dir / "out" / "well_history.csv");
  bool limited = false, shut = false, at_shut_in = false;
  double v_shut = -1;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double t = std::stod(rows[r][0]), p = std::stod(rows[r][2]);
    EXPECT_LE(p, 2e6 * (1 + 1e-12));
    at_shut_in = at_shut_in || std::abs(t - 150.0) < 1e-9;
    if (rows[r][5] == "limited") {
      limited = true;
      EXPECT_LT(t, 150.0 + 1e-9);
    }
    if (rows[r][5] == "shut_in") {
      shut = true;
      EXPECT_GT(t, 150.0);
      if (v_shut < 0) v_shut = std::stod(rows[r][4]);
      EXPECT_EQ(std::stod(rows[r][4]), v_shut);  // nothing injected after shut-in
    }
  }
  EXPECT_TRUE(limited);
  EXPECT_TRUE(shut);
  EXPECT_TRUE(at_shut_in);
}

TEST(TransientCase, InputErrorsNameTheKeyAndWriteNothing) {
  const std::string closed = kClosedFracture;
  const std::string steady_head =
      "domain: {min: [0, 0], max: [100, 100]}\n"
      "fluid: {viscosity: 1, density: 1}\n"
      "fractures: {aperture: 1, sets: [{type: regular, angle: 0, spacing: 10}, {type: regular, angle: 90, "
      "spacing: 10}]}\n";  // intersections at (5 + 10 i, 5 + 10 j)
  const std::string t_ok = "transient: {compressibility: 1, end_time: 1, time_step: 0.1}\n";
  struct Case {
    const char* name;
    std::string text;
    const char* key;
    const char* words;
  };
  const std::vector<Case> cases = {
      {"limit_without_transient", steady_head + "flow: {wells: [{position: [55, 55], rate: 1, pressure_limit: 2}]}\n",
       "flow.wells[0].pressure_limit", "transient"},
      {"no_compressibility", steady_head + "transient: {end_time: 1, time_step: 0.1}\n", "transient",
       "compressibility"},
      {"negative_compressibility",
       steady_head + "transient: {compressibility: -1, end_time: 1, time_step: 0.1}\n",
       "transient.compressibility", "positive"},
      {"max_below_dt",
       steady_head + "transient: {compressibility: 1, end_time: 1, time_step: 0.1, max_time_step: 0.01}\n",
       "transient.max_time_step", "at least"},
      {"too_many_steps", steady_head + "transient: {compressibility: 1, end_time: 1e9, time_step: 1e-3}\n",
       "transient.time_step", "1e7"},
      {"bad_scheme", steady_head + "transient: {compressibility: 1, end_time: 1, time_step: 0.1, scheme: rk4}\n",
       "transient.scheme", "one of"},
      {"limit_on_pressure_well",
       steady_head + "flow: {wells: [{position: [55, 55], pressure: 1, pressure_limit: 2}]}\n" + t_ok,
       "flow.wells[0].pressure_limit", "rate well"},
      {"well_on_side", steady_head + "flow: {wells: [{position: [0, 55], rate: 1}]}\n" + t_ok, "flow.wells[0]",
       "fixed-pressure side"},
      {"two_on_a_node",
       steady_head + "flow: {wells: [{position: [55, 55], rate: 1}, {position: [55.1, 55], rate: 2}]}\n" + t_ok,
       "flow.wells[1]", "own node"},
      {"typo", steady_head + "transient: {compressibility: 1, end_time: 1, time_step: 0.1, time_stepp: 2}\n",
       "transient.time_stepp", "unknown key"},
  };
  for (const Case& c : cases) {
    const fs::path dir = scratch(std::string("err_") + c.name);
    const std::string out = (dir / "out").string();
    try {
      run_flow_command(write_case(dir, c.text), out, false);
      ADD_FAILURE() << c.name << ": no InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key_path(), c.key) << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << c.name << ": " << e.what();
    }
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  // Without a fixed node a transient case is well posed (storage).
  const fs::path dir = scratch("closed_ok");
  testing::internal::CaptureStdout();
  EXPECT_EQ(run_flow_command(write_case(dir, closed), (dir / "out").string(), false), 0);
  testing::internal::GetCapturedStdout();
}
