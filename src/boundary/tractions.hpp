#pragma once
// A prescribed normal stress on the sides of the rock applied as tractions
// on its boundary particles (seed/NOTES.md: "servo-controlled walls (or
// boundary-particle tractions)"). The particles whose surface lies within a
// band of each side share the side's force sigma x (side length x thickness)
// in proportion to their diameters, pushing inward. A dead load: the forces
// are fixed at set-up (small-strain assumption), so unlike a wall the stress
// never concentrates on the few particles that stick out of a perturbed
// packing.
#include <cstdint>
#include <vector>

#include "particles/particles.hpp"

namespace hfdem {

struct BoundaryTractions {
  std::vector<std::uint32_t> particle;
  std::vector<Vec3> force;
  bool empty() const { return particle.empty(); }
  void apply(Particles& p) const {
    for (std::size_t k = 0; k < particle.size(); ++k) p.f[particle[k]] += force[k];
  }
};

// stress[axis] >= 0 (compression) on both sides normal to that axis; band in
// mean diameters; thickness is the out-of-plane size in 2-D.
BoundaryTractions make_boundary_tractions(const Particles& p, const Vec3& stress, double band, double thickness);

}  // namespace hfdem
