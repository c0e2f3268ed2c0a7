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

// Carries a shear vector into the current tangent plane, keeping its length:
// the tilt of the plane only. Exact in 2-D (there the plane is a line and
// the pair turns about z only); in 3-D the history is carried by PlaneTurn.
inline Vec3 rotate_into_plane(const Vec3& s, const Vec3& n) {
  double len2 = norm2(s);
  if (len2 == 0) return s;
  Vec3 t = tangential(s, n);
  double tl2 = norm2(t);
  return tl2 > 0 ? t * std::sqrt(len2 / tl2) : Vec3{};
}

// The rotation that carries a pair's history vectors (shear force, bending
// moment, shear displacement: vectors in the contact plane, attached to the
// pair) from the last step's contact plane into this step's. The contact
// plane turns with the pair: by the tilt of its normal, n0 -> n, and by the
// pair's spin about the normal (PFC3D: a second rotation about n by the
// mean spin (w_i + w_j)/2 . n dt). Without the second part a pair spinning
// about its normal would keep its shear force fixed in space while the
// particles turn under it (not objective).
//
// 3-D, exact for a rigid rotation of the pair (a pair turning as one body
// through R(a, phi) over the step, with the mean spin w = phi a/dt, gets
// its history turned by exactly R): R = T(n, beta) S(n0 -> n), with
//   S the smallest rotation taking n0 to n (axis n0 x n):
//     S v = v + u x v + u x (u x v)/(1 + c),  u = n0 x n, c = n0 . n;
//   T the rotation about n by the twist beta of R (its swing-twist
//   decomposition): with h = |w| dt/2, the twist's half-angle quaternion is
//   (cos h, sin h (a . n)) normalised, so
//     qw = cos h,  qz = (dt/2) (sin h/h) (w . n),
//     cos beta = (qw^2 - qz^2)/(qw^2 + qz^2),  sin beta = 2 qw qz/(qw^2 + qz^2)
//   (beta = |w| dt (a . n) to first order, PFC's angle; the exact form
//   makes a rigidly spinning pair objective to round-off at any step).
// n0 is the normal of the pair's last evaluation, kept with its history;
// n0 = 0 (never evaluated) falls back to the projection.
// 2-D keeps rotate_into_plane: there w . n = 0 and the projection is exact,
// so 2-D results are bit for bit those of the tilt-only form.
// Exactly antisymmetric under i <-> j (n0, n and the history change sign,
// the mean spin does not), as the memory-order invariance needs.
struct PlaneTurn {
  Vec3 n, u;
  double inv1c = 0;      // 1/(1 + c)
  double cb = 1, sb = 0;  // twist
  bool exact = false;    // false: projection only (2-D, no previous normal)
  bool twist = false;

  Vec3 apply(const Vec3& s) const {
    if (!exact) return rotate_into_plane(s, n);
    if (norm2(s) == 0) return s;
    const Vec3 us = cross(u, s);
    Vec3 r = s + us + cross(u, us) * inv1c;
    if (twist) r = r * cb + cross(n, r) * sb;
    return r;
  }
};

// three: a 3-D model; n0 the normal of the last evaluation (or 0), n the
// current one; wi, wj the spins over the step, dt the step (0: no turn).
inline PlaneTurn plane_turn(bool three, const Vec3& n0, const Vec3& n, const Vec3& wi, const Vec3& wj, double dt) {
  PlaneTurn t;
  t.n = n;
  if (!three) return t;
  const double c = dot(n0, n);
  // n0 unset (0: c = 0), or a turn by more than 60 degrees, which no stable
  // step makes (and NaN): projection.
  if (!(c > 0.5)) return t;
  t.exact = true;
  t.u = cross(n0, n);
  t.inv1c = 1 / (1 + c);
  const Vec3 w = (wi + wj) * 0.5;
  const double wn = dot(w, n);
  if (wn == 0 || dt == 0) return t;
  const double h2 = 0.25 * norm2(w) * dt * dt;
  double cosh_, sinc;
  if (h2 < 1e-4) {  // series: the first term left out is below 1e-25
    cosh_ = 1 - h2 / 2 * (1 - h2 / 12 * (1 - h2 / 30 * (1 - h2 / 56)));
    sinc = 1 - h2 / 6 * (1 - h2 / 20 * (1 - h2 / 42 * (1 - h2 / 72)));
  } else {
    const double h = std::sqrt(h2);
    cosh_ = std::cos(h);
    sinc = std::sin(h) / h;
  }
  const double qw = cosh_, qz = 0.5 * dt * sinc * wn;
  const double q2 = qw * qw + qz * qz;
  t.cb = (qw * qw - qz * qz) / q2;
  t.sb = 2 * qw * qz / q2;
  t.twist = true;
  return t;
}

}  // namespace hfdem
