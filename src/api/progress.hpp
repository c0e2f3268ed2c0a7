#pragma once
// Progress on the terminal (a bar with step rate, simulated time and ETA) or,
// when stdout is not a terminal, a plain line every few seconds. Everything
// printed also goes to the run's log file.
#include <chrono>
#include <fstream>
#include <string>

#include "io/run_output.hpp"

namespace hfdem {

class Console {
 public:
  Console(bool quiet) : quiet_(quiet) {}
  // append: a restarted run adds to the log of the run it continues.
  void open_log(const std::string& path, bool append = false) {
    log_.open(path, append ? std::ios::app : std::ios::trunc);
  }
  void say(const std::string& line);   // stdout + log
  void warn(const std::string& line);  // stderr + log
  bool quiet() const { return quiet_; }

 private:
  bool quiet_;
  std::ofstream log_;
};

class ProgressWriter : public RunObserver {
 public:
  ProgressWriter(RunWriter& w, Console& c);
  void begin(const Simulation& s, const std::vector<SeriesColumn>& cols) override;
  void sample(const Simulation& s, const std::vector<double>& row) override { writer_.sample(s, row); }
  void snapshot(const Simulation& s) override { writer_.snapshot(s); }
  void progress(const Simulation& s, double fraction) override;
  void extra_columns(std::vector<SeriesColumn>& c) const override { writer_.extra_columns(c); }
  void extra_values(const Simulation& s, std::vector<double>& r) const override { writer_.extra_values(s, r); }
  void done();

 private:
  RunWriter& writer_;
  Console& console_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drew_ = false;
  std::int64_t first_step_ = 0;  // a restarted run's rate counts its own steps
};

}  // namespace hfdem
