#pragma once
// The stimulated region of a coupled run: the part of the rock around the
// network's nodes whose permeability rose by more than a factor. Each node
// stands for its porosity cell (coupling/porosity.hpp: a square of side
// `cell` in 2-D, a cube in 3-D, centred on the node); a node is stimulated
// when its fracture permeability k = e^2/12 (eq. 11) exceeds `factor` times
// its initial value, i.e. (e / e0)^2 > factor. The region is the union of
// the stimulated nodes' cells (overlapping cells counted once): an area per
// unit thickness in 2-D, a volume in 3-D.
#include <array>
#include <vector>

#include "flow/network.hpp"

namespace hfdem {

struct StimulatedRegion {
  double factor = 2.0;
  double cell = 0.0;
  int dim = 2;
  std::size_t nodes = 0;  // stimulated nodes
  double measure = 0.0;   // area (2-D) or volume (3-D) of the union of their cells
  Vec3 lo, hi;            // bounding box of the union (lo = hi = 0 when empty)
};

StimulatedRegion stimulated_region(const FlowNetwork& net, double cell, double factor, int dim = 2);

// Exact measure of a union of axis-aligned boxes in d = 1, 2, 3 dimensions
// (box b spans [lo[b][i], hi[b][i]] along axis i < d): sweep along the first
// axis, the union of the boxes over each slab by recursion, intervals merged
// in 1-D. O(n^d log n).
double union_measure(const std::vector<std::array<double, 3>>& lo, const std::vector<std::array<double, 3>>& hi,
                     int dim);

}  // namespace hfdem
