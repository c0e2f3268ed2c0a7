// Packing metrics in an interior window (genesis.hpp, docs/case-file.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "contact/micro_params.hpp"
#include "coupling/porosity.hpp"
#include "genesis/genesis.hpp"

namespace hfdem {

namespace {

// Volume of the sphere (c, r) inside the box [w0, w1]: the exact disc-
// rectangle area of each slice, integrated over z by Gauss-Legendre. The
// slice area has kinks where the slice disc starts to meet an edge or a
// corner of the rectangle; the z-range is split at those heights and each
// piece gets 4 x 8 points (tested against the cap volumes in
// tests/unit/test_genesis.cpp).
double sphere_box_overlap(const Vec3& c, double r, const Vec3& w0, const Vec3& w1) {
  const double za = std::max(w0.z, c.z - r), zb = std::min(w1.z, c.z + r);
  if (zb <= za) return 0;
  static constexpr std::array<double, 4> x = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                              0.9602898564975363};
  static constexpr std::array<double, 4> wt = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                               0.1012285362903763};
  std::vector<double> cuts = {za, zb};
  const double ex[2] = {std::abs(w0.x - c.x), std::abs(w1.x - c.x)}, ey[2] = {std::abs(w0.y - c.y), std::abs(w1.y - c.y)};
  auto add = [&](double d2) {
    if (d2 >= r * r) return;
    const double dz = std::sqrt(r * r - d2);
    for (double z : {c.z - dz, c.z + dz})
      if (z > za && z < zb) cuts.push_back(z);
  };
  for (int i = 0; i < 2; ++i) {
    add(ex[i] * ex[i]);
    add(ey[i] * ey[i]);
    for (int j = 0; j < 2; ++j) add(ex[i] * ex[i] + ey[j] * ey[j]);
  }
  std::sort(cuts.begin(), cuts.end());
  double v = 0;
  const int sub = 4;
  for (std::size_t piece = 0; piece + 1 < cuts.size(); ++piece) {
    const double h = (cuts[piece + 1] - cuts[piece]) / sub;
    for (int s = 0; s < sub; ++s) {
      const double m = cuts[piece] + (s + 0.5) * h;
      for (int k = 0; k < 4; ++k)
        for (int sign : {-1, 1}) {
          const double z = m + sign * 0.5 * h * x[k];
          const double rr = r * r - (z - c.z) * (z - c.z);
          if (rr <= 0) continue;
          v += wt[k] * 0.5 * h * disc_rectangle_overlap(c, std::sqrt(rr), w0.x, w1.x, w0.y, w1.y);
        }
    }
  }
  return v;
}

// Eigenvalues (min, max) of a symmetric 3x3 matrix (closed form, trigonometric).
std::array<double, 2> sym3_extremes(const std::array<double, 6>& a) {  // xx yy zz xy xz yz
  const double p1 = a[3] * a[3] + a[4] * a[4] + a[5] * a[5];
  const double q = (a[0] + a[1] + a[2]) / 3;
  const double p2 = (a[0] - q) * (a[0] - q) + (a[1] - q) * (a[1] - q) + (a[2] - q) * (a[2] - q) + 2 * p1;
  const double p = std::sqrt(p2 / 6);
  if (p < 1e-300) return {q, q};
  const double b0 = (a[0] - q) / p, b1 = (a[1] - q) / p, b2 = (a[2] - q) / p, b3 = a[3] / p, b4 = a[4] / p,
               b5 = a[5] / p;
  const double det = b0 * (b1 * b2 - b5 * b5) - b3 * (b3 * b2 - b5 * b4) + b4 * (b3 * b5 - b1 * b4);
  const double rr = std::clamp(det / 2, -1.0, 1.0);
  const double phi = std::acos(rr) / 3;
  const double e1 = q + 2 * p * std::cos(phi), e3 = q + 2 * p * std::cos(phi + 2 * std::numbers::pi / 3);
  return {e3, e1};
}

}  // namespace

PackingMetrics measure_packing(const BondedAssembly& a, double modulus, double margin) {
  PackingMetrics m;
  const bool two = a.dim == Dim::two;
  const std::size_t n = a.s.size();
  if (n == 0) return m;
  m.r_min = 1e300;
  for (const auto& q : a.s) {
    m.r_min = std::min(m.r_min, q.r);
    m.r_max = std::max(m.r_max, q.r);
  }
  m.margin = margin >= 0 ? margin : 4 * m.r_max;  // 2 D_max
  Vec3 w0 = a.lo + Vec3{m.margin, m.margin, two ? 0.0 : m.margin};
  Vec3 w1 = a.hi - Vec3{m.margin, m.margin, two ? 0.0 : m.margin};
  if (!(w1.x > w0.x && w1.y > w0.y && (two || w1.z > w0.z))) return m;  // box too small for a window
  const double wvol = (w1.x - w0.x) * (w1.y - w0.y) * (two ? 1.0 : w1.z - w0.z);
  std::vector<double> weight(n), inside(n);
  double solid = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& q = a.s[k];
    const double full = two ? std::numbers::pi * q.r * q.r : 4.0 / 3.0 * std::numbers::pi * q.r * q.r * q.r;
    bool whole = true;
    for (int c = 0; c < (two ? 2 : 3); ++c) whole = whole && q.x[c] - q.r >= w0[c] && q.x[c] + q.r <= w1[c];
    inside[k] = whole ? full : two ? disc_rectangle_overlap(q.x, q.r, w0.x, w1.x, w0.y, w1.y) : sphere_box_overlap(q.x, q.r, w0, w1);
    weight[k] = inside[k] / full;
    solid += inside[k];
  }
  m.solid_fraction = solid / wvol;
  std::vector<int> count(n, 0);
  for (std::size_t b = 0; b < a.bi.size(); ++b) ++count[a.bi[b]], ++count[a.bj[b]];
  double wsum = 0, z = 0, fl = 0;
  const int need = two ? 3 : 4;
  for (std::size_t k = 0; k < n; ++k) {
    wsum += weight[k];
    z += weight[k] * count[k];
    if (count[k] < need) fl += weight[k];
  }
  m.window_particles = wsum;
  if (wsum > 0) {
    m.coordination_number = z / wsum;
    m.floaters_fraction = fl / wsum;
  }
  // Fabric of the bond normals and the stress of the contact overlaps,
  // each bond weighted by the mean weight of its particles.
  std::array<double, 6> fab{}, sig{};
  for (std::size_t b = 0; b < a.bi.size(); ++b) {
    const auto i = a.bi[b], j = a.bj[b];
    const double wb = 0.5 * (weight[i] + weight[j]);
    if (wb <= 0) continue;
    const Vec3 d = a.s[j].x - a.s[i].x;
    const double dist = norm(d);
    if (dist == 0) continue;
    const Vec3 nn = d / dist;
    const double comp[6] = {nn.x * nn.x, nn.y * nn.y, nn.z * nn.z, nn.x * nn.y, nn.x * nn.z, nn.y * nn.z};
    const double ov = a.s[i].r + a.s[j].r - dist;
    const double f = ov > 0 ? contact_normal_stiffness(a.dim, a.s[i].r, a.s[j].r, modulus, modulus) * ov : 0.0;
    for (int c = 0; c < 6; ++c) {
      fab[c] += wb * comp[c];
      sig[c] += wb * f * dist * comp[c];
    }
  }
  double lmin, lmax;
  if (two) {
    const double mean = 0.5 * (fab[0] + fab[1]), dev = std::hypot(0.5 * (fab[0] - fab[1]), fab[3]);
    lmin = mean - dev;
    lmax = mean + dev;
  } else {
    auto e = sym3_extremes(fab);
    lmin = e[0];
    lmax = e[1];
  }
  if (lmax + lmin > 0) m.fabric_anisotropy = (lmax - lmin) / (lmax + lmin);
  m.locked_in_stress = (sig[0] + sig[1] + (two ? 0.0 : sig[2])) / ((two ? 2.0 : 3.0) * wvol);
  return m;
}

}  // namespace hfdem
