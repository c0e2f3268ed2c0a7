#pragma once
// The commands that the command line (app/main.cpp) and the Python module
// (python/) both run: one implementation, so that a run from Python is the
// command line's run. Each throws InputError / PhysicsError as the loaders do;
// the faces turn them into an exit status or a Python exception.
#include <string>

#include "io/coupled_case.hpp"

namespace hfdem {

// Threads of the parallel loops (OpenMP); n <= 0 keeps the default.
void set_threads(int n);

// "N particles, M bonds (...), network of ..." for the log and `check`.
std::string describe(const BuiltCase& b);

// `hfdem check CASE`: loads and builds the case (every input check) and
// returns the one-line report ("CASE: ok. ..."); warnings go to stderr.
std::string check_report(const std::string& path);
// Prints check_report to stdout; returns 0.
int check_command(const std::string& path);

// `hfdem run CASE [--out DIR] [--force] [--quiet] [--restart CHECKPOINT]`:
// the whole run, its outputs, checkpoints and messages. Returns the exit
// status (0, 3 unphysical, 128 + signal when stopped by SIGINT / SIGTERM:
// SIGINT and SIGTERM are caught while it runs, the previous handlers
// restored after). Throws InputError for bad input (nothing written).
int run_command(const std::string& path, std::string out, bool force, bool quiet, const std::string& restart);

// The signal that stopped the last run_command (0: none).
int last_stop_signal();

}  // namespace hfdem
