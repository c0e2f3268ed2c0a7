#pragma once
// Runs the hfdem binary for the CLI tests.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "../common/test_files.hpp"

namespace hfdem::cli_test {

namespace fs = std::filesystem;

inline const std::string kExe = std::string(HFDEM_BINARY_DIR) + "/hfdem";
inline const std::string kDir = HFDEM_CLI_DIR;

struct Result {
  int status;
  std::string output;  // stdout and stderr
};

// `hfdem ARGS`, run by the shell after `prefix` (e.g. "cd DIR && HOME=X").
inline Result run(const std::string& args, const std::string& prefix = "") {
  std::string cmd = (prefix.empty() ? "" : prefix + " ") + kExe + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  int st = p ? pclose(p) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

inline fs::path scratch(const std::string& name) { return hfdem::test_util::scratch("test_cli_scratch", name); }

}  // namespace hfdem::cli_test
