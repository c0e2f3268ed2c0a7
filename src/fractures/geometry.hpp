#pragma once
// Geometric primitives shared by the fracture and flow modules: the domain
// box, 2-D segment intersection and clipping (z ignored), and a uniform grid
// of bins used to find candidate pairs and to answer segment queries fast.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "core/vec.hpp"

namespace hfdem {

// Axis-aligned box. A 2-D domain uses x and y only (lo.z = hi.z is allowed).
struct DomainBox {
  Vec3 lo, hi;
  double width() const { return hi.x - lo.x; }
  double height() const { return hi.y - lo.y; }
  double diagonal_xy() const;
  bool contains_xy(const Vec3& p, double tol = 0.0) const;
  bool valid_xy() const { return hi.x > lo.x && hi.y > lo.y; }
};

// Sides of the domain, as bit flags (a corner node carries two).
enum BoundarySide : std::uint8_t {
  side_none = 0,
  side_xmin = 1,
  side_xmax = 2,
  side_ymin = 4,
  side_ymax = 8,
  side_zmin = 16,
  side_zmax = 32,
  sides_all_2d = 15,
};
const char* side_name(BoundarySide s);

// z-component of (b - a) x (c - a): > 0 when c is left of a->b.
constexpr double orient2d(const Vec3& a, const Vec3& b, const Vec3& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}
double length_xy(const Vec3& a, const Vec3& b);

// Intersection of segments p0p1 and q0q1 in the xy plane:
// p(t) = p0 + t (p1 - p0), q(u) = q0 + u (q1 - q0). Parameters within `slack`
// (in parameter units) outside [0, 1] are accepted and clamped, so that a
// fracture ending on another one within round-off still meets it. Parallel
// (including collinear) segments give nullopt.
struct SegmentCrossing {
  double t = 0, u = 0;
  Vec3 point;
};
std::optional<SegmentCrossing> intersect_segments_xy(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                                     const Vec3& q1, double slack_t = 0.0,
                                                     double slack_u = 0.0);

// Liang-Barsky clipping of a -> b to the box (xy). Returns the parameter range
// [t0, t1] inside, and which side (if any) limited each end.
struct ClipRange {
  double t0 = 0, t1 = 1;
  BoundarySide side0 = side_none, side1 = side_none;
};
std::optional<ClipRange> clip_segment_xy(const Vec3& a, const Vec3& b, const DomainBox& box);

// Point on segment a-b nearest to p (xy), as the parameter t in [0, 1].
double project_on_segment_xy(const Vec3& p, const Vec3& a, const Vec3& b);

// A uniform grid of square (2-D) or cubic (3-D) bins over a box, holding item
// ids in compressed rows (cell -> items). Built once, then read-only: queries
// are safe from many threads at once.
class BinGrid {
 public:
  BinGrid() = default;
  // dims = 2 or 3; cell = bin edge length (> 0). The box is padded slightly.
  BinGrid(const Vec3& lo, const Vec3& hi, double cell, int dims);

  // Cell-coordinate range covered by an axis-aligned box (clamped to the grid).
  struct Range {
    int i0, i1, j0, j1, k0, k1;
  };
  Range range(const Vec3& lo, const Vec3& hi) const;
  int cell_index(int i, int j, int k) const { return (k * ny_ + j) * nx_ + i; }
  int cell_count() const { return nx_ * ny_ * nz_; }
  double cell_size() const { return cell_; }
  bool empty() const { return start_.empty(); }

  // Two-pass build: for every item the caller lists the cells it touches
  // (a cell listed twice for the same item is stored once).
  // `cells_of(item, emit)` calls emit(cell) for each touched cell.
  template <class CellsOf>
  void build(int item_count, CellsOf&& cells_of);

  // Items of one cell.
  std::pair<const int*, const int*> items(int cell) const {
    return {items_.data() + start_[cell], items_.data() + start_[cell + 1]};
  }

  // Cells touched by a straight piece a-b: the bounding boxes of sub-pieces no
  // longer than one cell, so a long oblique segment is not given its whole box.
  template <class Emit>
  void cells_along(const Vec3& a, const Vec3& b, Emit&& emit) const;

 private:
  Vec3 lo_;
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0, nz_ = 1;
  std::vector<int> start_, items_;
};

template <class CellsOf>
void BinGrid::build(int item_count, CellsOf&& cells_of) {
  const int n = cell_count();
  std::vector<int> count(static_cast<std::size_t>(n) + 1, 0), last(static_cast<std::size_t>(n), -1);
  for (int it = 0; it < item_count; ++it)
    cells_of(it, [&](int c) {
      if (last[c] == it) return;
      last[c] = it;
      ++count[c + 1];
    });
  for (int c = 0; c < n; ++c) count[c + 1] += count[c];
  start_ = count;
  items_.assign(static_cast<std::size_t>(count[n]), 0);
  std::fill(last.begin(), last.end(), -1);
  for (int it = 0; it < item_count; ++it)
    cells_of(it, [&](int c) {
      if (last[c] == it) return;
      last[c] = it;
      items_[count[c]++] = it;
    });
}

template <class Emit>
void BinGrid::cells_along(const Vec3& a, const Vec3& b, Emit&& emit) const {
  const double len = norm(b - a);
  const int pieces = std::max(1, static_cast<int>(std::ceil(len / cell_)));
  for (int p = 0; p < pieces; ++p) {
    const Vec3 s = a + (b - a) * (static_cast<double>(p) / pieces);
    const Vec3 e = a + (b - a) * (static_cast<double>(p + 1) / pieces);
    const Vec3 lo{std::min(s.x, e.x), std::min(s.y, e.y), std::min(s.z, e.z)};
    const Vec3 hi{std::max(s.x, e.x), std::max(s.y, e.y), std::max(s.z, e.z)};
    const Range r = range(lo, hi);
    for (int k = r.k0; k <= r.k1; ++k)
      for (int j = r.j0; j <= r.j1; ++j)
        for (int i = r.i0; i <= r.i1; ++i) emit(cell_index(i, j, k));
  }
}

}  // namespace hfdem
