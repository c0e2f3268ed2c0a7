#pragma once
// Typed, checked access to a YAML case file. Every lookup knows its key path
// and source line, so an error says where it is and what was expected; keys
// never asked for are reported as unknown with the nearest known key.
// Physics code never sees this class: io/ turns it into plain config structs.
#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"
#include "core/vec.hpp"

namespace hfdem {

class CaseNode;

// Owns the parsed document and the record of which keys were asked for.
class CaseDocument {
 public:
  static CaseDocument from_file(const std::string& path);
  static CaseDocument from_string(const std::string& text, const std::string& name = "<string>");
  CaseNode root();
  const std::string& file() const { return state_->file; }
  // Units used to convert quantities written with a unit (set once known).
  void set_units(const UnitSystem& u) { state_->units = u; }
  // Throws InputError for the first key that no lookup asked for.
  void reject_unknown_keys() const;
  // Where a key path ("time.dt") stands in the file (line 0 if absent).
  SourceMark locate(const std::string& key_path) const;

  struct State {
    std::string file;
    YAML::Node doc;
    UnitSystem units = UnitSystem::si();
    std::map<std::string, std::set<std::string>> queried;  // map path -> keys asked for
  };

 private:
  explicit CaseDocument(std::shared_ptr<State> s) : state_(std::move(s)) {}
  std::shared_ptr<State> state_;
};

class CaseNode {
 public:
  CaseNode(std::shared_ptr<CaseDocument::State> s, YAML::Node n, std::string path)
      : state_(std::move(s)), node_(std::move(n)), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  SourceMark mark() const;
  [[noreturn]] void fail(const std::string& message) const;
  [[noreturn]] void fail_key(const std::string& key, const std::string& message) const;

  bool has(const std::string& key) const;
  CaseNode child(const std::string& key) const;                 // required map/sequence
  std::optional<CaseNode> optional_child(const std::string& key) const;
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  std::vector<CaseNode> items() const;                          // sequence elements
  std::vector<std::string> keys() const;                        // map keys (marks them asked for)

  // Scalars. `dimension` converts "10 MPa" into the run's units; a bare
  // number is taken to be in the run's units already.
  double number(const std::string& key, Dimension d = dim::none) const;
  double number_or(const std::string& key, double fallback, Dimension d = dim::none) const;
  // This node itself as a quantity (for sequence items).
  double as_number(Dimension d = dim::none) const;
  long long integer(const std::string& key) const;
  long long integer_or(const std::string& key, long long fallback) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  std::string choice(const std::string& key, const std::vector<std::string>& options) const;
  std::string choice_or(const std::string& key, const std::vector<std::string>& options,
                        const std::string& fallback) const;
  std::vector<double> numbers(const std::string& key, Dimension d = dim::none) const;
  Vec3 vec3_or(const std::string& key, Vec3 fallback, Dimension d = dim::none) const;

  // Range checks that name the key.
  void require_positive(const std::string& key, double v) const;
  void require_nonnegative(const std::string& key, double v) const;
  void require_range(const std::string& key, double v, double lo, double hi) const;

 private:
  YAML::Node get(const std::string& key) const;  // marks the key as asked for
  std::string child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  double scalar_number(const YAML::Node& n, const std::string& path, Dimension d) const;

  std::shared_ptr<CaseDocument::State> state_;
  YAML::Node node_;
  std::string path_;
};

// Reads the root key `units` (default: normalised without reference scales):
//   units: SI | normalised
//   units: {system: normalised, reference: {length: "1 mm", stress: "60 GPa", density: "2650 kg/m^3"}}
// Reference values are read as SI quantities whatever the document's units
// are, so it may be called again. Callers pass the result to
// CaseDocument::set_units so that quantities written with a unit convert.
UnitSystem parse_units(const CaseNode& root);

// Edit distance used for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace hfdem
