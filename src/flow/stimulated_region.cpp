#include "flow/stimulated_region.hpp"

#include <algorithm>
#include <cmath>

namespace hfdem {

namespace {

using Box = std::pair<std::array<double, 3>, std::array<double, 3>>;

double measure_axis(std::vector<Box>& boxes, int axis, int dim) {
  if (boxes.empty()) return 0.0;
  if (axis == dim - 1) {  // 1-D: merge intervals
    std::sort(boxes.begin(), boxes.end(), [axis](const Box& a, const Box& b) { return a.first[axis] < b.first[axis]; });
    double total = 0, a = boxes[0].first[axis], b = boxes[0].second[axis];
    for (const Box& x : boxes) {
      if (x.first[axis] > b) {
        total += b - a;
        a = x.first[axis];
        b = x.second[axis];
      } else {
        b = std::max(b, x.second[axis]);
      }
    }
    return total + (b - a);
  }
  std::vector<double> cuts;
  for (const Box& x : boxes) cuts.push_back(x.first[axis]), cuts.push_back(x.second[axis]);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  double total = 0;
  std::vector<Box> slab;
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
    const double x0 = cuts[c], x1 = cuts[c + 1];
    slab.clear();
    for (const Box& x : boxes)
      if (x.first[axis] <= x0 && x.second[axis] >= x1) slab.push_back(x);
    if (!slab.empty()) total += (x1 - x0) * measure_axis(slab, axis + 1, dim);
  }
  return total;
}

}  // namespace

double union_measure(const std::vector<std::array<double, 3>>& lo, const std::vector<std::array<double, 3>>& hi,
                     int dim) {
  std::vector<Box> boxes;
  for (std::size_t b = 0; b < lo.size(); ++b) {
    bool empty = false;
    for (int i = 0; i < dim; ++i) empty = empty || !(hi[b][i] > lo[b][i]);
    if (!empty) boxes.emplace_back(lo[b], hi[b]);
  }
  return measure_axis(boxes, 0, dim);
}

StimulatedRegion stimulated_region(const FlowNetwork& net, double cell, double factor, int dim) {
  StimulatedRegion r;
  r.factor = factor;
  r.cell = cell;
  r.dim = dim == 3 ? 3 : 2;
  std::vector<std::array<double, 3>> lo, hi;
  const double h = 0.5 * cell;
  for (const FlowNode& n : net.nodes) {
    if (!(n.initial_aperture > 0)) continue;
    const double ratio = n.aperture / n.initial_aperture;
    if (!(ratio * ratio > factor)) continue;  // k / k0 = (e / e0)^2, eq. 11
    lo.push_back({n.position.x - h, n.position.y - h, n.position.z - h});
    hi.push_back({n.position.x + h, n.position.y + h, n.position.z + h});
  }
  r.nodes = lo.size();
  if (lo.empty() || !(cell > 0)) return r;
  r.measure = union_measure(lo, hi, r.dim);
  r.lo = {lo[0][0], lo[0][1], r.dim == 3 ? lo[0][2] : 0.0};
  r.hi = {hi[0][0], hi[0][1], r.dim == 3 ? hi[0][2] : 0.0};
  for (std::size_t b = 1; b < lo.size(); ++b) {
    r.lo.x = std::min(r.lo.x, lo[b][0]), r.lo.y = std::min(r.lo.y, lo[b][1]);
    r.hi.x = std::max(r.hi.x, hi[b][0]), r.hi.y = std::max(r.hi.y, hi[b][1]);
    if (r.dim == 3) r.lo.z = std::min(r.lo.z, lo[b][2]), r.hi.z = std::max(r.hi.z, hi[b][2]);
  }
  return r;
}

}  // namespace hfdem
