#pragma once
// Numbers a person reads: SI values with engineering prefixes and a few
// significant digits ("E = 72.2 GPa", not "72231431183.427917 [Pa]"). Only
// for the console; files keep full precision.
#include <string>

namespace hfdem {

// value in SI units of `unit` ("Pa", "s", "N/m", "m^2", ...) as "72.2 GPa":
// `digits` significant digits (>= 1), the prefix of the power of 1000 that
// leaves 1 <= |mantissa| < 1000 after rounding (y .. Y; outside that range,
// scientific notation with the bare unit). 0 gives "0 Pa"; NaN and infinity
// print as such. An empty unit gives the number alone (prefixes still apply
// only when `unit` is non-empty: a bare number is printed with %.{digits}g).
std::string si_prefixed(double value, const std::string& unit, int digits = 3);

// A result as the console prints it: `kind` is a dimension word of the
// results ("stress", "time", "length", "force per unit thickness", "-" for a
// dimensionless number, or a unit string). SI cases get si_prefixed with the
// SI unit; normalised cases get %.{digits}g and the unit label in brackets
// ("0.0123 [E]"); dimensionless values get %.{digits}g.
std::string format_quantity(double value, const std::string& kind, const std::string& system, int digits = 3);

}  // namespace hfdem
