#pragma once
// Pressure and its gradient at particle centres from the pressures at the
// surrounding fracture intersections (the paper interpolates linearly).
// Scheme: a weighted linear least-squares fit over the valid nodes within a
// search radius of the point,
//   min sum_k w_k (p_k - p0 - g . (x_k - x))^2,  w_k = 1 / (|x_k - x|^2 + eps^2),
// gives p(x) = p0 and grad p(x) = g. The fit reproduces any linear field
// exactly (a test checks it), needs no mesh, and works on irregular networks.
// The fit's coefficients depend only on positions, so they are kept per
// particle as a stencil (p = sum c_k p_k, grad p = sum d_k p_k) and rebuilt
// when particles have moved or the set of valid nodes changed.
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec.hpp"

namespace hfdem {

class PressureStencils {
 public:
  // radius: search radius; at least 3 non-collinear nodes are needed per
  // point, the radius grows (x1.5) up to 4 times until they are found.
  void build(std::span<const Vec3> points, std::span<const Vec3> nodes, std::span<const std::uint8_t> valid,
             double radius);
  // value and gradient at point i.
  double value(std::size_t i, std::span<const double> p) const;
  Vec3 gradient(std::size_t i, std::span<const double> p) const;
  std::size_t size() const { return start_.empty() ? 0 : start_.size() - 1; }
  bool has(std::size_t i) const { return start_[i + 1] > start_[i]; }

 private:
  std::vector<std::uint32_t> start_, node_;
  std::vector<double> c_, dx_, dy_;
};

}  // namespace hfdem
