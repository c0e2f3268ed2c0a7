#pragma once
// Flows and mass balance of a solved network.
#include <span>
#include <vector>

#include "flow/boundary.hpp"
#include "flow/network.hpp"

namespace hfdem {

struct FlowBalance {
  std::vector<double> segment_flow;   // Q_s = C_s (p_a - p_b): positive from a to b; NaN if unsolved
  std::vector<double> boundary_flow;  // at fixed nodes: rate the fixed pressure feeds into the
                                      // network, sum_s Q_(i->j) (+ in, - out); 0 elsewhere
  std::vector<double> node_residual;  // at solved free nodes: q_i^s - sum_s Q_(i->j); 0 elsewhere
  double total_inflow = 0.0;          // boundary inflows + injections (>= 0)
  double total_outflow = 0.0;         // boundary outflows + extractions (>= 0)
  // inflow - outflow = sum of the free-node residuals (each segment's flow
  // cancels between its ends): ~0 when the solve is accurate.
  double imbalance = 0.0;
  double mass_balance_relative = 0.0;  // |imbalance| / max(inflow, outflow)
  // max over free nodes of the componentwise (Oettli-Prager) backward error
  // |r_i| / (|q_i^s| + sum_s C_s (|p_i| + |p_j|)): the residual relative to the
  // size of the terms of row i, ~1e-16 for a backward-stable solve. (Relative
  // to the net flow it would be meaningless at a dead end, where flow is 0.)
  double max_residual_relative = 0.0;
};

// Sources at fixed-pressure nodes are left out (the fixed pressure absorbs them).
void evaluate_balance(const FlowNetwork& net, const FlowBoundary& bc, std::span<const double> conductance,
                      std::span<const double> pressure, FlowBalance& out);

}  // namespace hfdem
