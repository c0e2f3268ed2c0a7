#include "coupling/pressure_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hfdem {

void PressureStencils::build(std::span<const Vec3> points, std::span<const Vec3> nodes,
                             std::span<const std::uint8_t> valid, double radius) {
  start_.assign(1, 0);
  node_.clear();
  c_.clear();
  dx_.clear();
  dy_.clear();
  // Bin the valid nodes.
  double xmin = std::numeric_limits<double>::max(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (!valid[k]) continue;
    xmin = std::min(xmin, nodes[k].x); xmax = std::max(xmax, nodes[k].x);
    ymin = std::min(ymin, nodes[k].y); ymax = std::max(ymax, nodes[k].y);
  }
  if (xmin > xmax) {
    start_.assign(points.size() + 1, 0);
    return;
  }
  const double bin = radius;
  const int nx = static_cast<int>((xmax - xmin) / bin) + 1, ny = static_cast<int>((ymax - ymin) / bin) + 1;
  std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(nx) * ny);
  auto bxy = [&](const Vec3& x, int& i, int& j) {
    i = static_cast<int>(std::floor((x.x - xmin) / bin));
    j = static_cast<int>(std::floor((x.y - ymin) / bin));
  };
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (!valid[k]) continue;
    int i, j;
    bxy(nodes[k], i, j);
    bins[static_cast<std::size_t>(j) * nx + i].push_back(static_cast<std::uint32_t>(k));
  }
  std::vector<std::uint32_t> near;
  for (const Vec3& x : points) {
    double rad = radius;
    bool ok = false;
    double m[3][3];
    for (int attempt = 0; attempt < 5 && !ok; ++attempt, rad *= 1.5) {
      near.clear();
      int i0, j0;
      bxy(x, i0, j0);
      int reach = static_cast<int>(std::ceil(rad / bin));
      for (int j = std::max(0, j0 - reach); j <= std::min(ny - 1, j0 + reach); ++j)
        for (int i = std::max(0, i0 - reach); i <= std::min(nx - 1, i0 + reach); ++i)
          for (auto k : bins[static_cast<std::size_t>(j) * nx + i])
            if (norm2(nodes[k] - x) <= rad * rad) near.push_back(k);
      if (near.size() < 3) continue;
      std::sort(near.begin(), near.end());
      // Normal matrix of the weighted fit, unknowns (p0, gx, gy).
      double a[3][3] = {};
      const double eps2 = 1e-6 * rad * rad;
      for (auto k : near) {
        double ux = nodes[k].x - x.x, uy = nodes[k].y - x.y, w = 1.0 / (ux * ux + uy * uy + eps2);
        double row[3] = {1, ux, uy};
        for (int r = 0; r < 3; ++r)
          for (int s = 0; s < 3; ++s) a[r][s] += w * row[r] * row[s];
      }
      // Invert (3x3, by cofactors); reject a near-singular (collinear) set.
      double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                   a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
      double scale = a[0][0] * a[1][1] * a[2][2];
      if (!(std::abs(det) > 1e-10 * std::abs(scale))) continue;
      m[0][0] = (a[1][1] * a[2][2] - a[1][2] * a[2][1]) / det;
      m[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
      m[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
      m[1][0] = (a[1][2] * a[2][0] - a[1][0] * a[2][2]) / det;
      m[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
      m[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
      m[2][0] = (a[1][0] * a[2][1] - a[1][1] * a[2][0]) / det;
      m[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
      m[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
      ok = true;
      for (auto k : near) {
        double ux = nodes[k].x - x.x, uy = nodes[k].y - x.y, w = 1.0 / (ux * ux + uy * uy + eps2);
        double row[3] = {1, ux, uy};
        node_.push_back(k);
        c_.push_back(w * (m[0][0] * row[0] + m[0][1] * row[1] + m[0][2] * row[2]));
        dx_.push_back(w * (m[1][0] * row[0] + m[1][1] * row[1] + m[1][2] * row[2]));
        dy_.push_back(w * (m[2][0] * row[0] + m[2][1] * row[1] + m[2][2] * row[2]));
      }
    }
    start_.push_back(static_cast<std::uint32_t>(node_.size()));
  }
}

double PressureStencils::value(std::size_t i, std::span<const double> p) const {
  double v = 0;
  for (std::uint32_t s = start_[i]; s < start_[i + 1]; ++s) v += c_[s] * p[node_[s]];
  return v;
}

Vec3 PressureStencils::gradient(std::size_t i, std::span<const double> p) const {
  Vec3 g{};
  for (std::uint32_t s = start_[i]; s < start_[i + 1]; ++s) {
    g.x += dx_[s] * p[node_[s]];
    g.y += dy_[s] * p[node_[s]];
  }
  return g;
}

}  // namespace hfdem
