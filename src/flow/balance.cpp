#include "flow/balance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hfdem {

void evaluate_balance(const FlowNetwork& net, const FlowBoundary& bc, std::span<const double> conductance,
                      std::span<const double> pressure, FlowBalance& out) {
  const std::size_t n = net.nodes.size(), m = net.segments.size();
  out.segment_flow.assign(m, 0.0);
  out.boundary_flow.assign(n, 0.0);
  out.node_residual.assign(n, 0.0);
  std::vector<double> outflow(n, 0.0), magnitude(n, 0.0);  // sum_s Q_(i->j), sum_s C_s (|p_i| + |p_j|)
  for (std::size_t s = 0; s < m; ++s) {
    const FlowSegment& seg = net.segments[s];
    const double q = conductance[s] * (pressure[seg.a] - pressure[seg.b]);
    out.segment_flow[s] = std::isfinite(q) ? q : std::numeric_limits<double>::quiet_NaN();
    if (!std::isfinite(q)) continue;
    outflow[seg.a] += q;
    outflow[seg.b] -= q;
    const double m_ab = conductance[s] * (std::abs(pressure[seg.a]) + std::abs(pressure[seg.b]));
    magnitude[seg.a] += m_ab;
    magnitude[seg.b] += m_ab;
  }
  out.total_inflow = out.total_outflow = out.max_residual_relative = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(pressure[i])) continue;  // isolated: not solved
    if (bc.is_fixed(i)) {
      const double r = outflow[i];
      out.boundary_flow[i] = r;
      (r > 0 ? out.total_inflow : out.total_outflow) += std::abs(r);
      continue;
    }
    const double q = bc.source[i];
    (q > 0 ? out.total_inflow : out.total_outflow) += std::abs(q);
    const double r = q - outflow[i];
    out.node_residual[i] = r;
    const double scale = std::abs(q) + magnitude[i];
    if (scale > 0) out.max_residual_relative = std::max(out.max_residual_relative, std::abs(r) / scale);
  }
  out.imbalance = out.total_inflow - out.total_outflow;
  const double ref = std::max(out.total_inflow, out.total_outflow);
  out.mass_balance_relative = ref > 0 ? std::abs(out.imbalance) / ref : 0.0;
}

}  // namespace hfdem
