#pragma once
// A case loaded and built, and its run loop, driven a step at a time: what
// the Python module's `Simulation` is (python/, docs/python.md). The loop is
// the command line's (sim/runner RunLoop), so a run stepped here samples,
// snapshots and checks at the same steps as `hfdem run`; with an output
// folder it writes what `hfdem run` writes (series.csv, VTK, checkpoints,
// summary.json), byte for byte.
#include <csignal>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/coupled_case.hpp"
#include "io/run_folder.hpp"
#include "io/run_output.hpp"
#include "sim/runner.hpp"

namespace hfdem {

class Session {
 public:
  // A case file, or YAML text (`name` stands for the file in messages and
  // marks; relative paths in it start at the current folder). Throws
  // InputError for anything wrong, as `hfdem run` does, before anything is written.
  static std::unique_ptr<Session> from_file(const std::string& path);
  static std::unique_ptr<Session> from_text(const std::string& yaml, const std::string& name = "<dict>");
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Writes the run's outputs into `dir` as `hfdem run --out DIR [--force]`
  // does (io/run_folder.hpp: made, marked and locked). Before the first step only.
  void open_outputs(const std::string& dir, bool force);
  // Continue from a checkpoint of this case (before the first step): into
  // `dir` when given (else the checkpoint's run folder when open_outputs was
  // not called: no outputs). Throws InputError for a checkpoint of another case.
  void restart_from(const std::string& checkpoint, const std::string& dir);

  BuiltCase& built() { return *built_; }
  Simulation& sim() { return built_->sim; }
  const CaseConfig& config() const { return built_->config; }

  // n steps of the run loop; past the plan's end too. Stops early (returns
  // the steps taken) when *stop is set. Throws PhysicsError as `hfdem run`.
  std::int64_t step(std::int64_t n, const volatile std::sig_atomic_t* stop = nullptr);
  // Steps until the plan's end (or the test's stop), or until time >= until
  // (when until is finite), or max_steps (> 0), or *stop. Returns the steps taken.
  std::int64_t run(double until, std::int64_t max_steps, const volatile std::sig_atomic_t* stop = nullptr);
  // The run loop has ended (plan done or the loading test stopped it).
  bool ended();
  std::int64_t planned_steps();
  std::string stop_reason();

  // The series so far (the rows of series.csv, as numbers).
  const std::vector<SeriesColumn>& columns();
  const std::vector<std::vector<double>>& rows();
  std::string unit_label(const SeriesColumn& c) const;

  // Writes the outputs of the run so far into dir: with open_outputs(dir)
  // the final snapshot and summary.json of `hfdem run`; else a new run folder
  // (replaced when force and it is hfdem's) with series.csv (every row so
  // far), case.resolved.yaml, one snapshot of the current state and summary.json.
  // The run folder of open_outputs stays locked (io/run_folder.hpp) while the
  // session lives, until write_outputs there once the run has ended.
  void write_outputs(const std::string& dir, bool force);
  // A checkpoint of the current state (the format of `hfdem run`'s, readable
  // by `hfdem run CASE --restart FILE`). Not for lattice-flow runs.
  void checkpoint(const std::string& path);

 private:
  Session() = default;
  RunLoop& loop();
  RunSummary summary_now();
  class Recorder;

  std::unique_ptr<BuiltCase> built_;
  std::string case_name_;           // file, or the name of YAML text
  CaseIdentity id_;
  std::string scratch_;             // a private folder for a writer without outputs
  RunFolder folder_;
  std::unique_ptr<RunWriter> writer_;
  std::unique_ptr<Checkpointer> checkpoints_;
  std::unique_ptr<Recorder> recorder_;
  std::unique_ptr<RunLoop> loop_;
  std::optional<CheckpointState> pending_;  // restart without outputs
  class Restorer;
  std::unique_ptr<Restorer> restorer_;
  bool outputs_ = false;
};

}  // namespace hfdem
