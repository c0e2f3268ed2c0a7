// The standalone network-flow run (`hfdem flow`), moved here from
// io/flow_case.cpp (io/ holds file formats only; see docs/ARCHITECTURE.md).
#include "api/flow_run.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "flow/transient.hpp"
#include "io/flow_output.hpp"

namespace hfdem {

int run_transient_flow(const FlowCaseConfig& cfg, FlowProblem& problem, const std::string& out_dir,
                       std::ostream& os) {
  const TransientSettings& ts = *cfg.transient;
  const FlowNetwork& net = problem.network;
  const std::size_t n = net.nodes.size();
  // The wells are run by TransientFlow: the boundary holds the sides only
  // (setup_flow_problem has checked that each well has a free node of its own).
  FlowBoundary sides(n);
  for (const SideCondition& s : cfg.flow.sides) fix_sides(sides, net, s.side, s.pressure);
  std::vector<TransientWell> wells;
  for (std::size_t k = 0; k < cfg.flow.wells.size(); ++k) {
    const WellSpec& w = cfg.flow.wells[k];
    TransientWell t;
    t.node = problem.well_nodes[k];
    t.control = w.control == WellControl::rate ? TransientWellControl::rate : TransientWellControl::pressure;
    (w.control == WellControl::rate ? t.rate : t.pressure) = w.value;
    t.pressure_limit = w.pressure_limit;
    t.shut_in_time = w.shut_in;
    t.storage = w.storage;
    wells.push_back(t);
  }
  TransientFlow flow(net, sides, std::move(wells), CubicLaw{cfg.fluid.viscosity, cfg.domain.thickness},
                     TransientOptions{ts.compressibility, ts.theta}, make_flow_solver(cfg.flow.solver, cfg.flow.cg),
                     std::vector<double>(n, ts.initial_pressure));

  std::ofstream hist(out_dir + "/well_history.csv");
  if (!hist) throw std::runtime_error("cannot write " + out_dir + "/well_history.csv");
  write_well_history_header(hist, flow.wells().size());
  write_well_history_row(hist, flow, 0.0, 0.0);
  TransientRunStats stats;
  double dt = std::min(ts.time_step, ts.max_time_step);
  double t = 0.0;
  while (t < ts.end_time) {
    // End the step at the end time or at a shut-in; an event or the end
    // within 1e-9 dt of the nominal step end is merged into it.
    const double slack = 1e-9 * dt;
    double target = t + dt;
    const double event = flow.next_event(t + slack);
    if (event < target - slack) target = event;
    if (target > ts.end_time - slack) target = ts.end_time;
    const double step = target - t;
    const TransientStepReport r = flow.step(step);
    t = target;
    ++stats.steps;
    stats.solves += static_cast<std::size_t>(r.solves);
    stats.switches += static_cast<std::size_t>(r.switches);
    stats.min_dt = stats.steps == 1 ? step : std::min(stats.min_dt, step);
    stats.max_dt = std::max(stats.max_dt, step);
    const bool last = t >= ts.end_time || !r.solve.converged;
    if (stats.steps % static_cast<std::size_t>(ts.output_every) == 0 || r.switches > 0 || last)
      write_well_history_row(hist, flow, step, r.balance_relative);
    if (!r.solve.converged) {
      stats.converged = false;
      stats.stopped_at = t;
      break;
    }
    dt = std::min(dt * ts.time_step_growth, ts.max_time_step);
  }
  stats.factorizations = flow.factorizations();
  hist.close();
  write_transient_outputs(out_dir, cfg, problem, flow, stats);
  print_transient_report(os, cfg, problem, flow, stats, out_dir);
  return stats.converged ? 0 : 1;
}

int run_flow_command(const std::string& case_path, const std::string& out_dir,
                     const std::function<void()>& make_out_dir) {
  const FlowCaseConfig cfg = load_flow_case(case_path);
  if (cfg.transient) {
    FlowProblem problem = setup_flow_problem(cfg);  // every input check, before anything is written
    make_out_dir();
    return run_transient_flow(cfg, problem, out_dir, std::cout);
  }
  const FlowProblem problem = setup_flow_problem(cfg);
  make_out_dir();
  auto solver = make_flow_solver(cfg.flow.solver, cfg.flow.cg);
  FlowSolution sol;
  solve_steady_flow(problem.network, problem.boundary, CubicLaw{cfg.fluid.viscosity, cfg.domain.thickness},
                    cfg.fluid, *solver, sol);
  write_flow_outputs(out_dir, cfg, problem, sol);
  print_flow_report(std::cout, cfg, problem, sol, out_dir);
  return sol.report.converged ? 0 : 1;
}

int run_flow_command(const std::string& case_path, const std::string& out_dir, bool force) {
  return run_flow_command(case_path, out_dir, [&] {
    if (std::filesystem::exists(out_dir) && !force)
      throw InputError("--out", {}, "the output directory '" + out_dir + "' exists; pass --force to write into it");
    std::filesystem::create_directories(out_dir);
  });
}

}  // namespace hfdem
