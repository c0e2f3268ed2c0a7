// Orientation of the broken bonds under isotropic extension (issue 12): a
// random assembly breaks bonds of every direction alike, the hexagonal
// lattice only along its three bond directions (0, 60, 120 degrees).
// Histogram: 12 bins of 15 degrees of the bond normal, bin k centred on 15 k
// (observe/events.hpp); breaks counted up to the peak of the boundary's
// tensile reaction, where the first macro-crack localises
// (orientation_test_util.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "orientation_test_util.hpp"

using namespace hfdem;
using namespace hfdem::testing;

namespace {
void print(const char* what, const ExtensionResult& r) {
  std::printf("%s: %zu particles, %zu bonds, %zu breaks pre-peak (%zu total, peaked %d):", what, r.particles, r.bonds,
              r.pre_peak_breaks, r.total_breaks, r.peaked ? 1 : 0);
  for (auto h : r.hist) std::printf(" %zu", h);
  std::printf("\n");
}
}  // namespace

// The contrast: on the hex lattice every break lies in bins 0, 4 and 8.
TEST(Orientation, HexLatticeBreaksAlongItsThreeBondDirections) {
  const ExtensionResult r = isotropic_extension(extension_case("hex", 1, 24), 2e-5, 20000);
  print("hex", r);
  ASSERT_TRUE(r.peaked);
  ASSERT_GT(r.pre_peak_breaks, 100u);
  const double n = static_cast<double>(r.pre_peak_breaks);
  for (int k = 0; k < 12; ++k) {
    if (k % 4 == 0) EXPECT_GT(static_cast<double>(r.hist[k]), 0.25 * n) << "bin " << k;  // each peak > 1/4 (1/3 +- noise)
    else EXPECT_EQ(r.hist[k], 0u) << "bin " << k;
  }
}

// The reduced version of the test: today's `packing: random`, two
// seeds of a 30 x 30 box, about 360 breaks before the peak, n ~ 30 a bin.
// An isotropic damage puts a multinomial count in each bin, sd sqrt(n) (1 -
// 1/12 aside): the bound is the issue's own 3 sigma, 3 / sqrt(n) of the
// mean, ~55 % here (the full version under `long` pools 2,000 breaks:
// 3 / sqrt(167) = 23 %, the 25 %). What it catches: a lattice-like
// damage (3 of 12 bins: the others empty, beyond -100 %), a histogram of
// angles mod 90 or of the wrong bins (half the bins empty).
TEST(Orientation, RandomAssemblyBreaksInEveryDirectionReduced) {
  ExtensionResult all;
  for (std::uint64_t seed : {1u, 2u}) {
    const ExtensionResult r = isotropic_extension(extension_case("random", seed, 30), 2e-5, 20000);
    print("random", r);
    ASSERT_TRUE(r.peaked) << "seed " << seed;
    all.pre_peak_breaks += r.pre_peak_breaks;
    for (int k = 0; k < 12; ++k) all.hist[k] += r.hist[k];
  }
  print("random pooled", all);
  ASSERT_GT(all.pre_peak_breaks, 300u);
  const double mean = static_cast<double>(all.pre_peak_breaks) / 12;
  const double bound = 3 / std::sqrt(mean);
  for (int k = 0; k < 12; ++k)
    EXPECT_LE(std::abs(static_cast<double>(all.hist[k]) / mean - 1), bound) << "bin " << k << " of mean " << mean;
}
