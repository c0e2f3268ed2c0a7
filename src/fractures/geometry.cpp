#include "fractures/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace hfdem {

double DomainBox::diagonal_xy() const { return std::hypot(width(), height()); }

bool DomainBox::contains_xy(const Vec3& p, double tol) const {
  return p.x >= lo.x - tol && p.x <= hi.x + tol && p.y >= lo.y - tol && p.y <= hi.y + tol;
}

const char* side_name(BoundarySide s) {
  switch (s) {
    case side_xmin: return "xmin";
    case side_xmax: return "xmax";
    case side_ymin: return "ymin";
    case side_ymax: return "ymax";
    case side_zmin: return "zmin";
    case side_zmax: return "zmax";
    default: return "none";
  }
}

double length_xy(const Vec3& a, const Vec3& b) { return std::hypot(b.x - a.x, b.y - a.y); }

std::optional<SegmentCrossing> intersect_segments_xy(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                                     const Vec3& q1, double slack_t, double slack_u) {
  // Solve p0 + t r = q0 + u s with r = p1 - p0, s = q1 - q0 (2-D cross products).
  const double rx = p1.x - p0.x, ry = p1.y - p0.y;
  const double sx = q1.x - q0.x, sy = q1.y - q0.y;
  const double denom = rx * sy - ry * sx;
  const double scale = std::hypot(rx, ry) * std::hypot(sx, sy);
  if (!(std::abs(denom) > 1e-12 * scale)) return std::nullopt;  // parallel or degenerate
  const double wx = q0.x - p0.x, wy = q0.y - p0.y;
  const double t = (wx * sy - wy * sx) / denom;
  const double u = (wx * ry - wy * rx) / denom;
  if (t < -slack_t || t > 1.0 + slack_t || u < -slack_u || u > 1.0 + slack_u) return std::nullopt;
  SegmentCrossing c;
  c.t = std::clamp(t, 0.0, 1.0);
  c.u = std::clamp(u, 0.0, 1.0);
  c.point = Vec3{p0.x + c.t * rx, p0.y + c.t * ry, p0.z + c.t * (p1.z - p0.z)};
  return c;
}

std::optional<ClipRange> clip_segment_xy(const Vec3& a, const Vec3& b, const DomainBox& box) {
  // Liang-Barsky: for each slab, p t <= q bounds the parameter.
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - box.lo.x, box.hi.x - a.x, a.y - box.lo.y, box.hi.y - a.y};
  const BoundarySide side[4] = {side_xmin, side_xmax, side_ymin, side_ymax};
  ClipRange r;
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return std::nullopt;  // parallel to and outside this slab
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0) {  // entering
      if (t > r.t0) { r.t0 = t; r.side0 = side[k]; }
    } else {  // leaving
      if (t < r.t1) { r.t1 = t; r.side1 = side[k]; }
    }
  }
  if (r.t0 > r.t1) return std::nullopt;
  return r;
}

double project_on_segment_xy(const Vec3& p, const Vec3& a, const Vec3& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double l2 = dx * dx + dy * dy;
  if (!(l2 > 0)) return 0.0;
  return std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0);
}

BinGrid::BinGrid(const Vec3& lo, const Vec3& hi, double cell, int dims) {
  if (!(cell > 0) || !std::isfinite(cell)) cell = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1.0});
  cell_ = cell;
  // Pad by a tiny fraction so that points on the upper faces fall inside.
  const double pad = 1e-9 * std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, cell});
  lo_ = Vec3{lo.x - pad, lo.y - pad, lo.z - pad};
  auto cells = [&](double extent) {
    return std::max(1, static_cast<int>(std::ceil((extent + 2 * pad) / cell)));
  };
  // Cap the number of bins (memory) by coarsening the cell.
  constexpr double max_cells = 4.0e6;
  for (;;) {
    nx_ = cells(hi.x - lo.x);
    ny_ = cells(hi.y - lo.y);
    nz_ = dims == 3 ? cells(hi.z - lo.z) : 1;
    if (static_cast<double>(nx_) * ny_ * nz_ <= max_cells) break;
    cell *= 1.5;
    cell_ = cell;
  }
}

BinGrid::Range BinGrid::range(const Vec3& lo, const Vec3& hi) const {
  auto idx = [&](double v, double origin, int n) {
    const double c = std::floor((v - origin) / cell_);
    if (!(c > 0)) return 0;  // also catches NaN
    return c >= n - 1 ? n - 1 : static_cast<int>(c);
  };
  Range r{idx(lo.x, lo_.x, nx_), idx(hi.x, lo_.x, nx_), idx(lo.y, lo_.y, ny_),
          idx(hi.y, lo_.y, ny_), 0, 0};
  if (nz_ > 1) {
    r.k0 = idx(lo.z, lo_.z, nz_);
    r.k1 = idx(hi.z, lo_.z, nz_);
  }
  return r;
}

}  // namespace hfdem
