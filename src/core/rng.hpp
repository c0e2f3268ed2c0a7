#pragma once
// Deterministic random numbers: the same seed gives the same stream on every
// platform (std:: distributions are implementation-defined, so we map the
// 64-bit engine output to [0,1) ourselves).
#include <cstdint>
#include <random>

namespace hfdem {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : eng_(seed) {}
  double uniform() { return static_cast<double>(eng_() >> 11) * 0x1.0p-53; }  // [0,1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::uint64_t next() { return eng_(); }
  // Standard normal by Box-Muller (deterministic, no cached pair).
  double normal() {
    double u1 = uniform(), u2 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::mt19937_64 eng_;
};

}  // namespace hfdem
