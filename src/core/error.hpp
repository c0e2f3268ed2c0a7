#pragma once
// The two kinds of failure a user sees. InputError: the case is wrong (exit 2).
// PhysicsError: the run became unphysical (NaN, unstable step); names step and particle.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace hfdem {

struct SourceMark {
  std::string file;
  int line = 0;    // 1-based, 0 = unknown
  int column = 0;  // 1-based, 0 = unknown
};

class InputError : public std::runtime_error {
 public:
  InputError(std::string key_path, SourceMark mark, std::string message)
      : std::runtime_error(format(key_path, mark, message)),
        key_path_(std::move(key_path)), mark_(std::move(mark)) {}
  const std::string& key_path() const { return key_path_; }
  const SourceMark& mark() const { return mark_; }

 private:
  static std::string format(const std::string& key, const SourceMark& m, const std::string& msg) {
    std::string s;
    if (!m.file.empty()) s += m.file + ":";
    if (m.line > 0) s += std::to_string(m.line) + ":" + std::to_string(m.column) + ": ";
    else if (!m.file.empty()) s += " ";
    if (!key.empty()) s += "'" + key + "': ";
    return s + msg;
  }
  std::string key_path_;
  SourceMark mark_;
};

class PhysicsError : public std::runtime_error {
 public:
  PhysicsError(std::int64_t step, std::int64_t particle_id, const std::string& message)
      : std::runtime_error("step " + std::to_string(step) +
                           (particle_id >= 0 ? ", particle " + std::to_string(particle_id) : std::string()) +
                           ": " + message),
        step_(step), particle_(particle_id) {}
  std::int64_t step() const { return step_; }
  std::int64_t particle() const { return particle_; }

 private:
  std::int64_t step_;
  std::int64_t particle_;
};

}  // namespace hfdem
