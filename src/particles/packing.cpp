#include "particles/packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <numbers>


namespace hfdem {

std::vector<Sphere> hex_lattice(int nx, int ny, double radius, const Vec3& origin) {
  std::vector<Sphere> out;
  out.reserve(static_cast<std::size_t>(nx) * ny);
  const double s = 2 * radius, h = s * std::sqrt(3.0) / 2;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      out.push_back({origin + Vec3{radius + i * s + (j % 2 ? radius : 0.0), radius + j * h, 0}, radius});
  return out;
}

std::vector<Sphere> fcc_lattice(int nx, int ny, int nz, double radius, const Vec3& origin) {
  // Close-packed hexagonal layers stacked ABC: layer k is shifted in the
  // plane by m (R, h/3), m = k mod 3, and sits at height k s sqrt(2/3).
  std::vector<Sphere> out;
  out.reserve(static_cast<std::size_t>(nx) * ny * nz);
  const double s = 2 * radius, h = s * std::sqrt(3.0) / 2, dz = s * std::sqrt(2.0 / 3.0);
  for (int k = 0; k < nz; ++k) {
    const double m = k % 3;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        out.push_back({origin + Vec3{radius + i * s + (j % 2 ? radius : 0.0) + m * radius,
                                     radius + j * h + m * h / 3, radius + k * dz},
                       radius});
  }
  return out;
}

namespace {
// Spreads the low 21 bits of v to every third bit.
std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}
}  // namespace

void sort_by_cell(std::vector<Sphere>& s, double cell) {
  if (s.size() < 2 || !(cell > 0)) return;
  Vec3 lo = s[0].x;
  for (const auto& q : s)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], q.x[d]);
  auto coord = [&](const Sphere& q, int d) {
    const double c = std::floor((q.x[d] - lo[d]) / cell);
    return static_cast<std::uint64_t>(std::clamp(c, 0.0, 2097151.0));  // 21 bits per axis
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> key(s.size());
  for (std::size_t k = 0; k < s.size(); ++k)
    key[k] = {spread3(coord(s[k], 0)) | spread3(coord(s[k], 1)) << 1 | spread3(coord(s[k], 2)) << 2,
              static_cast<std::uint32_t>(k)};
  std::sort(key.begin(), key.end());  // ties broken by the index: stable
  std::vector<Sphere> out(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) out[k] = s[key[k].second];
  s = std::move(out);
}

std::vector<Sphere> clip_to_disc(const std::vector<Sphere>& s, const Vec3& centre, double radius) {
  std::vector<Sphere> out;
  for (const auto& q : s) {
    double dx = q.x.x - centre.x, dy = q.x.y - centre.y;
    if (dx * dx + dy * dy <= (radius - q.r) * (radius - q.r)) out.push_back(q);
  }
  return out;
}

}  // namespace hfdem
