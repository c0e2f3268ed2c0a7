#pragma once
// Geometry and relative motion of a pair of particles (shared by contacts
// and bonds). Convention for the whole code: n points from i to j; the
// overlap U = R_i + R_j - d is positive in compression; the contact point
// lies U/2 inside each surface; forces are stored as the force on j (the
// force on i is its negative, Newton's third law holds exactly).
#include <cmath>

#include "core/vec.hpp"

namespace hfdem {

struct PairGeometry {
  Vec3 n;          // unit normal from i to j
  double dist;     // centre distance
  double overlap;  // R_i + R_j - d (negative: gap)
  Vec3 ci, cj;     // contact point relative to the centre of i and of j
};

inline PairGeometry pair_geometry(const Vec3& xi, const Vec3& xj, double ri, double rj) {
  PairGeometry g;
  Vec3 d = xj - xi;
  g.dist = norm(d);
  g.n = g.dist > 0 ? d / g.dist : Vec3{1, 0, 0};
  g.overlap = ri + rj - g.dist;
  g.ci = g.n * (ri - 0.5 * g.overlap);
  g.cj = -g.n * (rj - 0.5 * g.overlap);
  return g;
}

// Velocity of j relative to i at the contact point.
inline Vec3 contact_velocity(const PairGeometry& g, const Vec3& vi, const Vec3& wi, const Vec3& vj, const Vec3& wj) {
  return (vj + cross(wj, g.cj)) - (vi + cross(wi, g.ci));
}

// Tangential part of a vector.
inline Vec3 tangential(const Vec3& v, const Vec3& n) { return v - n * dot(v, n); }

// Carries a shear vector into the current tangent plane, keeping its length
// (the contact plane rotates with the pair; PFC does the same).
inline Vec3 rotate_into_plane(const Vec3& s, const Vec3& n) {
  double len2 = norm2(s);
  if (len2 == 0) return s;
  Vec3 t = tangential(s, n);
  double tl2 = norm2(t);
  return tl2 > 0 ? t * std::sqrt(len2 / tl2) : Vec3{};
}

}  // namespace hfdem
