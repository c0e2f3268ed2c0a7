#pragma once
// Transient flow in the fracture network: the steady network equations of
// eqs. 19-21 with fluid storage at the nodes (the paper's future work).
//
// Mass balance of the fluid around node i (volume of the fracture pieces
// around it V_i, fluid compressibility c_f, linearised in p):
//
//   S_i dp_i/dt + sum_j C_ij (p_i - p_j) = q_i - r_i
//
//   S_i = c_f W sum_s (L_s / 2) (e_a + e_b) / 2 + c_f V_i  (+ wellbore storage of a well at i)
//
// (V_i = FlowNode::volume, a lattice pore's own volume; 0 in a fracture network)
//
// C_ij the cubic-law conductance of segment (i, j) (eq. 20), q_i the source
// (+ injection), r_i = dV_i/dt the rate at which the pore volume around i
// grows (given by the coupling; + draws fluid, lowering the pressure). Half of
// each adjacent segment's fluid volume (its wedge volume L W (e_a + e_b)/2) is
// lumped at each end node. For a single fracture of uniform aperture e this
// is p_t = D p_xx with storage e W c_f and conductance e^3 W / (12 mu) per
// unit length: D = e^2 / (12 mu c_f).
//
// Time stepping is the theta method (theta = 1 backward Euler, 1/2
// Crank-Nicolson), solved for the increment dp = p^{n+1} - p^n:
//
//   (S / (theta dt) + T) dp = (f - T p^n) / theta,    f = q - r (step means)
//
// with the same sparse machinery as the steady solve (FlowSolver, diagonal
// term S/(theta dt)); the pattern is kept, and the factorisation is reused
// while dt, the conductances and the storage stay the same. The increment
// form keeps the round-off relative to the change of pressure, not to its
// level, so the per-step mass balance holds to ~1e-14. As dt -> infinity a
// step is the steady solve.
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "flow/boundary.hpp"
#include "flow/laws.hpp"
#include "flow/network.hpp"
#include "flow/solver.hpp"

namespace hfdem {

// S_i = c_f W sum_s (L_s/2) (e_a + e_b)/2 over the segments s at node i, plus
// c_f FlowNode::volume, from
// the current node apertures. `out` is resized to the node count.
void node_storage(const FlowNetwork& net, double thickness, double compressibility, std::vector<double>& out);

struct TransientOptions {
  double compressibility = 0.0;  // c_f [1 / stress], >= 0
  double theta = 1.0;            // 1: backward Euler (first order), 0.5: Crank-Nicolson (second order); in [0.5, 1]
};

enum class TransientWellControl { rate, pressure };

struct TransientWell {
  int node = -1;
  TransientWellControl control = TransientWellControl::rate;
  double rate = 0.0;      // rate control: target rate (volume / time, + injection)
  double pressure = 0.0;  // pressure control: prescribed pressure
  // Rate control with rate > 0: the well pressure never exceeds this; while
  // the target rate would push it higher the well is held at the limit (and
  // injects less), and it returns to the target rate when that no longer
  // needs more than the limit.
  double pressure_limit = std::numeric_limits<double>::infinity();
  // From this time on the well is closed (rate 0, the node free). A rate
  // well's injected volume over a step that contains the shut-in is exact
  // (rate x the open part of the step); a pressure well is open during a step
  // whose midpoint lies before the shut-in (end steps on it: next_event()).
  double shut_in_time = std::numeric_limits<double>::infinity();
  double storage = 0.0;   // wellbore storage added to S at the node [volume / stress], >= 0
};

// How a well ran during the last step.
enum class WellState {
  rate,     // at its target rate (or the open part of it)
  limited,  // held at its pressure limit
  closed,   // rate 0 because its neighbourhood is above the limit already
  pressure, // at its prescribed pressure
  shut_in,  // shut in
};
const char* well_state_name(WellState s);

struct TransientStepReport {
  double time = 0.0;          // at the end of the step
  double dt = 0.0;
  SolveReport solve;          // of the step's last solve
  int solves = 0;             // > 1 when a well switched control and the step was solved again
  int switches = 0;           // control switches of wells during the step
  bool refactorized = false;  // any solve of the step refactorised the matrix
  // Volumes during the step (the balance injected = stored + pore + outflow):
  double injected = 0.0;   // by wells (rate x dt or what a pressure held) and by the sources of the boundary
  double stored = 0.0;     // sum_i S_i dp_i
  double pore = 0.0;       // sum_i r_i dt
  double outflow = 0.0;    // out through fixed-pressure (boundary) nodes, net (+ out)
  double imbalance = 0.0;  // injected - stored - pore - outflow
  // |imbalance| / max(|injected|, |outflow|, sum_i |S_i dp_i|, sum_i |r_i| dt)
  double balance_relative = 0.0;
};

class TransientFlow {
 public:
  // What later steps read (checkpoints): the pressures, the warm start, the
  // wells' controls and counters, the cumulative volumes. Conductances and
  // storage are recomputed at each step.
  struct State {
    double time = 0;
    std::vector<double> pressure, storage, conductance, pore_rate, delta;
    std::vector<std::uint8_t> solved;
    std::vector<WellState> well_state;
    std::vector<double> well_rate, well_volume, well_peak, well_peak_time;
    std::vector<double> well_target;  // per well: rate, pressure, pressure_limit, shut_in_time, storage
    double injected = 0, stored = 0, pore = 0, outflow = 0, max_step_balance = 0;
    std::uint64_t steps = 0, factorizations = 0;
  };
  State state() const;
  // Throws std::invalid_argument when the sizes do not fit the network and wells.
  void restore(const State& s);

  // `net` must outlive this object. Its node apertures and segments may
  // change between steps (conductances and storage are recomputed each
  // step, the solver rebuilds its pattern when the segments change); its
  // nodes must stay the same. `bc`: fixed pressures (e.g. the domain sides)
  // and constant sources besides the wells; a well node must not be fixed
  // in `bc`.
  // `initial_pressure`: one value per node (empty: 0 everywhere); fixed nodes
  // take their fixed value from the first step on (a step change).
  // `solver`: nullptr for LDL^T. Throws std::invalid_argument for bad input.
  TransientFlow(const FlowNetwork& net, FlowBoundary bc, std::vector<TransientWell> wells, CubicLaw law,
                TransientOptions options, std::unique_ptr<FlowSolver> solver = nullptr,
                std::vector<double> initial_pressure = {});

  // Advances by dt > 0. Wells over their pressure limit switch control and
  // the step is solved again (each well switches at most twice per step).
  // The step is taken even when the solve did not converge (an iterative
  // solver at its iteration limit): check report.solve.converged.
  TransientStepReport step(double dt);

  // r_i = dV_i/dt per node [volume / time] (+: the pore volume around i
  // grows, which draws fluid), the mean over the coming steps; stays until
  // set again. Empty: none.
  void set_pore_volume_rate(std::span<const double> rate);

  // Changes well k from the next step on (a new rate, pressure, limit or
  // shut-in time: a rate schedule); the node must stay the same.
  void set_well(std::size_t k, const TransientWell& well);

  // The first shut-in time of a well after `t` (infinity if none): a driver
  // ends a step there so that a pressure well shuts in exactly.
  double next_event(double t) const;

  double time() const { return time_; }
  const std::vector<double>& pressure() const { return pressure_; }
  // Storage S_i and conductances C_s of the last step (of the start, before one).
  const std::vector<double>& storage() const { return storage_; }
  const std::vector<double>& conductance() const { return conductance_; }
  const FlowBoundary& boundary() const { return bc_; }
  const std::vector<TransientWell>& wells() const { return wells_; }
  const FlowSolver& solver() const { return *solver_; }
  // False for nodes of components with neither a fixed pressure nor storage
  // in the last step: their pressure was not solved and keeps its last value.
  bool solved(std::size_t node) const { return solved_[node] != 0; }

  double well_pressure(std::size_t k) const { return pressure_[wells_[k].node]; }
  double well_rate(std::size_t k) const { return well_rate_[k]; }      // mean over the last step
  double well_volume(std::size_t k) const { return well_volume_[k]; }  // injected since the start
  WellState well_state(std::size_t k) const { return well_state_[k]; }
  double well_peak_pressure(std::size_t k) const { return well_peak_[k]; }  // highest well pressure so far
  double well_peak_time(std::size_t k) const { return well_peak_time_[k]; }

  // Cumulative volumes since the start: injected = stored + pore + outflow.
  double injected_volume() const { return injected_; }
  double stored_volume() const { return stored_; }
  double pore_volume_change() const { return pore_; }
  double outflow_volume() const { return outflow_; }
  // |injected - stored - pore - outflow| / max(|injected|, |stored|, |pore|, |outflow|) (0 when all are 0).
  double cumulative_balance_relative() const;
  double max_step_balance_relative() const { return max_step_balance_; }
  std::size_t steps() const { return steps_; }
  std::size_t factorizations() const { return factorizations_; }

 private:
  bool solve_once(const std::vector<WellState>& control, const std::vector<double>& well_q, SolveReport& rep);
  void check_well_controls(std::vector<WellState>& control, std::vector<int>& switches,
                           const std::vector<double>& well_q, double dt, bool& changed) const;

  const FlowNetwork& net_;
  FlowBoundary bc_;
  std::vector<TransientWell> wells_;
  CubicLaw law_;
  TransientOptions options_;
  std::unique_ptr<FlowSolver> solver_;

  double time_ = 0.0;
  std::vector<double> pressure_, storage_, conductance_, pore_rate_;
  std::vector<char> solved_;
  std::vector<int> well_at_;  // node -> well index or -1

  // Scratch of a step.
  FlowBoundary inc_bc_;                // increments at fixed nodes, sources of the increment system
  std::vector<double> diagonal_, delta_, flux_old_, flux_;

  std::vector<WellState> well_state_;
  std::vector<double> well_rate_, well_volume_, well_peak_, well_peak_time_;
  double injected_ = 0.0, stored_ = 0.0, pore_ = 0.0, outflow_ = 0.0;
  double max_step_balance_ = 0.0;
  std::size_t steps_ = 0, factorizations_ = 0;
};

}  // namespace hfdem
