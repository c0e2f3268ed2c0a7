#include "core/units.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>

namespace hfdem {

std::string Dimension::str() const {
  if (*this == dim::none) return "dimensionless";
  std::string s;
  auto put = [&](const char* n, int e) {
    if (e == 0) return;
    if (!s.empty()) s += "*";
    s += n;
    if (e != 1) s += "^" + std::to_string(e);
  };
  put("m", L);
  put("kg", M);
  put("s", T);
  return s;
}

namespace {

struct UnitDef {
  double factor;
  Dimension d;
};

const std::map<std::string, UnitDef>& unit_table() {
  static const std::map<std::string, UnitDef> t = {
      {"m", {1, dim::length}},          {"km", {1e3, dim::length}},      {"cm", {1e-2, dim::length}},
      {"mm", {1e-3, dim::length}},      {"um", {1e-6, dim::length}},     {"s", {1, dim::time}},
      {"ms", {1e-3, dim::time}},        {"us", {1e-6, dim::time}},       {"min", {60, dim::time}},
      {"h", {3600, dim::time}},         {"day", {86400, dim::time}},     {"kg", {1, dim::mass}},
      {"g", {1e-3, dim::mass}},         {"t", {1e3, dim::mass}},         {"N", {1, dim::force}},
      {"kN", {1e3, dim::force}},        {"MN", {1e6, dim::force}},       {"Pa", {1, dim::stress}},
      {"kPa", {1e3, dim::stress}},      {"MPa", {1e6, dim::stress}},     {"GPa", {1e9, dim::stress}},
      {"mPa", {1e-3, dim::stress}},     {"bar", {1e5, dim::stress}},     {"J", {1, {2, 1, -2}}},
      {"L", {1e-3, {3, 0, 0}}},         {"Hz", {1, {0, 0, -1}}},
  };
  return t;
}

Dimension scaled(Dimension d, int e) { return {d.L * e, d.M * e, d.T * e}; }
Dimension added(Dimension a, Dimension b) { return {a.L + b.L, a.M + b.M, a.T + b.T}; }

}  // namespace

std::optional<SiQuantity> parse_quantity(const std::string& text, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<SiQuantity> {
    if (error) *error = why;
    return std::nullopt;
  };
  const char* begin = text.c_str();
  char* end = nullptr;
  double v = std::strtod(begin, &end);
  if (end == begin) return fail("expected a number, optionally followed by a unit, got '" + text + "'");
  if (!std::isfinite(v)) return fail("the number in '" + text + "' is not finite");
  std::string rest(end);
  size_t p = 0;
  while (p < rest.size() && std::isspace(static_cast<unsigned char>(rest[p]))) ++p;
  SiQuantity q{v, dim::none};
  if (p == rest.size()) return q;
  int sign = +1;  // +1 multiplies, -1 divides
  bool expect_unit = true;
  while (p < rest.size()) {
    if (expect_unit) {
      size_t s = p;
      while (p < rest.size() && std::isalpha(static_cast<unsigned char>(rest[p]))) ++p;
      std::string name = rest.substr(s, p - s);
      if (name.empty()) return fail("expected a unit name in '" + text + "'");
      int e = 1;
      if (p < rest.size() && rest[p] == '^') {
        ++p;
        size_t es = p;
        if (p < rest.size() && rest[p] == '-') ++p;
        while (p < rest.size() && std::isdigit(static_cast<unsigned char>(rest[p]))) ++p;
        if (es == p || (p == es + 1 && rest[es] == '-') || p - es > 4) return fail("bad exponent in '" + text + "'");
        e = std::atoi(rest.substr(es, p - es).c_str());
        if (e > 100 || e < -100) return fail("bad exponent in '" + text + "' (|exponent| <= 100)");
      }
      auto it = unit_table().find(name);
      if (it == unit_table().end()) return fail("unknown unit '" + name + "' in '" + text + "'");
      q.value *= std::pow(it->second.factor, sign * e);
      q.dimension = added(q.dimension, scaled(it->second.d, sign * e));
      expect_unit = false;
    } else {
      char c = rest[p++];
      if (c == '*' || c == '.') sign = +1;
      else if (c == '/') sign = -1;
      else if (std::isspace(static_cast<unsigned char>(c))) continue;
      else return fail("unexpected '" + std::string(1, c) + "' in '" + text + "'");
      expect_unit = true;
    }
  }
  if (expect_unit) return fail("'" + text + "' ends with an operator");
  return q;
}

UnitSystem UnitSystem::normalised(double length_m, double stress_pa, double density_kgm3) {
  // c = sqrt(E/rho); time scale = d / c; mass scale from stress = M L^-1 T^-2.
  double c = std::sqrt(stress_pa / density_kgm3);
  double T = length_m / c;
  double M = stress_pa * length_m * T * T;
  return UnitSystem("normalised", length_m, M, T);
}

double UnitSystem::from_si(double v, const Dimension& d) const {
  return v / (std::pow(length_, d.L) * std::pow(mass_, d.M) * std::pow(time_, d.T));
}
double UnitSystem::to_si(double v, const Dimension& d) const {
  return v * (std::pow(length_, d.L) * std::pow(mass_, d.M) * std::pow(time_, d.T));
}

}  // namespace hfdem
