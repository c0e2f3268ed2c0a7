#pragma once
// Runs a built simulation to its end (steps, end time, or the loading test's
// own stop) and reports to an observer: series rows at the output interval,
// snapshots, progress. The observer (io/) writes files; the runner does not.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/units.hpp"
#include "sim/config.hpp"
#include "sim/protocol.hpp"
#include "sim/setup.hpp"

namespace hfdem {

struct SeriesColumn {
  std::string name;
  Dimension unit;
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void begin(const Simulation&, const std::vector<SeriesColumn>&) {}
  virtual void sample(const Simulation&, const std::vector<double>& /*row*/) {}
  virtual void snapshot(const Simulation&) {}
  virtual void progress(const Simulation&, double /*fraction*/) {}
  // Columns that other physics (the coupling) adds to the series.
  virtual void extra_columns(std::vector<SeriesColumn>&) const {}
  virtual void extra_values(const Simulation&, std::vector<double>&) const {}
};

struct RunSummary {
  std::int64_t steps = 0;
  double time = 0;
  double wall_seconds = 0;
  std::string stop_reason;
  std::vector<SeriesColumn> columns;
  std::vector<double> final_row;
  std::vector<NamedValue> results;  // from the loading test, if any
  std::vector<StressStrainPoint> curve;
};

struct RunControl {
  std::int64_t max_steps = 0;   // steps to run
  std::int64_t interval = 1;    // series interval
  std::int64_t snapshot_every = 10;  // snapshot every this many samples
};

// Steps to run and the output interval for a case.
RunControl plan_run(const CaseConfig& c, const Simulation& sim);

RunSummary run_case(const CaseConfig& c, Simulation& sim, RunObserver& obs);

}  // namespace hfdem
