// Console formatting of SI values with engineering prefixes (core/si_format.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "core/si_format.hpp"

using namespace hfdem;

TEST(SiFormat, EngineeringPrefixesAndSignificantDigits) {
  EXPECT_EQ(si_prefixed(72231431183.427917, "Pa"), "72.2 GPa");
  EXPECT_EQ(si_prefixed(7.2231431183e9, "Pa"), "7.22 GPa");
  EXPECT_EQ(si_prefixed(722.31431183e9, "Pa"), "722 GPa");
  EXPECT_EQ(si_prefixed(1.0, "Pa"), "1.00 Pa");
  EXPECT_EQ(si_prefixed(-3.5e6, "Pa"), "-3.50 MPa");
  EXPECT_EQ(si_prefixed(2.5e-7, "s"), "250 ns");
  EXPECT_EQ(si_prefixed(1.234e-5, "s"), "12.3 \xC2\xB5s");
  EXPECT_EQ(si_prefixed(0.0123, "m"), "12.3 mm");
  EXPECT_EQ(si_prefixed(0.0, "Pa"), "0 Pa");
  // Rounding carries into the next prefix: 999.96 kPa at 3 digits is 1.00 MPa.
  EXPECT_EQ(si_prefixed(999960.0, "Pa"), "1.00 MPa");
  EXPECT_EQ(si_prefixed(999.4, "Pa"), "999 Pa");
  EXPECT_EQ(si_prefixed(72231431183.427917, "Pa", 5), "72.231 GPa");
  EXPECT_EQ(si_prefixed(72231431183.427917, "Pa", 1), "70 GPa");
  // Beyond yotta: scientific notation with the bare unit.
  EXPECT_EQ(si_prefixed(3e30, "Pa"), "3.00e+30 Pa");
  EXPECT_EQ(si_prefixed(std::nan(""), "Pa"), "nan Pa");
}

TEST(SiFormat, QuantityBySystem) {
  EXPECT_EQ(format_quantity(72231431183.427917, "stress", "SI"), "72.2 GPa");
  EXPECT_EQ(format_quantity(0.2512345, "-", "SI"), "0.251");
  EXPECT_EQ(format_quantity(1.5e5, "force per unit thickness", "SI"), "150 kN/m");
  // Normalised units: no prefixes (the unit is a reference scale), the label in brackets.
  EXPECT_EQ(format_quantity(0.0123456, "stress", "normalised"), "0.0123 [E]");
  EXPECT_EQ(format_quantity(3.5e-7, "time", "SI"), "350 ns");
}
