#pragma once
// The lattice conjugate to the particle assembly (2-D): pores are the
// triangles of the Delaunay triangulation of the particle centres, and each
// triangle edge (a particle pair: a bond, a contact or a gap) is the throat
// between the two pores on either side of it. Geometry only; the flow on it
// is coupling/lattice_flow.hpp.
//
// Triangulation: CGAL's Delaunay_triangulation_2 with exact predicates
// (robust for the cocircular points of regular packings). Pores and edges
// are numbered in a canonical order (by the sorted particle ids), so the
// lattice does not depend on CGAL's insertion order or on the memory order
// of the particles.
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec.hpp"
#include "particles/particles.hpp"

namespace hfdem {

struct PoreLattice {
  struct Pore {
    std::array<std::int64_t, 3> particle;  // particle ids, counter-clockwise
  };
  struct Edge {
    std::int64_t a = -1, b = -1;  // particle ids, a < b
    int left = -1, right = -1;    // adjacent pores (right = -1: an edge of the convex hull)
  };
  std::vector<Pore> pores;
  std::vector<Edge> edges;
};

// Delaunay triangulation of the particle centres (x, y). Needs at least three
// particles, not all on a line; throws std::invalid_argument otherwise.
PoreLattice build_pore_lattice(const Particles& p);

// Area of a triangle pore not covered by its three discs: the triangle area
// minus the three sectors theta_k r_k^2 / 2 (theta_k the triangle's angle at
// k), >= 0. Discs that overlap each other inside the triangle make the
// sectors overlap, which this form counts twice: the result is then clamped
// at 0 (a closed pore).
double pore_area(const Vec3& xa, double ra, const Vec3& xb, double rb, const Vec3& xc, double rc);

// Force (per unit thickness) of a uniform pressure p in the triangle pore on
// each of its three discs. The wetted part of disc a is its arc inside the
// triangle, between the points where its circle meets edges ab and ac; the
// net force of a uniform pressure on an arc is p times the chord between its
// ends, normal to it and pointing into the disc. Radii longer than the
// edge are cut to it. For a disc surrounded by pores of one pressure the
// chords close a polygon and the net force is zero.
std::array<Vec3, 3> pore_pressure_forces(const Vec3& xa, double ra, const Vec3& xb, double rb, const Vec3& xc,
                                         double rc, double p);

}  // namespace hfdem
