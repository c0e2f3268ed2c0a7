#include "api/session.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace hfdem {

// The observer of a Session's loop: keeps the series in memory and passes
// everything on to the run folder's writer when the session has outputs.
// The series columns of the coupling come from the writer (RunWriter::
// extra_columns), as on the command line.
class Session::Recorder : public RunObserver {
 public:
  Recorder(RunWriter& w, bool outputs) : writer_(w), outputs_(outputs) {}
  void begin(const Simulation& s, const std::vector<SeriesColumn>& cols) override {
    columns = cols;
    if (outputs_) writer_.begin(s, cols);
  }
  void sample(const Simulation& s, const std::vector<double>& row) override {
    rows.push_back(row);
    if (outputs_) writer_.sample(s, row);
  }
  void snapshot(const Simulation& s) override {
    if (outputs_) writer_.snapshot(s);
  }
  void extra_columns(std::vector<SeriesColumn>& c) const override { writer_.extra_columns(c); }
  void extra_values(const Simulation& s, std::vector<double>& r) const override { writer_.extra_values(s, r); }

  std::vector<SeriesColumn> columns;
  std::vector<std::vector<double>> rows;

 private:
  RunWriter& writer_;
  bool outputs_;
};

// A restart without outputs: applies the checkpoint once, saves nothing.
class Session::Restorer : public RunCheckpointer {
 public:
  Restorer(CheckpointState ck, HydroCoupling* coupling) : ck_(std::move(ck)), coupling_(coupling) {}
  bool restore(Simulation& sim, LoadingTest* test, RunProgress& progress) override {
    apply_checkpoint(std::move(ck_), sim, test, progress, coupling_);
    return true;
  }
  void save(const Simulation&, const LoadingTest*, const RunProgress&) override {}

 private:
  CheckpointState ck_;
  HydroCoupling* coupling_;
};

std::unique_ptr<Session> Session::from_file(const std::string& path) {
  std::unique_ptr<Session> s(new Session);
  s->built_ = load_case(path);
  s->case_name_ = path;
  s->id_ = case_identity(path);
  return s;
}

std::unique_ptr<Session> Session::from_text(const std::string& yaml, const std::string& name) {
  std::unique_ptr<Session> s(new Session);
  s->built_ = load_case_text(yaml, name);
  s->case_name_ = name;
  s->id_ = case_identity_of_text(yaml, "");
  return s;
}

Session::~Session() {
  loop_.reset();
  recorder_.reset();
  checkpoints_.reset();
  writer_.reset();
  if (!scratch_.empty()) {
    std::error_code ec;
    fs::remove_all(scratch_, ec);
  }
}

void Session::open_outputs(const std::string& dir, bool force) {
  if (loop_ || writer_) throw std::logic_error("the outputs are chosen before the first step");
  folder_ = RunFolder::create(dir, force);
  writer_ = std::make_unique<RunWriter>(dir, built_->config, built_->coupling.get(), built_->lattice.get());
  checkpoints_ = std::make_unique<Checkpointer>(dir, built_->config.checkpoint.keep, id_, *writer_,
                                                built_->coupling.get());
  outputs_ = true;
}

void Session::restart_from(const std::string& checkpoint, const std::string& dir) {
  if (loop_ || writer_) throw std::logic_error("a restart is chosen before the first step");
  if (built_->lattice)
    throw InputError("lattice_flow", SourceMark{case_name_, 0, 0},
                     "a lattice-flow run cannot be restarted yet (its checkpoints do not hold the pore pressures)");
  CheckpointState ck = read_checkpoint(checkpoint, id_);
  check_checkpoint_fits(ck, built_->config, built_->sim, built_->coupling.get());
  if (dir.empty()) {
    restorer_ = std::make_unique<Restorer>(std::move(ck), built_->coupling.get());
    return;
  }
  const std::string previous_dir = checkpoint_run_dir(checkpoint);
  folder_ = RunFolder::resume(dir);
  writer_ = std::make_unique<RunWriter>(dir, built_->config, built_->coupling.get(), built_->lattice.get());
  writer_->resume(ck.output, ck.step, previous_dir);
  writer_->set_restarted_from(checkpoint);
  checkpoints_ = std::make_unique<Checkpointer>(dir, built_->config.checkpoint.keep, id_, *writer_,
                                                built_->coupling.get());
  checkpoints_->resume(std::move(ck));
  outputs_ = true;
}

RunLoop& Session::loop() {
  if (loop_) return *loop_;
  if (!writer_) {
    // A writer that only names the series columns; it writes nothing but
    // the (empty) maps/ folder of a coupled run, into a private folder.
    std::string tmpl = (fs::temp_directory_path() / "hfdem-session-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot make a temporary folder in " + tmpl);
    scratch_ = tmpl;
    writer_ = std::make_unique<RunWriter>(scratch_, built_->config, built_->coupling.get(), built_->lattice.get());
  }
  recorder_ = std::make_unique<Recorder>(*writer_, outputs_);
  RunOptions opt;
  if (outputs_) opt.checkpoints = built_->lattice ? nullptr : checkpoints_.get();
  else if (restorer_) opt.checkpoints = restorer_.get();
  loop_ = std::make_unique<RunLoop>(built_->config, built_->sim, *recorder_, opt);
  return *loop_;
}

std::int64_t Session::step(std::int64_t n, const volatile std::sig_atomic_t* stop) {
  RunLoop& l = loop();
  std::int64_t k = 0;
  for (; k < n; ++k) {
    if (stop && *stop) break;
    if (!l.step(true)) break;
  }
  return k;
}

std::int64_t Session::run(double until, std::int64_t max_steps, const volatile std::sig_atomic_t* stop) {
  RunLoop& l = loop();
  std::int64_t k = 0;
  while (max_steps <= 0 || k < max_steps) {
    if (stop && *stop) break;
    if (std::isfinite(until) && built_->sim.time >= until) break;
    if (!l.step(false)) break;
    ++k;
  }
  return k;
}

bool Session::ended() { return loop().ended(); }

std::int64_t Session::planned_steps() { return loop().progress().plan.max_steps; }
std::string Session::stop_reason() { return loop().summary().stop_reason; }
const std::vector<SeriesColumn>& Session::columns() { return (loop(), recorder_->columns); }
const std::vector<std::vector<double>>& Session::rows() { return (loop(), recorder_->rows); }
std::string Session::unit_label(const SeriesColumn& c) const { return hfdem::unit_label(c.unit, built_->config.units); }

void Session::write_outputs(const std::string& dir, bool force) {
  RunLoop& l = loop();
  Simulation& sim = built_->sim;
  if (outputs_ && fs::weakly_canonical(dir) == fs::weakly_canonical(writer_->dir())) {
    // As `hfdem run` ends: the final snapshot (once the run's end is
    // reached) and summary.json.
    RunSummary s;
    if (l.finished()) {
      s = l.summary();
    } else if (l.ended()) {
      s = l.finish();
    } else {
      recorder_->snapshot(sim);
      l.row();
      s = l.summary();
    }
    writer_->finish(sim, s, built_->setup);
    if (l.finished()) folder_ = RunFolder();  // the run's outputs are complete: another hfdem may take the folder
    return;
  }
  RunFolder folder = RunFolder::create(dir, force);
  RunWriter w(dir, built_->config, built_->coupling.get(), built_->lattice.get());
  w.begin(sim, recorder_->columns);
  for (const auto& r : recorder_->rows) w.sample(sim, r);
  w.snapshot(sim);
  l.row();
  w.finish(sim, l.summary(), built_->setup);
}

void Session::checkpoint(const std::string& path) {
  if (built_->lattice)
    throw InputError("lattice_flow", SourceMark{case_name_, 0, 0},
                     "a lattice-flow run writes no checkpoints yet (they do not hold the pore pressures)");
  RunLoop& l = loop();
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  write_file_durable(path, encode_checkpoint(id_, built_->sim, l.test(), l.progress(), writer_->state(),
                                             built_->coupling.get()));
}

}  // namespace hfdem
