#include "neighbor/neighbor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hfdem {

bool NeighborSearch::needs_rebuild(const Particles& p) const {
  if (stale(p)) return true;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (moved_far(k, p.x[k])) return true;
  return false;
}

void NeighborSearch::build(const Particles& p, PairIndex& out) {
  ++builds_;
  const std::size_t n = p.size();
  out.clear();
  x_at_build_ = p.x;
  if (n == 0) return;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  double rmax = 0;
  for (std::size_t k = 0; k < n; ++k) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p.x[k][d]);
      hi[d] = std::max(hi[d], p.x[k][d]);
    }
    rmax = std::max(rmax, p.radius[k]);
  }
  const double cell = 2 * rmax + skin_;
  int nc[3];
  // Clamped in double before the cast: a particle flown far away must not overflow int.
  for (int d = 0; d < 3; ++d) nc[d] = static_cast<int>(std::clamp(std::floor((hi[d] - lo[d]) / cell) + 1, 1.0, 1e6));
  // Guard against a huge sparse grid (e.g. a particle flown far away).
  while (static_cast<double>(nc[0]) * nc[1] * nc[2] > 8.0 * static_cast<double>(n) + 64) {
    for (int d = 0; d < 3; ++d) nc[d] = std::max(1, (nc[d] + 1) / 2);
  }
  double cs[3];
  for (int d = 0; d < 3; ++d) cs[d] = std::max(cell, (hi[d] - lo[d]) / nc[d] * (1 + 1e-12));
  const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
  cell_of_.resize(n);
  cell_start_.assign(ncell + 1, 0);
  auto coord = [&](std::size_t k, int d) {
    return std::min(nc[d] - 1, static_cast<int>((p.x[k][d] - lo[d]) / cs[d]));
  };
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t c = (static_cast<std::size_t>(coord(k, 2)) * nc[1] + coord(k, 1)) * nc[0] + coord(k, 0);
    cell_of_[k] = static_cast<std::uint32_t>(c);
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  scratch_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t k = 0; k < n; ++k) cell_items_[scratch_[cell_of_[k]]++] = static_cast<std::uint32_t>(k);

  std::vector<std::uint32_t> found;
  for (std::size_t k = 0; k < n; ++k) {
    const int cx = coord(k, 0), cy = coord(k, 1), cz = coord(k, 2);
    found.clear();
    for (int dz = -1; dz <= 1; ++dz) {
      int z = cz + dz;
      if (z < 0 || z >= nc[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        int y = cy + dy;
        if (y < 0 || y >= nc[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          int xx = cx + dx;
          if (xx < 0 || xx >= nc[0]) continue;
          std::size_t c = (static_cast<std::size_t>(z) * nc[1] + y) * nc[0] + xx;
          for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
            std::uint32_t m = cell_items_[s];
            if (m <= k) continue;
            double cut = p.radius[k] + p.radius[m] + skin_;
            if (norm2(p.x[m] - p.x[k]) < cut * cut) found.push_back(m);
          }
        }
      }
    }
    std::sort(found.begin(), found.end());
    for (auto m : found) {
      out.i.push_back(static_cast<std::uint32_t>(k));
      out.j.push_back(m);
    }
  }
}

void Incidence::build(std::size_t n, const std::vector<std::uint32_t>& i, const std::vector<std::uint32_t>& j,
                      const std::vector<std::int64_t>& id) {
  start.assign(n + 1, 0);
  for (std::size_t k = 0; k < i.size(); ++k) {
    ++start[i[k] + 1];
    ++start[j[k] + 1];
  }
  for (std::size_t c = 0; c < n; ++c) start[c + 1] += start[c];
  entry.resize(start[n]);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < i.size(); ++k) {
    entry[fill[i[k]]++] = static_cast<std::uint32_t>(k << 1);
    entry[fill[j[k]]++] = static_cast<std::uint32_t>((k << 1) | 1u);
  }
  for (std::size_t q = 0; q < n; ++q)
    std::sort(entry.begin() + start[q], entry.begin() + start[q + 1], [&](std::uint32_t a, std::uint32_t b) {
      std::int64_t ia = id[partner(a, i, j)], ib = id[partner(b, i, j)];
      return ia != ib ? ia < ib : a < b;
    });
}

}  // namespace hfdem
