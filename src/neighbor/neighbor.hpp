#pragma once
// Linked-cell neighbour search with a skin (Verlet list). Pairs whose centre
// distance is below R_i + R_j + skin are listed once (i < j), in a fixed
// order, so results do not depend on thread count. The list is rebuilt only
// when some particle has moved more than skin/2 since the last build, which
// guarantees that no contact is missed in between. Cost O(N).
#include <cstdint>
#include <utility>
#include <vector>

#include "particles/particles.hpp"

namespace hfdem {

struct PairIndex {
  std::vector<std::uint32_t> i, j;
  std::size_t size() const { return i.size(); }
  void clear() { i.clear(); j.clear(); }
};

class NeighborSearch {
 public:
  explicit NeighborSearch(double skin) : skin_(skin) {}
  double skin() const { return skin_; }
  bool needs_rebuild(const Particles& p) const;
  // The same test split for a fused loop: needs_rebuild(p) is
  // stale(p) || any k with moved_far(k, p.x[k]).
  bool stale(const Particles& p) const { return x_at_build_.size() != p.size(); }
  bool moved_far(std::size_t k, const Vec3& x) const { return norm2(x - x_at_build_[k]) > 0.25 * skin_ * skin_; }
  void build(const Particles& p, PairIndex& out);
  std::int64_t builds() const { return builds_; }
  // The state that decides when the next rebuild happens (for checkpoints):
  // positions at the last build and the number of builds so far. The cell
  // arrays are scratch of build() and need no saving.
  const std::vector<Vec3>& positions_at_build() const { return x_at_build_; }
  void restore(std::vector<Vec3> x_at_build, std::int64_t builds) {
    x_at_build_ = std::move(x_at_build);
    builds_ = builds;
  }

 private:
  double skin_;
  std::vector<Vec3> x_at_build_;
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_;
  std::vector<std::uint32_t> scratch_;
  std::int64_t builds_ = 0;
};

// Per-particle list of the interactions it takes part in, for a gather of
// forces that needs no atomics: entry = (interaction << 1) | (1 if particle is j).
// Each particle's entries are sorted by the partner's stable id, so the
// gathered sums do not depend on the order of particles or pairs in memory.
struct Incidence {
  std::vector<std::uint32_t> start;  // size n+1
  std::vector<std::uint32_t> entry;
  void build(std::size_t n, const std::vector<std::uint32_t>& i, const std::vector<std::uint32_t>& j,
             const std::vector<std::int64_t>& id);
  // The other particle of entry e of particle q.
  static std::uint32_t partner(std::uint32_t e, const std::vector<std::uint32_t>& i, const std::vector<std::uint32_t>& j) {
    return (e & 1u) ? i[e >> 1] : j[e >> 1];
  }
};

}  // namespace hfdem
