#pragma once
// One steady network-flow step, as the coupling calls it every time step:
// conductances from the current node apertures (eqs. 8, 12), the solve
// (eqs. 19-21), heads, segment flows, mass balance and the eq. 22 ratios.
#include <vector>

#include "flow/balance.hpp"
#include "flow/laws.hpp"
#include "flow/network.hpp"
#include "flow/solver.hpp"

namespace hfdem {

struct FlowSolution {
  std::vector<double> conductance;  // C_s per segment
  std::vector<double> pressure;     // per node (NaN in isolated components); also the next warm start
  std::vector<double> head;         // p / (rho_f g) per node (NaN when g = 0)
  FlowBalance balance;
  SolveReport report;
  ApertureRatios ratios;
};

// Reuses the buffers of `out` (call it again with the same `out` and solver
// after the apertures change: the pattern and symbolic factorisation are kept).
void solve_steady_flow(const FlowNetwork& net, const FlowBoundary& bc, const CubicLaw& law,
                       const FluidProperties& fluid, FlowSolver& solver, FlowSolution& out);

}  // namespace hfdem
