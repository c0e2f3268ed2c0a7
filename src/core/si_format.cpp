#include "core/si_format.hpp"

#include <cmath>
#include <cstdio>

namespace hfdem {

namespace {

std::string gformat(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// SI unit and normalised label of a result's dimension word.
struct KindUnit {
  const char* kind;
  const char* si;
  const char* normalised;
};
constexpr KindUnit kKinds[] = {
    {"stress", "Pa", "E"},         {"time", "s", "t0"},     {"length", "m", "d"},
    {"force per unit thickness", "N/m", "E*d"}, {"force", "N", "E*d^2"}, {"velocity", "m/s", "d/t0"},
    {"permeability", "m^2", "d^2"},
};

}  // namespace

std::string si_prefixed(double value, const std::string& unit, int digits) {
  if (digits < 1) digits = 1;
  const std::string sep = unit.empty() ? "" : " ";
  if (!std::isfinite(value)) return gformat(value, digits) + sep + unit;
  if (value == 0) return "0" + sep + unit;
  if (unit.empty()) return gformat(value, digits);
  static const char* const prefix[] = {"y", "z", "a", "f", "p", "n", "\xC2\xB5", "m", "", "k", "M", "G", "T", "P", "E", "Z", "Y"};
  // Round to `digits` significant digits first, so that 999.96 k -> "1.00 M".
  const double mag = std::abs(value);
  int e10 = static_cast<int>(std::floor(std::log10(mag)));
  const double scale = std::pow(10.0, digits - 1 - e10);
  double rounded = std::round(mag * scale) / scale;
  if (rounded >= std::pow(10.0, e10 + 1)) ++e10;
  int group = (e10 >= 0 ? e10 : e10 - 2) / 3;  // floor(e10 / 3)
  if (group < -8 || group > 8) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*e", digits - 1, value);
    return std::string(buf) + " " + unit;
  }
  const double mantissa = (value < 0 ? -rounded : rounded) / std::pow(10.0, 3 * group);
  // Digits after the point: digits - 1 - (digits before it - 1).
  const int before = e10 - 3 * group + 1;  // 1, 2 or 3
  const int after = digits - before > 0 ? digits - before : 0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", after, mantissa);
  return std::string(buf) + " " + prefix[group + 8] + unit;
}

std::string format_quantity(double value, const std::string& kind, const std::string& system, int digits) {
  if (kind == "-" || kind.empty()) return gformat(value, digits);
  const char* si = kind.c_str();
  const char* norm = kind.c_str();
  for (const auto& k : kKinds)
    if (kind == k.kind) si = k.si, norm = k.normalised;
  if (system == "SI") return si_prefixed(value, si, digits);
  return gformat(value, digits) + " [" + norm + "]";
}

}  // namespace hfdem
