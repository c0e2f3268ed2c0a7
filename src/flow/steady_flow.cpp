#include "flow/steady_flow.hpp"

namespace hfdem {

void solve_steady_flow(const FlowNetwork& net, const FlowBoundary& bc, const CubicLaw& law,
                       const FluidProperties& fluid, FlowSolver& solver, FlowSolution& out) {
  segment_conductances(net, law, out.conductance);
  out.report = solver.solve(net, bc, out.conductance, out.pressure);
  out.head.resize(out.pressure.size());
  for (std::size_t i = 0; i < out.pressure.size(); ++i) out.head[i] = fluid.head(out.pressure[i]);
  evaluate_balance(net, bc, out.conductance, out.pressure, out.balance);
  out.ratios = aperture_ratios(net);
}

}  // namespace hfdem
