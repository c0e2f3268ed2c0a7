#pragma once
// Units. hfdem computes in one consistent system per run: either SI, or the
// paper's normalised units (length by the mean particle diameter, stress by
// Young's modulus, time by the time an elastic wave needs to cross one mean
// diameter, so d = E = rho = 1). A case file says which; a quantity written
// with a unit ("10 MPa", "1 mPa*s") is converted to the run's system when
// the case is loaded, and nowhere else.
#include <optional>
#include <string>

namespace hfdem {

// Exponents of length, mass and time.
struct Dimension {
  int L = 0, M = 0, T = 0;
  friend constexpr bool operator==(const Dimension&, const Dimension&) = default;
  std::string str() const;
};

namespace dim {
inline constexpr Dimension none{0, 0, 0};
inline constexpr Dimension length{1, 0, 0};
inline constexpr Dimension volume{3, 0, 0};             // m^3 (per unit thickness in 2-D: m^2)
inline constexpr Dimension mass{0, 1, 0};
inline constexpr Dimension time{0, 0, 1};
inline constexpr Dimension velocity{1, 0, -1};
inline constexpr Dimension acceleration{1, 0, -2};
inline constexpr Dimension force{1, 1, -2};
inline constexpr Dimension stress{-1, 1, -2};           // Pa
inline constexpr Dimension density{-3, 1, 0};          // kg/m^3
inline constexpr Dimension viscosity{-1, 1, -1};       // Pa s
inline constexpr Dimension stiffness{0, 1, -2};        // N/m
inline constexpr Dimension strain_rate{0, 0, -1};
inline constexpr Dimension flow_rate{3, 0, -1};        // m^3/s (per unit thickness in 2-D: m^2/s)
inline constexpr Dimension compressibility{1, -1, 2};  // 1/Pa
inline constexpr Dimension stress_rate{-1, 1, -3};     // Pa/s
}  // namespace dim

// A quantity parsed from text: value in SI and its dimension.
struct SiQuantity {
  double value = 0;
  Dimension dimension;
};

// Parses "10 MPa", "2650 kg/m^3", "1e-3 Pa*s", "5 m^3/s". Returns nullopt
// and sets `error` when the text is not a number followed by a known unit.
std::optional<SiQuantity> parse_quantity(const std::string& text, std::string* error);

class UnitSystem {
 public:
  static UnitSystem si() { return UnitSystem("SI", 1.0, 1.0, 1.0); }
  // Normalised units with the SI values of the reference scales.
  static UnitSystem normalised(double length_m, double stress_pa, double density_kgm3);
  static UnitSystem normalised_without_reference() { return UnitSystem("normalised", 0, 0, 0); }

  const std::string& name() const { return name_; }
  bool can_convert() const { return length_ > 0; }
  // SI value -> value in this system.
  double from_si(double value_si, const Dimension& d) const;
  double to_si(double value, const Dimension& d) const;
  double length_scale() const { return length_; }
  double mass_scale() const { return mass_; }
  double time_scale() const { return time_; }

 private:
  UnitSystem(std::string name, double L, double M, double T) : name_(std::move(name)), length_(L), mass_(M), time_(T) {}
  std::string name_;
  double length_, mass_, time_;  // SI size of one unit of this system
};

}  // namespace hfdem
