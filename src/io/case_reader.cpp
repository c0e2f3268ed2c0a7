#include "io/case_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <utility>
#include <vector>
#include <sstream>

namespace hfdem {

namespace {
SourceMark mark_of(const std::string& file, const YAML::Node& n) {
  SourceMark m{file, 0, 0};
  if (n.IsDefined()) {
    auto mk = n.Mark();
    if (mk.line >= 0) {
      m.line = mk.line + 1;
      m.column = mk.column + 1;
    }
  }
  return m;
}

// A map key as text. YAML allows any node as a key (`[a, b]: 1`, `~: 1`);
// yaml-cpp would throw a bare YAML::BadConversion, so name the key's place.
std::string key_text(const std::string& file, const YAML::Node& key, const std::string& map_path) {
  if (!key.IsScalar())
    throw InputError(map_path, mark_of(file, key),
                     std::string(key.IsNull() ? "a key is empty (~ or null)" : "a key is a list or a mapping") +
                         (map_path.empty() ? " in the top-level mapping" : "") + "; expected a key name");
  return key.Scalar();
}

// YAML wants the keys of a map unique, but yaml-cpp keeps every pair and a
// lookup finds the first, so a repeated key (a second `time:` further down)
// would be silently ignored. Each collection is checked once: an alias is
// the node it names (same mark), and re-walking aliases would let a short
// file ("billion laughs") cost billions of steps.
void reject_duplicate_keys(const std::string& file, const YAML::Node& n, const std::string& path,
                           std::set<std::pair<int, int>>& done) {
  if (!n.IsMap() && !n.IsSequence()) return;
  const YAML::Mark mk = n.Mark();
  if (!done.insert({mk.line, mk.column}).second) return;
  if (n.IsMap()) {
    std::map<std::string, int> seen;  // key -> line of its first use
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) continue;  // reported where the map is read (key_text)
      const std::string k = it->first.Scalar();
      const std::string kp = path.empty() ? k : path + "." + k;
      const SourceMark m = mark_of(file, it->first);
      auto [pos, fresh] = seen.emplace(k, m.line);
      if (!fresh)
        throw InputError(kp, m, "duplicate key (first given at line " + std::to_string(pos->second) +
                                    "); a key may appear once in a mapping");
      reject_duplicate_keys(file, it->second, kp, done);
    }
  } else {
    for (std::size_t i = 0; i < n.size(); ++i)
      reject_duplicate_keys(file, n[i], path + "[" + std::to_string(i) + "]", done);
  }
}

std::shared_ptr<CaseDocument::State> parse(const std::string& text, const std::string& name) {
  auto s = std::make_shared<CaseDocument::State>();
  s->file = name;
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const auto line_start = text.rfind('\n', nul);  // npos on the first line
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n'));
    const int column = static_cast<int>(line_start == std::string::npos ? nul + 1 : nul - line_start);
    throw InputError("", {name, line, column}, "the file holds binary data (a NUL byte); expected a YAML case file");
  }
  try {
    s->doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError("", {name, e.mark.line + 1, e.mark.column + 1}, "not valid YAML: " + e.msg);
  }
  if (!s->doc.IsDefined() || s->doc.IsNull())
    throw InputError("", {name, 1, 1}, "the case file is empty (no keys, only blanks or comments); expected a YAML "
                                       "mapping of case keys");
  if (!s->doc.IsMap())
    throw InputError("", mark_of(name, s->doc), "expected a YAML mapping of case keys at the top level");
  std::set<std::pair<int, int>> done;
  reject_duplicate_keys(name, s->doc, "", done);
  return s;
}
}  // namespace

CaseDocument CaseDocument::from_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("", {path, 0, 0}, "cannot open the case file");
  std::stringstream ss;
  ss << f.rdbuf();
  return CaseDocument(parse(ss.str(), path));
}

CaseDocument CaseDocument::from_string(const std::string& text, const std::string& name) {
  return CaseDocument(parse(text, name));
}

CaseNode CaseDocument::root() { return CaseNode(state_, state_->doc, ""); }

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

void CaseDocument::reject_unknown_keys() const {
  // Walk the tree; a map whose path was queried must hold only queried keys.
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n,
                                                                         const std::string& path) {
    if (n.IsMap()) {
      auto q = state_->queried.find(path);
      if (q == state_->queried.end()) return;  // a free-form map nobody inspected key by key
      for (auto it = n.begin(); it != n.end(); ++it) {
        std::string k = key_text(state_->file, it->first, path);
        std::string kp = path.empty() ? k : path + "." + k;
        if (!q->second.count(k)) {
          std::string best;
          std::size_t bd = 1000;
          for (const auto& known : q->second) {
            std::size_t d = edit_distance(k, known);
            if (d < bd) { bd = d; best = known; }
          }
          std::string msg = "unknown key";
          if (!best.empty() && bd <= std::max<std::size_t>(2, k.size() / 3)) msg += "; did you mean '" + best + "'?";
          else if (!q->second.empty()) {
            msg += "; known keys here:";
            for (const auto& known : q->second) msg += " " + known;
          }
          throw InputError(kp, mark_of(state_->file, it->first), msg);
        }
        walk(it->second, kp);
      }
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) walk(n[i], path + "[" + std::to_string(i) + "]");
    }
  };
  walk(state_->doc, "");
}

SourceMark CaseDocument::locate(const std::string& key_path) const {
  // yaml-cpp's Node::operator= assigns content, so walk with reset().
  YAML::Node cur;
  cur.reset(state_->doc);
  bool found = false;
  std::size_t start = 0;
  while (true) {
    std::size_t dot = key_path.find('.', start);
    std::string key = key_path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    // "wells[0]": the key, then list items by index.
    std::vector<std::size_t> items;
    for (std::size_t b; (b = key.rfind('[')) != std::string::npos && key.back() == ']';) {
      items.insert(items.begin(), std::strtoul(key.c_str() + b + 1, nullptr, 10));
      key.erase(b);
    }
    if (!cur.IsMap()) break;
    const YAML::Node& cc = cur;
    YAML::Node next = cc[key];
    if (!next.IsDefined()) break;
    cur.reset(next);
    found = true;
    bool complete = true;
    for (std::size_t i : items) {
      const YAML::Node& seq = cur;
      if (!seq.IsSequence() || i >= seq.size()) {
        complete = false;
        break;
      }
      YAML::Node item = seq[i];
      cur.reset(item);
    }
    if (!complete || dot == std::string::npos) break;
    start = dot + 1;
  }
  return found ? mark_of(state_->file, cur) : SourceMark{state_->file, 0, 0};
}

SourceMark CaseNode::mark() const { return mark_of(state_->file, node_); }

void CaseNode::fail(const std::string& message) const { throw InputError(path_, mark(), message); }

void CaseNode::fail_key(const std::string& key, const std::string& message) const {
  YAML::Node n = node_.IsMap() ? node_[key] : YAML::Node();
  SourceMark m = (n.IsDefined() && !n.IsNull()) ? mark_of(state_->file, n) : mark();
  if (n.IsDefined() && n.IsNull()) m = mark();
  throw InputError(child_path(key), m, message);
}

YAML::Node CaseNode::get(const std::string& key) const {
  if (!node_.IsMap()) fail("expected a mapping (key: value pairs) here");
  state_->queried[path_].insert(key);
  // Use a const node so operator[] never inserts.
  const YAML::Node& cn = node_;
  return cn[key];
}

bool CaseNode::has(const std::string& key) const {
  YAML::Node n = get(key);
  return n.IsDefined() && !n.IsNull();
}

CaseNode CaseNode::child(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail("missing required key '" + key + "'");
  return CaseNode(state_, n, child_path(key));
}

std::optional<CaseNode> CaseNode::optional_child(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  return CaseNode(state_, n, child_path(key));
}

std::vector<CaseNode> CaseNode::items() const {
  if (!node_.IsSequence()) fail("expected a list");
  std::vector<CaseNode> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.emplace_back(state_, node_[i], path_ + "[" + std::to_string(i) + "]");
  return out;
}

std::vector<std::string> CaseNode::keys() const {
  if (!node_.IsMap()) fail("expected a mapping (key: value pairs) here");
  std::vector<std::string> out;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    out.push_back(key_text(state_->file, it->first, path_));
    state_->queried[path_].insert(out.back());
  }
  return out;
}

double CaseNode::scalar_number(const YAML::Node& n, const std::string& path, Dimension d) const {
  SourceMark m = mark_of(state_->file, n);
  if (!n.IsScalar()) throw InputError(path, m, "expected a number" + std::string(d == dim::none ? "" : " (with a unit of " + d.str() + ")"));
  const std::string text = n.Scalar();
  std::string err;
  auto q = parse_quantity(text, &err);
  if (!q) throw InputError(path, m, err);
  bool has_unit = text.find_first_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ") != std::string::npos;
  // "1e-3" has a letter but no unit: decide by the parsed dimension and a trailing unit token.
  if (has_unit) {
    char* end = nullptr;
    std::strtod(text.c_str(), &end);
    std::string rest(end);
    has_unit = rest.find_first_not_of(" \t") != std::string::npos;
  }
  if (!has_unit) return q->value;
  if (q->dimension != d)
    throw InputError(path, m, "wrong dimension: '" + text + "' is " + q->dimension.str() + ", expected " + d.str());
  // A unit's factor can take a finite number out of range ("1 km^400/m^400").
  auto finite = [&](double v) {
    if (!std::isfinite(v))
      throw InputError(path, m, "'" + text + "' is not a finite number in the case's units");
    return v;
  };
  if (d == dim::none) return finite(q->value);
  if (!state_->units.can_convert())
    throw InputError(path, m, "a value with a unit needs reference scales in normalised units (units.reference)");
  return finite(state_->units.from_si(q->value, d));
}

double CaseNode::number(const std::string& key, Dimension d) const {
  YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail("missing required key '" + key + "' (a number" + std::string(d == dim::none ? "" : ", " + d.str()) + ")");
  return scalar_number(n, child_path(key), d);
}

double CaseNode::number_or(const std::string& key, double fallback, Dimension d) const {
  YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  return scalar_number(n, child_path(key), d);
}

double CaseNode::as_number(Dimension d) const { return scalar_number(node_, path_, d); }

long long CaseNode::integer(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail("missing required key '" + key + "' (an integer)");
  try {
    if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
    return n.as<long long>();
  } catch (const YAML::Exception&) {
    throw InputError(child_path(key), mark_of(state_->file, n), "expected an integer");
  }
}

long long CaseNode::integer_or(const std::string& key, long long fallback) const {
  return has(key) ? integer(key) : fallback;
}

bool CaseNode::boolean_or(const std::string& key, bool fallback) const {
  YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  try {
    if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    throw InputError(child_path(key), mark_of(state_->file, n), "expected true or false");
  }
}

std::string CaseNode::string(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail("missing required key '" + key + "' (a string)");
  if (!n.IsScalar()) throw InputError(child_path(key), mark_of(state_->file, n), "expected a string");
  return n.Scalar();
}

std::string CaseNode::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

std::string CaseNode::choice(const std::string& key, const std::vector<std::string>& options) const {
  std::string v = string(key);
  if (std::find(options.begin(), options.end(), v) != options.end()) return v;
  std::string msg = "'" + v + "' is not one of:";
  for (const auto& o : options) msg += " " + o;
  throw InputError(child_path(key), mark_of(state_->file, get(key)), msg);
}

std::string CaseNode::choice_or(const std::string& key, const std::vector<std::string>& options,
                                const std::string& fallback) const {
  return has(key) ? choice(key, options) : fallback;
}

std::vector<double> CaseNode::numbers(const std::string& key, Dimension d) const {
  YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail("missing required key '" + key + "' (a list of numbers)");
  if (!n.IsSequence()) throw InputError(child_path(key), mark_of(state_->file, n), "expected a list of numbers, e.g. [1, 2]");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(scalar_number(n[i], child_path(key) + "[" + std::to_string(i) + "]", d));
  return out;
}

Vec3 CaseNode::vec3_or(const std::string& key, Vec3 fallback, Dimension d) const {
  if (!has(key)) return fallback;
  auto v = numbers(key, d);
  if (v.size() != 2 && v.size() != 3) fail_key(key, "expected 2 or 3 numbers, got " + std::to_string(v.size()));
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

void CaseNode::require_positive(const std::string& key, double v) const {
  if (!(v > 0) || !std::isfinite(v)) fail_key(key, "must be a positive number, got " + std::to_string(v));
}
void CaseNode::require_nonnegative(const std::string& key, double v) const {
  if (!(v >= 0) || !std::isfinite(v)) fail_key(key, "must be zero or positive, got " + std::to_string(v));
}
void CaseNode::require_range(const std::string& key, double v, double lo, double hi) const {
  if (!(v >= lo && v <= hi))
    fail_key(key, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
}

UnitSystem parse_units(const CaseNode& root) {
  const auto u = root.optional_child("units");
  if (!u) return UnitSystem::normalised_without_reference();
  if (!u->is_map()) {
    const std::string s = root.choice("units", {"SI", "normalised"});
    return s == "SI" ? UnitSystem::si() : UnitSystem::normalised_without_reference();
  }
  const std::string s = u->choice_or("system", {"SI", "normalised"}, "normalised");
  const auto ref = u->optional_child("reference");
  if (s == "SI") {
    if (ref) u->fail_key("reference", "SI units take no reference scales");
    return UnitSystem::si();
  }
  if (!ref) return UnitSystem::normalised_without_reference();
  // Reference scales are read as SI quantities whatever the document's units are.
  auto si_value = [&](const std::string& key, Dimension d) {
    std::string err;
    const auto q = parse_quantity(ref->string(key), &err);
    if (!q) ref->fail_key(key, err);
    if (q->dimension != d && q->dimension != dim::none)
      ref->fail_key(key, "wrong dimension: expected " + d.str());
    if (!(q->value > 0) || !std::isfinite(q->value)) ref->fail_key(key, "must be a positive finite number");
    return q->value;
  };
  return UnitSystem::normalised(si_value("length", dim::length), si_value("stress", dim::stress),
                                si_value("density", dim::density));
}

}  // namespace hfdem
