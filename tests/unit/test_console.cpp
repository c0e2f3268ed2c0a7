// Console output of a run (api/progress.hpp): a message written while the
// progress bar is drawn starts a line of its own instead of running into
// the bar.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "api/progress.hpp"

using namespace hfdem;

namespace {

// What a terminal shows for `text`: '\r' returns to column 0 (later
// characters overwrite), '\n' starts a new line; trailing blanks dropped.
std::vector<std::string> screen(const std::string& text) {
  std::vector<std::string> lines(1);
  std::size_t col = 0;
  for (char c : text) {
    if (c == '\r') {
      col = 0;
    } else if (c == '\n') {
      lines.emplace_back();
      col = 0;
    } else {
      std::string& l = lines.back();
      if (col >= l.size()) l.resize(col + 1, ' ');
      l[col++] = c;
    }
  }
  for (auto& l : lines) l.erase(l.find_last_not_of(' ') + 1);
  if (lines.back().empty()) lines.pop_back();
  return lines;
}

}  // namespace

TEST(Console, MessagesDoNotRunIntoTheProgressBar) {
  // stdout and stderr into one stream, as on a terminal.
  std::ostringstream term;
  Console con(false, term, term);
  con.draw_bar("[#########.....................]  30.0%  step 6  t = 1.007  214 steps/s  ETA 1 s");
  con.say("checkpoint: step 6 -> run/checkpoints/step_00000006.chk");
  con.draw_bar("[############..................]  40.0%  step 8");  // shorter than the first bar
  con.draw_bar("[##################............]  60.0%  step 12  t = 2.01  214 steps/s  ETA 1 s");
  con.warn("warning: something");
  con.draw_bar("[##############################] 100.0%  step 20");
  con.end_bar();
  con.say("stopped at step 20");
  const std::vector<std::string> want = {
      "checkpoint: step 6 -> run/checkpoints/step_00000006.chk",
      "warning: something",
      "[##############################] 100.0%  step 20",
      "stopped at step 20",
  };
  EXPECT_EQ(screen(term.str()), want) << term.str();
}

TEST(Console, BarRedrawLeavesNoTailOfALongerOne) {
  std::ostringstream term;
  Console con(false, term, term);
  con.draw_bar("[###] 10%  step 100000  ETA 1000 s");
  con.draw_bar("[###] 11%  step 9");
  con.end_bar();
  EXPECT_EQ(screen(term.str()), std::vector<std::string>{"[###] 11%  step 9"});
}

TEST(Console, QuietKeepsWarnings) {
  std::ostringstream out, err;
  Console con(true, out, err);
  con.say("checkpoint");
  con.warn("warning: w");
  EXPECT_EQ(out.str(), "");
  EXPECT_EQ(err.str(), "warning: w\n");
}
