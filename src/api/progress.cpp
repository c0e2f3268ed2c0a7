#include "api/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace hfdem {

void Console::say(const std::string& line) {
  clear_bar();
  if (!quiet_) out_ << line << std::endl;
  if (log_) log_ << line << std::endl;
}

void Console::warn(const std::string& line) {
  clear_bar();  // stderr and stdout share the terminal
  err_ << line << std::endl;
  if (log_) log_ << line << std::endl;
}

void Console::draw_bar(const std::string& text) {
  // Pad over a longer previous bar so that no tail of it is left.
  std::string line = "\r" + text;
  if (text.size() < bar_width_) line.append(bar_width_ - text.size(), ' ');
  out_ << line << std::flush;
  bar_width_ = std::max<std::size_t>({text.size(), bar_width_, 1});
}

void Console::clear_bar() {
  if (bar_width_ == 0) return;
  out_ << '\r' << std::string(bar_width_, ' ') << '\r' << std::flush;
  bar_width_ = 0;
}

void Console::end_bar() {
  if (bar_width_ == 0) return;
  out_ << '\n' << std::flush;
  bar_width_ = 0;
}

ProgressWriter::ProgressWriter(RunWriter& w, Console& c) : ProgressWriter(w, c, isatty(STDOUT_FILENO) != 0) {}

ProgressWriter::ProgressWriter(RunWriter& w, Console& c, bool tty)
    : writer_(w), console_(c), tty_(tty), start_(std::chrono::steady_clock::now()), last_(start_) {}

void ProgressWriter::begin(const Simulation& s, const std::vector<SeriesColumn>& cols) {
  writer_.begin(s, cols);
  first_step_ = s.step_count;
  start_ = last_ = std::chrono::steady_clock::now();
}

void ProgressWriter::progress(const Simulation& s, double fraction) {
  if (console_.quiet()) return;
  auto now = std::chrono::steady_clock::now();
  double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.2 : 5.0) && fraction < 1) return;
  last_ = now;
  double el = std::chrono::duration<double>(now - start_).count();
  const double done_steps = static_cast<double>(s.step_count - first_step_);
  double rate = el > 0 ? done_steps / el : 0;
  // fraction = step / max_steps: the steps left, at this process's rate.
  const double left = fraction > 0 ? static_cast<double>(s.step_count) * (1 - fraction) / fraction : 0;
  double eta = rate > 0 ? left / rate : 0;
  char buf[256];
  if (tty_) {
    int w = 30, fill = static_cast<int>(fraction * w);
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.resize(static_cast<std::size_t>(w), '.');
    std::snprintf(buf, sizeof buf, "[%s] %5.1f%%  step %lld  t = %.4g  %.0f steps/s  ETA %.0f s", bar.c_str(),
                  100 * fraction, static_cast<long long>(s.step_count), s.time, rate, eta);
    console_.draw_bar(buf);
  } else {
    std::snprintf(buf, sizeof buf, "progress %5.1f%%  step %lld  t = %.4g  %.0f steps/s  ETA %.0f s", 100 * fraction,
                  static_cast<long long>(s.step_count), s.time, rate, eta);
    console_.say(buf);
  }
}

void ProgressWriter::done() { console_.end_bar(); }

}  // namespace hfdem
