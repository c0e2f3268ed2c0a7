#include "flow/boundary.hpp"

namespace hfdem {

std::size_t FlowBoundary::fixed_count() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < pressure.size(); ++i) n += is_fixed(i);
  return n;
}

std::size_t fix_sides(FlowBoundary& bc, const FlowNetwork& net, std::uint8_t sides, double p) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < net.nodes.size(); ++i)
    if (net.nodes[i].sides & sides) {
      bc.fix(i, p);
      ++n;
    }
  return n;
}

}  // namespace hfdem
