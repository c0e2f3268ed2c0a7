#pragma once
// The standalone network-flow run (`hfdem flow CASE.yaml --out DIR`): the
// face-independent part of the command, called by the command line (app/)
// and the Python module (python/). The case sections it reads: io/flow_case.hpp.
#include <functional>
#include <iosfwd>
#include <string>

#include "io/flow_case.hpp"

namespace hfdem {

// `hfdem flow CASE --out DIR [--force]`: parse, build, solve, write
// nodes.csv, segments.csv, network.vtp and flow_summary.json into out_dir,
// print a mass-balance report. A case with a `transient:` section runs the
// transient solve to its end time instead and also writes well_history.csv.
// Returns 0, or 1 when the solver did not converge. Throws InputError for bad
// input. `make_out_dir` is called once every input check has passed, before
// anything is written: it makes out_dir (the app: io/run_folder.hpp, which
// refuses an existing folder unless --force may replace it).
int run_flow_command(const std::string& case_path, const std::string& out_dir,
                     const std::function<void()>& make_out_dir);
// The same, making out_dir with create_directories; an existing out_dir is
// an InputError unless `force` (then written into, nothing removed).
int run_flow_command(const std::string& case_path, const std::string& out_dir, bool force);

// The transient run of a parsed case (config.transient set) into out_dir
// (which must exist); prints a report to `os`. Returns 0, or 1 when a step did
// not converge (the run stops there; what it has is written).
int run_transient_flow(const FlowCaseConfig& config, FlowProblem& problem, const std::string& out_dir,
                       std::ostream& os);

}  // namespace hfdem
