#pragma once
// Progress on the terminal (a bar with step rate, simulated time and ETA) or,
// when stdout is not a terminal, a plain line every few seconds. Everything
// printed also goes to the run's log file. The bar is one line redrawn in
// place ("\r"); a message written while it is drawn (a checkpoint, a
// warning) first clears the bar's line, so that it starts a line of its own,
// and the bar is redrawn below it at the next update.
#include <chrono>
#include <fstream>
#include <iostream>
#include <ostream>
#include <string>

#include "io/run_output.hpp"

namespace hfdem {

class Console {
 public:
  explicit Console(bool quiet, std::ostream& out = std::cout, std::ostream& err = std::cerr)
      : quiet_(quiet), out_(out), err_(err) {}
  // append: a restarted run adds to the log of the run it continues.
  void open_log(const std::string& path, bool append = false) {
    log_.open(path, append ? std::ios::app : std::ios::trunc);
  }
  void say(const std::string& line);   // stdout + log
  void warn(const std::string& line);  // stderr + log
  bool quiet() const { return quiet_; }
  // Draws the bar line (stdout only, not logged), over the previous one.
  void draw_bar(const std::string& text);
  // Ends the bar's line (it stays on screen), if one is drawn.
  void end_bar();

 private:
  void clear_bar();
  bool quiet_;
  std::ostream& out_;
  std::ostream& err_;
  std::ofstream log_;
  std::size_t bar_width_ = 0;  // characters of the bar drawn now; 0: none
};

class ProgressWriter : public RunObserver {
 public:
  // tty: draw a bar (else a plain line every 5 s); default: whether stdout is a terminal.
  ProgressWriter(RunWriter& w, Console& c);
  ProgressWriter(RunWriter& w, Console& c, bool tty);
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
  std::int64_t first_step_ = 0;  // a restarted run's rate counts its own steps
};

}  // namespace hfdem
