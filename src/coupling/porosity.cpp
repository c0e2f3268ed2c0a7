#include "coupling/porosity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace hfdem {

namespace {
// 8-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, 8> gx = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                      -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                      0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> gw = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                      0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                      0.2223810344533745, 0.1012285362903763};
}  // namespace

double disc_rectangle_overlap(const Vec3& c, double r, double x0, double x1, double y0, double y1) {
  const double a = std::max(x0, c.x - r), b = std::min(x1, c.x + r);
  if (a >= b || c.y - r >= y1 || c.y + r <= y0) return 0.0;
  if (c.x - r >= x0 && c.x + r <= x1 && c.y - r >= y0 && c.y + r <= y1) return std::numbers::pi * r * r;
  // Chord at x: [c.y - s, c.y + s], s = sqrt(r^2 - (x - c.x)^2), clipped to [y0, y1].
  // Kinks where s = |y0 - c.y| or s = |y1 - c.y|; the square-root end points
  // are handled by integrating in the angle variable x = c.x + r cos(t).
  auto chord = [&](double t) {
    double s = r * std::sin(t);
    return std::max(0.0, std::min(c.y + s, y1) - std::max(c.y - s, y0));
  };
  // x = c.x + r cos t, dx = -r sin t dt; t from acos((a-c.x)/r) down to acos((b-c.x)/r).
  double ta = std::acos(std::clamp((a - c.x) / r, -1.0, 1.0));
  double tb = std::acos(std::clamp((b - c.x) / r, -1.0, 1.0));
  std::vector<double> cuts = {tb, ta};
  for (double yy : {y0, y1}) {
    double d = std::abs(yy - c.y);
    if (d < r) {
      double t = std::asin(d / r);
      for (double tt : {t, std::numbers::pi - t})
        if (tt > tb && tt < ta) cuts.push_back(tt);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  double area = 0;
  // Each smooth piece in 3 panels of 8 Gauss points: error < 1e-14 of pi r^2.
  constexpr int panels = 3;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double w = (cuts[k + 1] - cuts[k]) / panels;
    for (int pnl = 0; pnl < panels; ++pnl) {
      const double lo = cuts[k] + pnl * w, h = 0.5 * w, m = lo + h;
      for (std::size_t q = 0; q < gx.size(); ++q) {
        double t = m + h * gx[q];
        area += gw[q] * h * chord(t) * r * std::sin(t);
      }
    }
  }
  return area;
}

void PorosityProbe::evaluate(const Particles& p, std::vector<double>& phi) {
  phi.assign(centres_.size(), 1.0);
  if (p.size() == 0 || centres_.empty()) return;
  // Bin particles on a grid of the cell size; a cell's window overlaps at
  // most the 3 x 3 bins around its centre when bin >= cell/2 + r_max.
  double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  double bin = 0.5 * cell_ + rmax;
  double xmin = std::numeric_limits<double>::max(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (const auto& x : p.x) {
    xmin = std::min(xmin, x.x); xmax = std::max(xmax, x.x);
    ymin = std::min(ymin, x.y); ymax = std::max(ymax, x.y);
  }
  const int nx = static_cast<int>((xmax - xmin) / bin) + 1, ny = static_cast<int>((ymax - ymin) / bin) + 1;
  auto bx = [&](double x) { return std::clamp(static_cast<int>((x - xmin) / bin), 0, nx - 1); };
  auto by = [&](double y) { return std::clamp(static_cast<int>((y - ymin) / bin), 0, ny - 1); };
  bin_start_.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
  for (const auto& x : p.x) ++bin_start_[static_cast<std::size_t>(by(x.y)) * nx + bx(x.x) + 1];
  for (std::size_t k = 1; k < bin_start_.size(); ++k) bin_start_[k] += bin_start_[k - 1];
  bin_items_.resize(p.size());
  std::vector<std::uint32_t> fill(bin_start_.begin(), bin_start_.end() - 1);
  for (std::size_t i = 0; i < p.size(); ++i)
    bin_items_[fill[static_cast<std::size_t>(by(p.x[i].y)) * nx + bx(p.x[i].x)]++] = static_cast<std::uint32_t>(i);
  const double h = 0.5 * cell_, area = cell_ * cell_;
  for (std::size_t k = 0; k < centres_.size(); ++k) {
    const Vec3& c = centres_[k];
    double solid = 0;
    int cx = bx(c.x), cy = by(c.y);
    for (int j = std::max(0, cy - 1); j <= std::min(ny - 1, cy + 1); ++j)
      for (int i = std::max(0, cx - 1); i <= std::min(nx - 1, cx + 1); ++i) {
        std::size_t b = static_cast<std::size_t>(j) * nx + i;
        for (std::uint32_t s = bin_start_[b]; s < bin_start_[b + 1]; ++s) {
          std::uint32_t q = bin_items_[s];
          solid += disc_rectangle_overlap(p.x[q], p.radius[q], c.x - h, c.x + h, c.y - h, c.y + h);
        }
      }
    phi[k] = 1.0 - solid / area;
  }
}

}  // namespace hfdem
