// Constitutive laws: cubic law (VERIFICATION 12 in conductance form), wedge
// aperture (14), porosity-aperture law (15), eq. 22 ratios.
#include <gtest/gtest.h>

#include <cmath>

#include "flow/laws.hpp"
#include "flow/network.hpp"

using namespace hfdem;

TEST(CubicLaw, ConductanceIsApertureCubedOverTwelveMuL) {
  // C = e^3 W / (12 mu L): e = 1e-4 m, W = 1 m, mu = 1e-3 Pa s, L = 2 m ->
  // 1e-12 / (12e-3 * 2) = 4.1666...e-11 m^3/(s Pa). Pure arithmetic: 1e-14.
  const CubicLaw law{1e-3, 1.0};
  EXPECT_NEAR(law.conductance(1e-4, 2.0) / (1e-12 / 24e-3), 1.0, 1e-14);
  // Doubling the aperture multiplies the flow by 8; doubling W by 2.
  EXPECT_NEAR(law.flow(2e-4, 2.0, 3.0, 1.0) / law.flow(1e-4, 2.0, 3.0, 1.0), 8.0, 1e-13);
  const CubicLaw thick{1e-3, 2.0};
  EXPECT_NEAR(thick.conductance(1e-4, 2.0) / law.conductance(1e-4, 2.0), 2.0, 1e-14);
}

TEST(WedgeAperture, MatchesVerificationValue) {
  // VERIFICATION 14: e_i = 1, e_j = 2 -> e^3 = 2*1*4/3 = 8/3, e = 1.38672...
  // The listed 1.387 has 4 significant digits, so |e - 1.387| < 5e-4.
  const double e = wedge_aperture(1.0, 2.0);
  EXPECT_NEAR(e, 1.387, 5e-4);
  EXPECT_NEAR(e * e * e, 8.0 / 3.0, 1e-14);
  // Symmetric in its arguments, and e_i = e_j gives e_i (a parallel plate).
  EXPECT_DOUBLE_EQ(wedge_aperture(2.0, 1.0), e);
  EXPECT_NEAR(wedge_aperture(0.7, 0.7), 0.7, 1e-15);
  // The bracket form of eq. 12 with the cube root restored is the same number.
  const double r = 0.5;
  EXPECT_NEAR(e, 1.5 * std::cbrt(16 * r * r / std::pow(1 + r, 4)), 1e-14);
  // A closed end closes the segment.
  EXPECT_EQ(wedge_aperture(0.0, 1.0), 0.0);
}

namespace {
// Composite Simpson rule for int_0^1 dx / e(x)^3 with e(x) linear from a to b.
double simpson_inverse_cube(double a, double b, int intervals) {
  auto f = [&](double x) { const double e = a + (b - a) * x; return 1.0 / (e * e * e); };
  const double h = 1.0 / intervals;
  double s = f(0.0) + f(1.0);
  for (int k = 1; k < intervals; ++k) s += (k % 2 ? 4.0 : 2.0) * f(k * h);
  return s * h / 3.0;
}
}  // namespace

TEST(WedgeAperture, EqualsNumericalIntegrationOfTheCubicLaw) {
  // In series along a segment of unit length with linear aperture e(x), the
  // resistance is (12 mu / W) int dx/e^3, so the hydraulic aperture obeys
  // 1/e_h^3 = int_0^1 dx / e(x)^3. Simpson with 20000 intervals: the error
  // bound h^4/180 max|f''''| = 6.25e-18/180 * 360*1.4^4/0.3^7 ~ 2e-13 on an
  // integral of 3.84, so 1e-12 relative is safe and still sharp.
  for (const auto& [a, b] : {std::pair{0.3, 1.7}, std::pair{1.0, 2.0}, std::pair{2.0, 0.5}}) {
    const double eh3 = 1.0 / simpson_inverse_cube(a, b, 20000);
    const double e = wedge_aperture(a, b);
    EXPECT_NEAR(e * e * e / eh3, 1.0, 1e-12) << a << " " << b;
  }
  // seed/NOTES.md: 0.3 / 1.7 -> 0.6383 (4 digits); the printed eq. 12 would give 0.2601.
  EXPECT_NEAR(wedge_aperture(0.3, 1.7), 0.6383, 5e-5);
  EXPECT_GT(std::abs(wedge_aperture(0.3, 1.7) - 0.2601), 0.3);
}

TEST(PorosityAperture, DoublePorosityGivesTwoRootTwo) {
  // VERIFICATION 15: e = e0 (phi/phi0)^1.5; phi = 2 phi0 -> 2^1.5 e0 = 2.8284 e0.
  const PorosityAperture law{0.5, 0.2, 0.0, HUGE_VAL};
  EXPECT_NEAR(law.evaluate(0.4) / 0.5, 2.0 * std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(law.evaluate(0.4) / 0.5, 2.828, 5e-4);
  EXPECT_NEAR(law.evaluate(0.2), 0.5, 1e-15);
}

TEST(PorosityAperture, TransmissivityScalesAsPorosityRatioToThePower4Point5) {
  // T ~ e^3 = e0^3 (phi/phi0)^4.5 (eqs. 8 and 9); exact up to round-off.
  const PorosityAperture law{0.1, 0.25, 0.0, HUGE_VAL};
  const CubicLaw cubic{1.0, 1.0};
  for (double phi : {0.05, 0.2, 0.3, 0.5, 0.9}) {
    const double ratio = cubic.conductance(law.evaluate(phi), 1.0) / cubic.conductance(0.1, 1.0);
    EXPECT_NEAR(ratio / std::pow(phi / 0.25, 4.5), 1.0, 1e-13) << phi;
  }
  // Permeability k = e^2/12 scales as (phi/phi0)^3 (eq. 10).
  EXPECT_NEAR(fracture_permeability(law.evaluate(0.5)) / fracture_permeability(0.1), 8.0, 1e-13);
}

TEST(PorosityAperture, ClampsToBounds) {
  const PorosityAperture law{1.0, 0.2, 0.25, 2.0};
  EXPECT_EQ(law.evaluate(0.0), 0.25);    // emptied cell: closed to e_min, not to 0
  EXPECT_EQ(law.evaluate(-0.1), 0.25);   // negative porosity (overlap) treated as 0
  EXPECT_EQ(law.evaluate(1.0), 2.0);     // (5)^1.5 = 11.2 clamped to e_max
  EXPECT_NEAR(law.evaluate(0.25), std::pow(1.25, 1.5), 1e-15);
}

TEST(PorosityAperture, CellWithNoVoidKeepsItsInitialAperture) {
  // phi0 = 0 (no void in the cell at the start): eq. 9 has no reference, so
  // the node keeps e0 whatever its porosity (defect: it was driven to e_min).
  const PorosityAperture law{0.7, 0.0, 0.07, 7.0};
  EXPECT_FALSE(law.coupled());
  for (double phi : {0.0, 0.1, 0.5, 1.0}) EXPECT_EQ(law.evaluate(phi), 0.7) << phi;
  const PorosityAperture clamped{0.7, -1e-3, 1.0, 7.0};  // e0 below its own clamp
  EXPECT_EQ(clamped.evaluate(0.3), 1.0);
  EXPECT_TRUE((PorosityAperture{0.7, 1.0, 0.0, HUGE_VAL}.coupled()));  // no solid: eq. 9 with phi0 = 1
}

TEST(ApertureRatios, FollowEquation22) {
  // Three nodes in a chain; apertures raised at one node. Eq. 22a sums both
  // ends of every segment: (2+3) + (3+1) over (1+1) + (1+1) = 9/4. Eq. 22b sums
  // e^2 over nodes: (4 + 9 + 1) / 3 = 14/3.
  FlowNetwork net;
  for (double x : {0.0, 1.0, 2.0}) {
    FlowNode n;
    n.position = {x, 0, 0};
    n.aperture = n.initial_aperture = 1.0;
    net.nodes.push_back(n);
  }
  net.segments = {{0, 1, 1.0, 0}, {1, 2, 1.0, 0}};
  net.nodes[0].aperture = 2.0;
  net.nodes[1].aperture = 3.0;
  const ApertureRatios r = aperture_ratios(net);
  EXPECT_NEAR(r.mean_aperture, 9.0 / 4.0, 1e-15);
  EXPECT_NEAR(r.permeability, 14.0 / 3.0, 1e-15);
}
