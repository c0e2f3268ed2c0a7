#pragma once
// Constitutive laws of fracture flow (Deng, Podgorney & Huang, eqs. 8-12).
// Small value types and pure functions; every quantity is in the caller's
// consistent unit system (SI or the paper's normalised units).
#include <algorithm>
#include <cmath>

namespace hfdem {

// Parallel-plate (cubic) law in pressure form, eq. 8 with h = p/(rho_f g):
//   Q = C (p_i - p_j),   C = e^3 W / (12 mu L)
// e hydraulic aperture, W out-of-plane thickness (1 per unit thickness in 2-D),
// mu dynamic viscosity, L segment length. The rho_f g of the head form cancels
// against h = p/(rho_f g), so no gravity enters the solve.
struct CubicLaw {
  double viscosity = 1.0;  // mu
  double thickness = 1.0;  // W

  // Conductance of a segment [volume / (time * pressure)].
  double conductance(double aperture, double length) const {
    return aperture * aperture * aperture * thickness / (12.0 * viscosity * length);
  }
  // Volumetric rate from i to j.
  double flow(double aperture, double length, double p_i, double p_j) const {
    return conductance(aperture, length) * (p_i - p_j);
  }
};

// Fluid properties. Gravity only converts pressure to head for output,
// h = p / (rho_f g): the 2-D network lies in a horizontal plane, so elevation
// does not drive flow (pressure is the piezometric pressure).
struct FluidProperties {
  double viscosity = 1.0;  // mu
  double density = 1.0;    // rho_f
  double gravity = 0.0;    // g (0: heads are not defined)

  // h = p / (rho_f g); NaN when g or rho_f is not positive.
  double head(double pressure) const {
    return gravity > 0 && density > 0 ? pressure / (density * gravity) : std::nan("");
  }
  // p = rho_f g h (needs g > 0).
  double pressure_from_head(double head) const { return density * gravity * head; }
};

// Hydraulic aperture of a wedge-shaped segment whose aperture varies linearly
// from e_i to e_j (eq. 12, corrected; see seed/NOTES.md). Integrating the cubic
// law along the segment, 1/e^3 = (1/L) int_0^L dx / e(x)^3, gives
//   e_ij^3 = 2 e_i^2 e_j^2 / (e_i + e_j)
//          = [(e_i + e_j)/2]^3 * 16 r^2 / (1 + r)^4,   r = e_i / e_j.
// The printed eq. 12 lacks the cube root on the bracket. e_i = e_j gives e_i.
inline double wedge_aperture(double e_i, double e_j) {
  if (!(e_i > 0) || !(e_j > 0)) return 0.0;  // a closed end closes the segment
  return std::cbrt(2.0 * e_i * e_i * e_j * e_j / (e_i + e_j));
}

// Intrinsic permeability of a parallel-plate fracture, eq. 11: k = e^2 / 12.
inline double fracture_permeability(double aperture) { return aperture * aperture / 12.0; }

// Porosity-aperture law, eq. 9: e = e0 (phi/phi0)^(3/2), from the
// Kozeny-type k = k0 (phi/phi0)^3 (eq. 10) with k = e^2/12 (eq. 11).
// The result is clamped to [e_min, e_max] so that a locally compacted or
// emptied cell can neither close the network (singular matrix) nor open it
// without bound. Transmissivity then scales as e^3 ~ (phi/phi0)^4.5.
struct PorosityAperture {
  double e0 = 1.0;     // initial aperture at porosity phi0
  double phi0 = 1.0;   // reference (initial) porosity, > 0
  double e_min = 0.0;  // lower clamp
  double e_max = HUGE_VAL;  // upper clamp

  // A cell with no void at the start (phi0 <= 0: the cell lies inside the
  // solid, e.g. a porosity cell smaller than a particle) has no reference
  // porosity, so eq. 9 is undefined there: such a node keeps its initial
  // aperture e0 (clamped) for the whole run, whatever its porosity does.
  // The coupled case warns about every such node (io/coupled_case.cpp).
  bool coupled() const { return phi0 > 0; }

  double evaluate(double phi) const {
    if (!coupled()) return std::clamp(e0, e_min, e_max);
    const double ratio = std::max(phi, 0.0) / phi0;
    const double e = e0 * ratio * std::sqrt(ratio);
    return std::clamp(e, e_min, e_max);
  }
};

}  // namespace hfdem
