#pragma once
// Local porosity at fracture intersections (paper Fig. 3; seed/NOTES.md):
//   phi = 1 - (solid volume of particles inside the cell) / (cell volume)
// with each particle's volume shared among cells by overlap, not by centre.
// The cell is a square (2-D; unit thickness) of side `cell` centred on the
// intersection. The overlap of a disc with a rectangle is integrated along x
// in the angle variable (x = c.x + r cos t) with a composite Gauss-Legendre
// rule split at the kinks of the integrand (error below 1e-13 of pi r^2).
#include <vector>

#include "particles/particles.hpp"

namespace hfdem {

// Area of the intersection of the disc (c, r) with [x0, x1] x [y0, y1].
double disc_rectangle_overlap(const Vec3& c, double r, double x0, double x1, double y0, double y1);

class PorosityProbe {
 public:
  PorosityProbe(std::vector<Vec3> centres, double cell) : centres_(std::move(centres)), cell_(cell) {}
  // Porosity of every cell for the current particle positions.
  void evaluate(const Particles& p, std::vector<double>& phi);
  double cell() const { return cell_; }
  const std::vector<Vec3>& centres() const { return centres_; }

 private:
  std::vector<Vec3> centres_;
  double cell_;
  std::vector<std::uint32_t> bin_start_, bin_items_;
};

}  // namespace hfdem
