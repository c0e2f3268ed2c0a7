#include "flow/transient.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flow/eigen_solver.hpp"

namespace hfdem {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("transient flow: " + what);
}
}  // namespace

void node_storage(const FlowNetwork& net, double thickness, double compressibility, std::vector<double>& out) {
  out.assign(net.nodes.size(), 0.0);
  for (const FlowSegment& s : net.segments) {
    // Fluid volume of the wedge A W (e_a + e_b)/2 (A = L in 2-D), half to each end.
    const double half = 0.25 * compressibility * thickness * s.fracture_area() *
                        (net.nodes[s.a].aperture + net.nodes[s.b].aperture);
    out[s.a] += half;
    out[s.b] += half;
  }
  for (std::size_t i = 0; i < net.nodes.size(); ++i) out[i] += compressibility * net.nodes[i].volume;
}

const char* well_state_name(WellState s) {
  switch (s) {
    case WellState::rate: return "rate";
    case WellState::limited: return "limited";
    case WellState::closed: return "closed";
    case WellState::pressure: return "pressure";
    case WellState::shut_in: return "shut_in";
  }
  return "?";
}

TransientFlow::TransientFlow(const FlowNetwork& net, FlowBoundary bc, std::vector<TransientWell> wells, CubicLaw law,
                             TransientOptions options, std::unique_ptr<FlowSolver> solver,
                             std::vector<double> initial_pressure)
    : net_(net),
      bc_(std::move(bc)),
      wells_(std::move(wells)),
      law_(law),
      options_(options),
      solver_(solver ? std::move(solver) : std::make_unique<LdltFlowSolver>()) {
  const std::size_t n = net_.nodes.size();
  require(bc_.size() == n && bc_.source.size() == n,
          "the boundary conditions are sized for " + std::to_string(bc_.size()) + " nodes, the network has " +
              std::to_string(n));
  require(options_.compressibility >= 0 && std::isfinite(options_.compressibility),
          "the compressibility must be finite and >= 0");
  require(options_.theta >= 0.5 && options_.theta <= 1.0, "theta must lie in [0.5, 1]");
  require(law_.viscosity > 0 && law_.thickness > 0, "viscosity and thickness must be > 0");
  if (initial_pressure.empty()) initial_pressure.assign(n, 0.0);
  require(initial_pressure.size() == n, std::to_string(initial_pressure.size()) + " initial pressures for " +
                                            std::to_string(n) + " nodes");
  for (double p : initial_pressure) require(std::isfinite(p), "the initial pressure must be finite");
  pressure_ = std::move(initial_pressure);
  well_at_.assign(n, -1);
  for (std::size_t k = 0; k < wells_.size(); ++k) {
    const TransientWell& w = wells_[k];
    const std::string name = "well " + std::to_string(k);
    require(w.node >= 0 && static_cast<std::size_t>(w.node) < n, name + " has no node in the network");
    require(!bc_.is_fixed(w.node), name + " sits on node " + std::to_string(w.node) + ", which has a fixed pressure");
    require(well_at_[w.node] < 0, name + " shares node " + std::to_string(w.node) + " with well " +
                                      std::to_string(well_at_[w.node]));
    require(std::isfinite(w.rate) && std::isfinite(w.pressure), name + ": rate and pressure must be finite");
    require(!std::isnan(w.pressure_limit) && !std::isnan(w.shut_in_time), name + ": limit and shut-in must not be NaN");
    require(w.storage >= 0 && std::isfinite(w.storage), name + ": the wellbore storage must be finite and >= 0");
    well_at_[w.node] = static_cast<int>(k);
  }
  solved_.assign(n, 1);
  inc_bc_ = FlowBoundary(n);
  delta_.assign(n, 0.0);
  const std::size_t m = wells_.size();
  well_state_.resize(m);
  for (std::size_t k = 0; k < m; ++k)
    well_state_[k] = wells_[k].control == TransientWellControl::pressure ? WellState::pressure : WellState::rate;
  well_rate_.assign(m, 0.0);
  well_volume_.assign(m, 0.0);
  well_peak_time_.assign(m, 0.0);
  well_peak_.resize(m);
  for (std::size_t k = 0; k < m; ++k) well_peak_[k] = pressure_[wells_[k].node];
  segment_conductances(net_, law_, conductance_);
  node_storage(net_, law_.thickness, options_.compressibility, storage_);
  for (const TransientWell& w : wells_) storage_[w.node] += w.storage;
}

void TransientFlow::set_pore_volume_rate(std::span<const double> rate) {
  require(rate.empty() || rate.size() == net_.nodes.size(),
          std::to_string(rate.size()) + " pore-volume rates for " + std::to_string(net_.nodes.size()) + " nodes");
  for (double r : rate) require(std::isfinite(r), "pore-volume rates must be finite");
  pore_rate_.assign(rate.begin(), rate.end());
}

double TransientFlow::next_event(double t) const {
  double e = std::numeric_limits<double>::infinity();
  for (const TransientWell& w : wells_)
    if (w.shut_in_time > t) e = std::min(e, w.shut_in_time);
  return e;
}

double TransientFlow::cumulative_balance_relative() const {
  const double scale = std::max({std::abs(injected_), std::abs(stored_), std::abs(pore_), std::abs(outflow_)});
  return scale > 0 ? std::abs(injected_ - stored_ - pore_ - outflow_) / scale : 0.0;
}

// One solve of the increment system for the given well controls:
//   (S/(theta dt) + T) dp = (f - T p^n)/theta  at free nodes,
//   dp = p_fixed - p^n                          at fixed nodes.
bool TransientFlow::solve_once(const std::vector<WellState>& control, const std::vector<double>& well_q,
                               SolveReport& rep) {
  const std::size_t n = net_.nodes.size();
  const double theta = options_.theta;
  for (std::size_t i = 0; i < n; ++i) {
    inc_bc_.pressure[i] = bc_.is_fixed(i) ? bc_.pressure[i] - pressure_[i] : kNaN;
    inc_bc_.source[i] = 0.0;
  }
  for (std::size_t k = 0; k < wells_.size(); ++k) {
    const int node = wells_[k].node;
    if (control[k] == WellState::pressure) inc_bc_.pressure[node] = wells_[k].pressure - pressure_[node];
    if (control[k] == WellState::limited) inc_bc_.pressure[node] = wells_[k].pressure_limit - pressure_[node];
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (inc_bc_.is_fixed(i)) continue;
    double f = bc_.source[i] - (pore_rate_.empty() ? 0.0 : pore_rate_[i]);
    const int k = well_at_[i];
    if (k >= 0 && control[k] == WellState::rate) f += well_q[k];
    inc_bc_.source[i] = (f - flux_old_[i]) / theta;
  }
  // Warm start: the last step's increment (fixed entries are overwritten).
  rep = solver_->solve_with_diagonal(net_, inc_bc_, conductance_, diagonal_, delta_);
  factorizations_ += rep.refactorized;
  return rep.converged;
}

// After a solve: wells whose control no longer holds switch (each at most
// twice per step, so the loop ends). Volumes are over the step.
void TransientFlow::check_well_controls(std::vector<WellState>& control, std::vector<int>& switches,
                                        const std::vector<double>& well_q, double dt, bool& changed) const {
  changed = false;
  const double theta = options_.theta;
  for (std::size_t k = 0; k < wells_.size(); ++k) {
    const TransientWell& w = wells_[k];
    if (switches[k] >= 2 || !std::isfinite(w.pressure_limit) || !(well_q[k] > 0)) continue;
    const int node = w.node;
    if (!std::isfinite(delta_[node])) continue;
    const double p_new = pressure_[node] + delta_[node];
    const double slack = 1e-12 * std::max(std::abs(w.pressure_limit), std::abs(delta_[node]));
    WellState next = control[k];
    if (control[k] == WellState::rate) {
      if (p_new > w.pressure_limit + slack) next = WellState::limited;
    } else if (control[k] == WellState::limited) {
      // What holding the limit takes from the well over the step.
      double flux = flux_old_[node];
      for (std::size_t s = 0; s < net_.segments.size(); ++s) {
        const FlowSegment& g = net_.segments[s];
        if (g.a != node && g.b != node) continue;
        const int other = g.a == node ? g.b : g.a;
        if (conductance_[s] > 0 && std::isfinite(delta_[other]))
          flux += theta * conductance_[s] * (delta_[node] - delta_[other]);
      }
      const double r = pore_rate_.empty() ? 0.0 : pore_rate_[node];
      const double supply = storage_[node] * delta_[node] + dt * (flux + r);  // as in the balance
      const double target = well_q[k] * dt;
      if (supply > target * (1 + 1e-12)) next = WellState::rate;  // the limit no longer binds
      else if (supply < 0) next = WellState::closed;              // the neighbourhood is above the limit
    } else if (control[k] == WellState::closed) {
      if (p_new < w.pressure_limit - slack) next = WellState::limited;
    }
    if (next != control[k]) {
      control[k] = next;
      ++switches[k];
      changed = true;
    }
  }
}

TransientStepReport TransientFlow::step(double dt) {
  require(dt > 0 && std::isfinite(dt), "the time step must be finite and > 0 (got " + std::to_string(dt) + ")");
  const std::size_t n = net_.nodes.size(), m = net_.segments.size();
  require(n == pressure_.size(), "the network's node count changed from " + std::to_string(pressure_.size()) +
                                     " to " + std::to_string(n) + " (its topology must stay fixed)");
  const double theta = options_.theta;

  // Conductances and storage from the current apertures.
  segment_conductances(net_, law_, conductance_);
  node_storage(net_, law_.thickness, options_.compressibility, storage_);
  for (const TransientWell& w : wells_) storage_[w.node] += w.storage;
  diagonal_.resize(n);
  for (std::size_t i = 0; i < n; ++i) diagonal_[i] = storage_[i] / (theta * dt);

  // (T p^n)_i: net outflow of node i at the start of the step.
  flux_old_.assign(n, 0.0);
  for (std::size_t s = 0; s < m; ++s) {
    if (!(conductance_[s] > 0)) continue;
    const FlowSegment& g = net_.segments[s];
    const double q = conductance_[s] * (pressure_[g.a] - pressure_[g.b]);
    flux_old_[g.a] += q;
    flux_old_[g.b] -= q;
  }

  // Well controls and mean rates over the step.
  const std::size_t nw = wells_.size();
  std::vector<double> well_q(nw, 0.0);
  std::vector<WellState> control(nw);
  std::vector<int> switches(nw, 0);
  for (std::size_t k = 0; k < nw; ++k) {
    const TransientWell& w = wells_[k];
    if (w.control == TransientWellControl::pressure) {
      control[k] = time_ + 0.5 * dt < w.shut_in_time ? WellState::pressure : WellState::shut_in;
      continue;
    }
    const double open = std::clamp((w.shut_in_time - time_) / dt, 0.0, 1.0);
    if (!(open > 0)) {
      control[k] = WellState::shut_in;
      continue;
    }
    well_q[k] = w.rate * open;
    const bool was_limited = well_state_[k] == WellState::limited || well_state_[k] == WellState::closed;
    control[k] = was_limited && std::isfinite(w.pressure_limit) && well_q[k] > 0 ? well_state_[k] : WellState::rate;
  }

  TransientStepReport rep;
  rep.dt = dt;
  const int max_solves = 1 + 2 * static_cast<int>(nw);
  bool converged = true;
  for (;;) {
    converged = solve_once(control, well_q, rep.solve);
    ++rep.solves;
    rep.refactorized = rep.refactorized || rep.solve.refactorized;
    if (!converged || rep.solves >= max_solves) break;
    bool changed = false;
    check_well_controls(control, switches, well_q, dt, changed);
    if (!changed) break;
  }
  for (int s : switches) rep.switches += s;

  // Accept the step: pressures, fluxes over the step, volumes.
  flux_ = flux_old_;
  for (std::size_t s = 0; s < m; ++s) {
    if (!(conductance_[s] > 0)) continue;
    const FlowSegment& g = net_.segments[s];
    if (!std::isfinite(delta_[g.a]) || !std::isfinite(delta_[g.b])) continue;
    const double q = theta * conductance_[s] * (delta_[g.a] - delta_[g.b]);
    flux_[g.a] += q;
    flux_[g.b] -= q;
  }
  double injected = 0, stored = 0, pore = 0, outflow = 0, abs_stored = 0, abs_pore = 0;
  std::vector<double> well_v(nw, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    solved_[i] = std::isfinite(delta_[i]);
    if (!solved_[i]) continue;
    const double ds = storage_[i] * delta_[i];
    const double dv = dt * (pore_rate_.empty() ? 0.0 : pore_rate_[i]);
    stored += ds;
    pore += dv;
    abs_stored += std::abs(ds);
    abs_pore += std::abs(dv);
    const int k = well_at_[i];
    if (inc_bc_.is_fixed(i)) {
      const double supply = ds + dt * flux_[i] + dv;  // what the fixed pressure fed into node i
      if (k >= 0) {
        well_v[k] = supply;
        injected += supply;
      } else {
        outflow -= supply;
      }
    } else {
      injected += dt * bc_.source[i];
      if (k >= 0 && control[k] == WellState::rate) {
        well_v[k] = dt * well_q[k];
        injected += well_v[k];
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (solved_[i]) pressure_[i] += delta_[i];
  time_ += dt;
  ++steps_;
  for (std::size_t k = 0; k < nw; ++k) {
    well_state_[k] = control[k];
    well_volume_[k] += well_v[k];
    well_rate_[k] = well_v[k] / dt;
    const double p = pressure_[wells_[k].node];
    if (p > well_peak_[k]) {
      well_peak_[k] = p;
      well_peak_time_[k] = time_;
    }
  }
  injected_ += injected;
  stored_ += stored;
  pore_ += pore;
  outflow_ += outflow;

  rep.time = time_;
  rep.injected = injected;
  rep.stored = stored;
  rep.pore = pore;
  rep.outflow = outflow;
  rep.imbalance = injected - stored - pore - outflow;
  const double scale = std::max({std::abs(injected), std::abs(outflow), abs_stored, abs_pore});
  rep.balance_relative = scale > 0 ? std::abs(rep.imbalance) / scale : 0.0;
  max_step_balance_ = std::max(max_step_balance_, rep.balance_relative);
  rep.solve.converged = converged;
  return rep;
}

void TransientFlow::set_well(std::size_t k, const TransientWell& w) {
  require(k < wells_.size(), "no well " + std::to_string(k));
  require(w.node == wells_[k].node, "set_well cannot move well " + std::to_string(k) + " to another node");
  require(std::isfinite(w.rate) && std::isfinite(w.pressure), "well " + std::to_string(k) + ": rate and pressure must be finite");
  require(!std::isnan(w.pressure_limit) && !std::isnan(w.shut_in_time),
          "well " + std::to_string(k) + ": limit and shut-in must not be NaN");
  require(w.storage >= 0 && std::isfinite(w.storage),
          "well " + std::to_string(k) + ": the wellbore storage must be finite and >= 0");
  const bool to_pressure = w.control == TransientWellControl::pressure;
  if (to_pressure != (wells_[k].control == TransientWellControl::pressure))
    well_state_[k] = to_pressure ? WellState::pressure : WellState::rate;
  wells_[k] = w;
}

TransientFlow::State TransientFlow::state() const {
  State s;
  s.time = time_;
  s.pressure = pressure_;
  s.storage = storage_;
  s.conductance = conductance_;
  s.pore_rate = pore_rate_;
  s.delta = delta_;
  s.solved.assign(solved_.begin(), solved_.end());
  s.well_state = well_state_;
  s.well_rate = well_rate_;
  s.well_volume = well_volume_;
  s.well_peak = well_peak_;
  s.well_peak_time = well_peak_time_;
  for (const TransientWell& w : wells_)
    s.well_target.insert(s.well_target.end(), {w.rate, w.pressure, w.pressure_limit, w.shut_in_time, w.storage});
  s.injected = injected_;
  s.stored = stored_;
  s.pore = pore_;
  s.outflow = outflow_;
  s.max_step_balance = max_step_balance_;
  s.steps = steps_;
  s.factorizations = factorizations_;
  return s;
}

void TransientFlow::restore(const State& s) {
  const std::size_t n = net_.nodes.size(), m = wells_.size();
  require(s.pressure.size() == n && s.storage.size() == n && s.delta.size() == n && s.solved.size() == n &&
              (s.pore_rate.empty() || s.pore_rate.size() == n) && s.conductance.size() == net_.segments.size(),
          "a saved state of " + std::to_string(s.pressure.size()) + " nodes for a network of " + std::to_string(n));
  require(s.well_state.size() == m && s.well_rate.size() == m && s.well_volume.size() == m &&
              s.well_peak.size() == m && s.well_peak_time.size() == m && s.well_target.size() == 5 * m,
          "a saved state of " + std::to_string(s.well_state.size()) + " wells for " + std::to_string(m));
  time_ = s.time;
  pressure_ = s.pressure;
  storage_ = s.storage;
  conductance_ = s.conductance;
  pore_rate_ = s.pore_rate;
  delta_ = s.delta;
  solved_.assign(s.solved.begin(), s.solved.end());
  well_state_ = s.well_state;
  well_rate_ = s.well_rate;
  well_volume_ = s.well_volume;
  well_peak_ = s.well_peak;
  well_peak_time_ = s.well_peak_time;
  for (std::size_t k = 0; k < m; ++k) {
    const double* t = &s.well_target[5 * k];
    wells_[k].rate = t[0];
    wells_[k].pressure = t[1];
    wells_[k].pressure_limit = t[2];
    wells_[k].shut_in_time = t[3];
    wells_[k].storage = t[4];
  }
  injected_ = s.injected;
  stored_ = s.stored;
  pore_ = s.pore;
  outflow_ = s.outflow;
  max_step_balance_ = s.max_step_balance;
  steps_ = static_cast<std::size_t>(s.steps);
  factorizations_ = static_cast<std::size_t>(s.factorizations);
}

}  // namespace hfdem
