#pragma once
// The output folder of a run (`hfdem run` and `hfdem flow`): made, marked as
// hfdem's, and locked for the run's lifetime.
//
// Every folder hfdem makes holds a marker file, `.hfdem-run`. The process
// that writes the folder holds an exclusive flock(2) on that file until it
// exits (the kernel drops it when the process dies, SIGKILL included), so a
// second hfdem can tell a folder that is being written. `--force` replaces
// an existing folder only when
//   - it is not the current folder, a folder above it, or the home folder;
//   - it holds the marker (or is empty), and no running hfdem holds its lock;
//   - everything in it is one of hfdem's own outputs (run_folder_owns below:
//     the names a run, a restart, `hfdem flow` and `hfdem plot` write).
// Otherwise it stops with InputError (key "--out", exit 2) naming the folder
// and what in it is not hfdem's; nothing is removed.
#include <string>
#include <vector>

namespace hfdem {

inline constexpr const char* kRunMarker = ".hfdem-run";

// True when `relative` (a path inside a run folder, '/'-separated, e.g.
// "vtk/particles_000003.vtu") is one of the names hfdem writes there.
bool run_folder_owns(const std::string& relative);

// The entries of `dir` (relative paths, sorted) that are not hfdem's:
// files hfdem does not write, links, and folders of its own names that are
// not folders. Only hfdem's own subfolders are descended into.
std::vector<std::string> foreign_entries(const std::string& dir);

class RunFolder {
 public:
  // A folder for a new run: creates `dir` (with vtk/ and the marker) and
  // locks it. When `dir` exists: without `force` an InputError; with it the
  // checks above, then the old folder is removed and made anew.
  static RunFolder create(const std::string& dir, bool force);
  // The folder a restart continues in: created (with the marker) when it
  // does not exist; locked either way (refused when a running hfdem holds
  // it). Nothing in it is removed.
  static RunFolder resume(const std::string& dir);

  RunFolder() = default;
  ~RunFolder();
  RunFolder(RunFolder&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  RunFolder& operator=(RunFolder&& o) noexcept;
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

 private:
  explicit RunFolder(int fd) : fd_(fd) {}
  int fd_ = -1;  // the marker, open and flock'ed
};

}  // namespace hfdem
