#pragma once
// Boundary conditions of the network flow problem (eqs. 19-21): fixed
// pressures at chosen nodes (Dirichlet) and prescribed source rates q_i^s.
#include <cmath>
#include <cstdint>
#include <vector>

#include "flow/network.hpp"

namespace hfdem {

struct FlowBoundary {
  std::vector<double> pressure;  // fixed pressure per node; NaN = free
  std::vector<double> source;    // q_i^s: rate into node i (+ injection, - extraction)

  FlowBoundary() = default;
  explicit FlowBoundary(std::size_t nodes) : pressure(nodes, std::nan("")), source(nodes, 0.0) {}
  std::size_t size() const { return pressure.size(); }
  bool is_fixed(std::size_t i) const { return !std::isnan(pressure[i]); }
  void fix(std::size_t i, double p) { pressure[i] = p; }
  void add_source(std::size_t i, double q) { source[i] += q; }
  std::size_t fixed_count() const;
};

// Fixes every node on any of `sides` (BoundarySide flags) at pressure p.
// Returns the number of nodes fixed.
std::size_t fix_sides(FlowBoundary& bc, const FlowNetwork& net, std::uint8_t sides, double p);

}  // namespace hfdem
