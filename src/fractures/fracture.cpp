#include "fractures/fracture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hfdem {

namespace {
constexpr double kPi = 3.14159265358979323846;

Vec3 unit(const Vec3& v) {
  const double n = norm(v);
  return n > 0 ? v / n : Vec3{0, 0, 1};
}

// Any unit vector perpendicular to n.
Vec3 perpendicular(const Vec3& n) {
  const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return unit(cross(n, helper));
}

// Parameter interval of the line x0 + s e (e unit, lying in f's plane) inside f.
std::optional<std::pair<double, double>> line_interval(const Fracture3D& f, const Vec3& x0, const Vec3& e) {
  const Vec3 w = x0 - f.centre;
  if (f.shape == PlaneShape::disc) {
    // |w + s e|^2 <= r^2  ->  s^2 + 2 (w.e) s + |w|^2 - r^2 <= 0
    const double b = dot(w, e);
    const double disc = b * b - (norm2(w) - f.half_u * f.half_u);
    if (disc < 0) return std::nullopt;
    const double r = std::sqrt(disc);
    return std::make_pair(-b - r, -b + r);
  }
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  const Vec3 axes[2] = {f.axis_u, f.axis_v()};
  const double half[2] = {f.half_u, f.half_v};
  for (int k = 0; k < 2; ++k) {  // slab |a.w + s a.e| <= h
    const double aw = dot(axes[k], w), ae = dot(axes[k], e);
    if (std::abs(ae) < 1e-15) {
      if (std::abs(aw) > half[k]) return std::nullopt;
      continue;
    }
    double s0 = (-half[k] - aw) / ae, s1 = (half[k] - aw) / ae;
    if (s0 > s1) std::swap(s0, s1);
    lo = std::max(lo, s0);
    hi = std::min(hi, s1);
  }
  if (lo > hi) return std::nullopt;
  return std::make_pair(lo, hi);
}
}  // namespace

double Fracture2D::length() const {
  double l = 0;
  for (std::size_t k = 1; k < points.size(); ++k) l += length_xy(points[k - 1], points[k]);
  return l;
}

std::pair<Vec3, Vec3> Fracture2D::bounds() const {
  Vec3 lo{HUGE_VAL, HUGE_VAL, 0}, hi{-HUGE_VAL, -HUGE_VAL, 0};
  for (const Vec3& p : points) {
    lo.x = std::min(lo.x, p.x);
    lo.y = std::min(lo.y, p.y);
    hi.x = std::max(hi.x, p.x);
    hi.y = std::max(hi.y, p.y);
  }
  return {lo, hi};
}

Fracture2D straight_fracture(const Vec3& a, const Vec3& b, double aperture, int set) {
  Fracture2D f;
  f.points = {Vec3{a.x, a.y, 0}, Vec3{b.x, b.y, 0}};
  f.aperture = aperture;
  f.set = set;
  return f;
}

Fracture3D Fracture3D::disc(const Vec3& centre, const Vec3& normal, double radius, double aperture) {
  Fracture3D f;
  f.shape = PlaneShape::disc;
  f.centre = centre;
  f.normal = unit(normal);
  f.axis_u = perpendicular(f.normal);
  f.half_u = f.half_v = radius;
  f.aperture = aperture;
  return f;
}

Fracture3D Fracture3D::rectangle(const Vec3& centre, const Vec3& normal, const Vec3& axis, double length_u,
                                 double length_v, double aperture) {
  Fracture3D f;
  f.shape = PlaneShape::rectangle;
  f.centre = centre;
  f.normal = unit(normal);
  const Vec3 in_plane = axis - f.normal * dot(axis, f.normal);
  f.axis_u = norm(in_plane) > 1e-12 * std::max(norm(axis), 1e-300) ? unit(in_plane) : perpendicular(f.normal);
  f.half_u = 0.5 * length_u;
  f.half_v = 0.5 * length_v;
  f.aperture = aperture;
  return f;
}

bool Fracture3D::contains_in_plane(const Vec3& p, double tol) const {
  const Vec3 d = p - centre;
  const double du = dot(d, axis_u), dv = dot(d, axis_v());
  if (shape == PlaneShape::disc) return du * du + dv * dv <= (half_u + tol) * (half_u + tol);
  return std::abs(du) <= half_u + tol && std::abs(dv) <= half_v + tol;
}

std::optional<Vec3> Fracture3D::segment_crossing(const Vec3& a, const Vec3& b) const {
  const double da = signed_distance(a), db = signed_distance(b);
  if ((da >= 0) == (db >= 0)) return std::nullopt;
  const double t = da / (da - db);
  const Vec3 p = a + (b - a) * t;
  if (!contains_in_plane(p)) return std::nullopt;
  return p;
}

std::vector<Vec3> Fracture3D::outline(int disc_vertices) const {
  const Vec3 v = axis_v();
  if (shape == PlaneShape::rectangle)
    return {centre - axis_u * half_u - v * half_v, centre + axis_u * half_u - v * half_v,
            centre + axis_u * half_u + v * half_v, centre - axis_u * half_u + v * half_v};
  std::vector<Vec3> out;
  const int n = std::max(3, disc_vertices);
  for (int k = 0; k < n; ++k) {
    const double phi = 2 * kPi * k / n;
    out.push_back(centre + axis_u * (half_u * std::cos(phi)) + v * (half_u * std::sin(phi)));
  }
  return out;
}

std::pair<Vec3, Vec3> Fracture3D::bounds() const {
  Vec3 ext;
  const Vec3 v = axis_v();
  for (int k = 0; k < 3; ++k) {
    // A disc's extent along axis k is r sqrt(1 - n_k^2); a rectangle's hu|u_k| + hv|v_k|.
    ext[k] = shape == PlaneShape::disc ? half_u * std::sqrt(std::max(0.0, 1.0 - normal[k] * normal[k]))
                                       : half_u * std::abs(axis_u[k]) + half_v * std::abs(v[k]);
  }
  return {centre - ext, centre + ext};
}

double Fracture3D::area() const {
  return shape == PlaneShape::disc ? kPi * half_u * half_u : 4.0 * half_u * half_v;
}

std::optional<std::pair<Vec3, Vec3>> intersection_trace(const Fracture3D& f, const Fracture3D& g) {
  // The planes n.x = h meet on the line x0 + s d, d = n_f x n_g, with
  // x0 = (h_f (n_g x d) + h_g (d x n_f)) / |d|^2.
  const Vec3 d = cross(f.normal, g.normal);
  const double d2 = norm2(d);
  if (d2 < 1e-24) return std::nullopt;
  const double hf = dot(f.normal, f.centre), hg = dot(g.normal, g.centre);
  const Vec3 x0 = (cross(g.normal, d) * hf + cross(d, f.normal) * hg) / d2;
  const Vec3 e = d / std::sqrt(d2);
  const auto a = line_interval(f, x0, e);
  const auto b = line_interval(g, x0, e);
  if (!a || !b) return std::nullopt;
  const double lo = std::max(a->first, b->first), hi = std::min(a->second, b->second);
  if (!(hi > lo)) return std::nullopt;
  return std::make_pair(x0 + e * lo, x0 + e * hi);
}

bool segment_crosses_edge_xy(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q) {
  // The bond's ends must lie on opposite sides of the fracture line (a point
  // on the line is on the positive side), and the fracture edge must meet the
  // bond's line (closed: touching at an end counts).
  const bool sa = orient2d(p, q, a) >= 0, sb = orient2d(p, q, b) >= 0;
  if (sa == sb) return false;
  const double op = orient2d(a, b, p), oq = orient2d(a, b, q);
  return (op >= 0 && oq <= 0) || (op <= 0 && oq >= 0);
}

FractureSet::FractureSet(std::vector<Fracture2D> fractures_2d, std::vector<Fracture3D> fractures_3d,
                         double cell_size)
    : f2_(std::move(fractures_2d)), f3_(std::move(fractures_3d)) {
  index_2d(cell_size);
  index_3d(cell_size);
}

void FractureSet::index_2d(double cell_size) {
  for (int f = 0; f < static_cast<int>(f2_.size()); ++f) {
    const auto& pts = f2_[f].points;
    for (std::size_t k = 1; k < pts.size(); ++k)
      edges_.push_back({Vec3{pts[k - 1].x, pts[k - 1].y, 0}, Vec3{pts[k].x, pts[k].y, 0}, f});
  }
  if (edges_.empty()) return;
  Vec3 lo{HUGE_VAL, HUGE_VAL, 0}, hi{-HUGE_VAL, -HUGE_VAL, 0};
  for (const Edge& e : edges_)
    for (const Vec3& p : {e.p, e.q}) {
      lo.x = std::min(lo.x, p.x);
      lo.y = std::min(lo.y, p.y);
      hi.x = std::max(hi.x, p.x);
      hi.y = std::max(hi.y, p.y);
    }
  if (!(cell_size > 0)) {
    // About one edge per bin: cell^2 ~ area / edges (a degenerate extent uses the longer side).
    const double w = hi.x - lo.x, h = hi.y - lo.y;
    const double area = std::max(w * h, 1e-6 * std::max(w, h) * std::max(w, h));
    cell_size = std::sqrt(area / static_cast<double>(edges_.size()));
  }
  grid2_ = BinGrid(lo, hi, cell_size, 2);
  grid2_.build(static_cast<int>(edges_.size()), [&](int i, auto&& emit) {
    grid2_.cells_along(edges_[i].p, edges_[i].q, emit);
  });
}

void FractureSet::index_3d(double cell_size) {
  if (f3_.empty()) return;
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const Fracture3D& f : f3_) {
    const auto [a, b] = f.bounds();
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], a[k]);
      hi[k] = std::max(hi[k], b[k]);
    }
  }
  if (!(cell_size > 0)) {
    const double ext = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    const double vol = std::max((hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z), 1e-9 * ext * ext * ext);
    cell_size = std::cbrt(vol / static_cast<double>(f3_.size()));
  }
  grid3_ = BinGrid(lo, hi, cell_size, 3);
  grid3_.build(static_cast<int>(f3_.size()), [&](int i, auto&& emit) {
    const auto [a, b] = f3_[i].bounds();
    const BinGrid::Range r = grid3_.range(a, b);
    for (int k = r.k0; k <= r.k1; ++k)
      for (int j = r.j0; j <= r.j1; ++j)
        for (int ii = r.i0; ii <= r.i1; ++ii) emit(grid3_.cell_index(ii, j, k));
  });
}

int FractureSet::crossed_2d(const Vec3& a, const Vec3& b) const {
  if (grid2_.empty()) return -1;
  const Vec3 lo{std::min(a.x, b.x), std::min(a.y, b.y), 0}, hi{std::max(a.x, b.x), std::max(a.y, b.y), 0};
  const BinGrid::Range r = grid2_.range(lo, hi);
  for (int j = r.j0; j <= r.j1; ++j)
    for (int i = r.i0; i <= r.i1; ++i) {
      auto [it, end] = grid2_.items(grid2_.cell_index(i, j, 0));
      for (; it != end; ++it) {
        const Edge& e = edges_[*it];
        if (segment_crosses_edge_xy(a, b, e.p, e.q)) return e.fracture;
      }
    }
  return -1;
}

int FractureSet::crossed_3d(const Vec3& a, const Vec3& b) const {
  if (grid3_.empty()) return -1;
  const Vec3 lo{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
  const Vec3 hi{std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
  const BinGrid::Range r = grid3_.range(lo, hi);
  for (int k = r.k0; k <= r.k1; ++k)
    for (int j = r.j0; j <= r.j1; ++j)
      for (int i = r.i0; i <= r.i1; ++i) {
        auto [it, end] = grid3_.items(grid3_.cell_index(i, j, k));
        for (; it != end; ++it)
          if (f3_[*it].segment_crossing(a, b)) return *it;
      }
  return -1;
}

bool FractureSet::crosses(const Vec3& a, const Vec3& b) const {
  return crossed_2d(a, b) >= 0 || crossed_3d(a, b) >= 0;
}

}  // namespace hfdem
