#include "coupling/pore_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace hfdem {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, Kernel>;
using Fb = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

Vec3 unit_or_zero(const Vec3& v) {
  const double n = norm(v);
  return n > 0 ? v / n : Vec3{};
}

// Interior angle at a of the triangle (a, b, c).
double angle_at(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a, v = c - a;
  const double cr = u.x * v.y - u.y * v.x;
  return std::atan2(std::abs(cr), u.x * v.x + u.y * v.y);
}

}  // namespace

PoreLattice build_pore_lattice(const Particles& p) {
  if (p.size() < 3) throw std::invalid_argument("the pore lattice needs at least three particles");
  std::vector<std::pair<Kernel::Point_2, std::size_t>> pts;
  pts.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) pts.emplace_back(Kernel::Point_2(p.x[i].x, p.x[i].y), i);
  Delaunay dt;
  dt.insert(pts.begin(), pts.end());
  if (dt.dimension() < 2) throw std::invalid_argument("the particle centres lie on a line: no pore lattice");

  // Pores in canonical order: by their sorted particle ids.
  struct Key {
    std::array<std::int64_t, 3> sorted, ccw;
    Delaunay::Face_handle face;
  };
  std::vector<Key> keys;
  keys.reserve(static_cast<std::size_t>(dt.number_of_faces()));
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    Key k;
    for (int v = 0; v < 3; ++v) k.ccw[static_cast<std::size_t>(v)] = p.id[f->vertex(v)->info()];
    // Rotate so that the smallest id comes first (orientation kept).
    const auto m = std::min_element(k.ccw.begin(), k.ccw.end()) - k.ccw.begin();
    std::rotate(k.ccw.begin(), k.ccw.begin() + m, k.ccw.end());
    k.sorted = k.ccw;
    std::sort(k.sorted.begin(), k.sorted.end());
    k.face = f;
    keys.push_back(k);
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) { return a.sorted < b.sorted; });
  PoreLattice out;
  out.pores.reserve(keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k) {
    keys[k].face->info() = static_cast<int>(k);
    out.pores.push_back({keys[k].ccw});
  }

  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const auto f = e->first;
    const int i = e->second;
    PoreLattice::Edge ed;
    std::int64_t a = p.id[f->vertex(Delaunay::cw(i))->info()];
    std::int64_t b = p.id[f->vertex(Delaunay::ccw(i))->info()];
    if (a > b) std::swap(a, b);
    ed.a = a;
    ed.b = b;
    int l = dt.is_infinite(f) ? -1 : f->info();
    const auto g = f->neighbor(i);
    int r = dt.is_infinite(g) ? -1 : g->info();
    if (l < 0) std::swap(l, r);
    if (r >= 0 && r < l) std::swap(l, r);
    ed.left = l;
    ed.right = r;
    out.edges.push_back(ed);
  }
  std::sort(out.edges.begin(), out.edges.end(),
            [](const PoreLattice::Edge& x, const PoreLattice::Edge& y) { return std::pair(x.a, x.b) < std::pair(y.a, y.b); });
  return out;
}

double pore_area(const Vec3& xa, double ra, const Vec3& xb, double rb, const Vec3& xc, double rc) {
  const Vec3 u = xb - xa, v = xc - xa;
  const double tri = 0.5 * std::abs(u.x * v.y - u.y * v.x);
  const double sectors = 0.5 * (angle_at(xa, xb, xc) * ra * ra + angle_at(xb, xc, xa) * rb * rb +
                                angle_at(xc, xa, xb) * rc * rc);
  return std::max(0.0, tri - sectors);
}

std::array<Vec3, 3> pore_pressure_forces(const Vec3& xa, double ra, const Vec3& xb, double rb, const Vec3& xc,
                                         double rc, double p) {
  const Vec3 x[3] = {xa, xb, xc};
  const double r[3] = {ra, rb, rc};
  std::array<Vec3, 3> f{};
  for (int k = 0; k < 3; ++k) {
    const Vec3& c = x[k];
    const Vec3& n1 = x[(k + 1) % 3];
    const Vec3& n2 = x[(k + 2) % 3];
    const Vec3 d1 = n1 - c, d2 = n2 - c;
    const Vec3 p1 = c + unit_or_zero(d1) * std::min(r[k], norm(d1));
    const Vec3 p2 = c + unit_or_zero(d2) * std::min(r[k], norm(d2));
    const Vec3 chord = p2 - p1;
    Vec3 n{-chord.y, chord.x, 0.0};  // |n| = |chord|
    const Vec3 mid = (p1 + p2) * 0.5;
    if (dot(n, c - mid) < 0) n = n * -1.0;
    f[static_cast<std::size_t>(k)] = n * p;
  }
  return f;
}

}  // namespace hfdem
