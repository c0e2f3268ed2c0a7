#pragma once
// Helpers shared by the tests that drive files and the hfdem binary.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hfdem::test_util {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// An empty scratch folder path under the build tree (the folder itself is not created).
inline std::filesystem::path scratch(const std::string& group, const std::string& name) {
  std::filesystem::path d = std::filesystem::path(HFDEM_BINARY_DIR) / group / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d.parent_path());
  return d;
}

// Writes `yaml` to a fresh scratch folder (group/name) as case.yaml and
// returns its path.
inline std::filesystem::path write_case(const std::string& group, const std::string& name, const std::string& yaml) {
  const auto dir = scratch(group, name);
  std::filesystem::create_directories(dir);
  const auto path = dir / "case.yaml";
  std::ofstream(path) << yaml;
  return path;
}

}  // namespace hfdem::test_util
