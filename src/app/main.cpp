// hfdem: the command line. Exit status: 0 ok, 2 bad input, 3 the run became
// unphysical (the last good output and checkpoints are kept), 130 / 143 a
// run stopped by SIGINT / SIGTERM (after writing a checkpoint), 1 anything else.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "app/progress.hpp"
#include "bench/bench_dem.hpp"
#include "flow/bench_flow.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/coupled_case.hpp"
#include "io/flow_case.hpp"
#include "io/pack_command.hpp"
#include "io/run_folder.hpp"
#include "io/run_output.hpp"
#include "sim/setup.hpp"

using namespace hfdem;

namespace {

void set_threads(int n) {
#ifdef _OPENMP
  if (n > 0) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

std::string describe(const BuiltCase& b) {
  std::string s = std::to_string(b.sim.particles.size()) + " particles, " + std::to_string(b.sim.bonds.size()) +
                  " bonds";
  if (b.coupling)
    s += " (" + std::to_string(b.setup.bonds_cut) + " cut by " + std::to_string(b.flow.fractures.size()) +
         " fractures), network of " + std::to_string(b.coupling->network().nodes.size()) + " nodes and " +
         std::to_string(b.coupling->network().segments.size()) + " segments";
  if (b.lattice)
    s += ", pore lattice of " + std::to_string(b.lattice->lattice().pores.size()) + " pores and " +
         std::to_string(b.lattice->network().segments.size()) + " pipes";
  return s;
}

int cmd_check(const std::string& path) {
  auto b = load_case(path);
  for (const auto& w : b->setup.warnings) std::cerr << "warning: " << w << "\n";
  RunControl rc = plan_run(b->config, b->sim);
  std::cout << path << ": ok. " << describe(*b) << ", dt = " << b->setup.dt << " (critical estimate "
            << b->setup.dt_crit << "), up to " << rc.max_steps << " steps";
  if (b->lattice)
    std::cout << ", no checkpoints (lattice flow)";
  else if (const std::int64_t every = checkpoint_interval(b->config, rc); every > 0)
    std::cout << ", a checkpoint every " << every << " steps";
  std::cout << std::endl;
  return 0;
}

// SIGINT / SIGTERM during a run: the run loop polls this flag before each
// step, saves a checkpoint and stops. One-shot (SA_RESETHAND): a second
// signal terminates at once. SA_RESTART: a write the signal lands in goes on.
volatile std::sig_atomic_t g_stop_signal = 0;
void on_stop_signal(int sig) { g_stop_signal = sig; }

class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND | SA_RESTART;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

int cmd_run(const std::string& path, std::string out, bool force, bool quiet, const std::string& restart) {
  // Everything that can be wrong with the input (the checkpoint included)
  // is found before anything is written.
  auto built = load_case(path);
  const CaseConfig& c = built->config;
  Simulation& sim = built->sim;
  const SetupReport& rep = built->setup;
  HydroCoupling* coupling = built->coupling.get();
  CaseIdentity id = case_identity(path);
  std::optional<CheckpointState> ck;
  std::string previous_dir;
  if (!restart.empty() && built->lattice)
    throw InputError("lattice_flow", SourceMark{path, 0, 0},
                     "a lattice-flow run cannot be restarted yet (its checkpoints do not hold the pore pressures)");
  // The run folder stays locked (io/run_folder.hpp) until this returns or
  // the process dies.
  RunFolder folder;
  if (!restart.empty()) {
    ck = read_checkpoint(restart, id);
    check_checkpoint_fits(*ck, c, sim, coupling);
    previous_dir = checkpoint_run_dir(restart);
    if (out.empty()) out = previous_dir;
    folder = RunFolder::resume(out);
  } else {
    if (out.empty()) out = "runs/" + std::filesystem::path(path).stem().string();
    folder = RunFolder::create(out, force);
  }
  Console con(quiet);
  con.open_log(out + "/hfdem.log", ck.has_value());
  for (const auto& w : rep.warnings) con.warn("warning: " + w);
  con.say("hfdem " HFDEM_VERSION ": case '" + c.name + "' (" + path + "), " + describe(*built) +
          ", dt = " + std::to_string(rep.dt) + " (" + c.units + " units)");
  RunWriter writer(out, c, coupling, built->lattice.get());
  if (ck) {
    if (ck->hfdem_version != HFDEM_VERSION)
      con.warn("warning: the checkpoint was written by hfdem " + ck->hfdem_version + ", this is " HFDEM_VERSION
               ": the continuation may differ from an uninterrupted run");
    con.say("restarting from " + restart + " at step " + std::to_string(ck->step) + ", t = " +
            std::to_string(ck->time));
    writer.resume(ck->output, ck->step, previous_dir);
    writer.set_restarted_from(restart);
  }
  Checkpointer checkpoints(out, c.checkpoint.keep, id, writer, coupling, [&con](const std::string& l) { con.say(l); });
  if (ck) checkpoints.resume(std::move(*ck));
  ProgressWriter pw(writer, con);
  RunOptions opt;
  // Lattice-flow runs write no checkpoints yet (the pore state is not in them).
  opt.checkpoints = built->lattice ? nullptr : &checkpoints;
  opt.stop = &g_stop_signal;
  if (const char* k = std::getenv("HFDEM_TEST_KILL_AT_STEP")) opt.kill_at_step = std::atoll(k);
  RunSummary s;
  {
    StopSignals signals;
    try {
      s = run_case(c, sim, pw, opt);
    } catch (const PhysicsError& e) {
      pw.done();
      con.warn(std::string("error: ") + e.what());
      if (checkpoints.latest().empty())
        con.warn("no checkpoint was written yet; the outputs up to the last good step are in " + out + "/");
      else
        con.warn("the last good checkpoint is " + checkpoints.latest() + "; the outputs up to the last good step are in " +
                 out + "/");
      return 3;
    }
  }
  pw.done();
  writer.finish(sim, s, rep);
  if (s.interrupted) {
    const int sig = static_cast<int>(g_stop_signal);
    con.warn(std::string("interrupted by ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") + " at step " +
             std::to_string(s.steps) + ", t = " + std::to_string(s.time) + "; checkpoint " + checkpoints.latest());
    con.warn("continue with: hfdem run " + path + " --restart " + checkpoints.latest());
    return 128 + sig;
  }
  con.say("stopped at step " + std::to_string(s.steps) + ", t = " + std::to_string(s.time) + ": " + s.stop_reason);
  for (const auto& r : s.results)
    con.say("  " + r.name + " = " + std::to_string(r.value) + " [" +
            (r.unit == "stress" ? unit_label(dim::stress, c.units) : r.unit) + "]");
  con.say("results are in " + out + "/ (series.csv, summary.json, particles.pvd, bonds.pvd)");
  return 0;
}

int cmd_plot(const std::string& dir) {
  std::string script = std::string(HFDEM_SOURCE_DIR) + "/scripts/plot.py";
  std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "'";
  int rc = std::system(cmd.c_str());
  return rc == 0 ? 0 : 1;
}

// `hfdem pack CASE.yaml [--out DIR] [--force]` (io/pack_command).
struct PackCommand {
  std::string case_path, out_dir;
  bool force = false;
  CLI::App* sub = nullptr;
  void add(CLI::App& app) {
    sub = app.add_subcommand("pack", "genesis: a dense random bonded assembly of the case's particles (packing: genesis)");
    sub->add_option("case", case_path, "case file (YAML)")->required();
    sub->add_option("--out", out_dir, "output folder (default: runs/<case name>_pack)");
    sub->add_flag("--force", force, "replace an existing folder of hfdem's");
  }
  int run() {
    if (out_dir.empty()) out_dir = "runs/" + std::filesystem::path(case_path).stem().string() + "_pack";
    return run_pack_command(case_path, out_dir, force);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hfdem: bonded-particle DEM and fracture-network flow for hydraulic stimulation"};
  app.set_version_flag("--version", std::string("hfdem ") + HFDEM_VERSION);
  app.require_subcommand(1);
  int threads = 0;
  bool quiet = false, force = false;
  std::string case_path, out_dir, plot_dir;
  app.add_option("--threads", threads, "threads for the parallel loops (default: all cores)")->check(CLI::NonNegativeNumber);

  auto* run = app.add_subcommand("run", "run a case and write its results under --out");
  run->add_option("case", case_path, "case file (YAML)")->required();
  run->add_option("--out", out_dir, "output folder (default: runs/<case name>)");
  run->add_flag("--force", force, "replace an existing run folder of hfdem's (nothing else; see README)");
  run->add_flag("--quiet", quiet, "print only warnings and errors");
  run->add_option("--threads", threads, "threads for the parallel loops")->check(CLI::NonNegativeNumber);
  std::string restart;
  run->add_option("--restart", restart,
                  "continue a run from a checkpoint (CHECKPOINT.chk of the same case file); outputs continue in "
                  "--out, by default the run folder the checkpoint is in");

  auto* check = app.add_subcommand("check", "validate a case (keys, units, time-step stability) without running it");
  check->add_option("case", case_path, "case file (YAML)")->required();

  auto* flow = app.add_subcommand("flow", "steady or transient flow in a fracture network alone (no particles)");
  flow->add_option("case", case_path, "case file (YAML)")->required();
  flow->add_option("--out", out_dir, "output folder (default: runs/<case name>)");
  flow->add_flag("--force", force, "replace an existing run folder of hfdem's (nothing else; see README)");

  auto* plot = app.add_subcommand("plot", "render the figures of a run folder as PNG");
  plot->add_option("dir", plot_dir, "run output folder")->required();

  int nx = 100, ny = 100, nz = 1;
  std::int64_t steps = 1000;
  auto* bench = app.add_subcommand("bench", "benchmark: bonded hexagonal monolayer (or 3-D block with --nz)");
  bench->add_option("--nx", nx)->check(CLI::PositiveNumber);
  bench->add_option("--ny", ny)->check(CLI::PositiveNumber);
  bench->add_option("--nz", nz)->check(CLI::PositiveNumber);
  bench->add_option("--steps", steps)->check(CLI::PositiveNumber);
  bench->add_option("--threads", threads)->check(CLI::NonNegativeNumber);

  int flow_nodes = 0, repeats = 3;
  bool stochastic = false;
  auto* bench_flow = app.add_subcommand("bench-flow", "benchmark of the flow network: assembly and solve time against size");
  bench_flow->add_option("--nodes", flow_nodes, "largest node count; also runs /10 and /100 (default 1e6)")->check(CLI::NonNegativeNumber);
  bench_flow->add_flag("--stochastic", stochastic, "a stochastic network instead of a regular grid");
  bench_flow->add_option("--repeats", repeats, "warm solves per size")->check(CLI::PositiveNumber);

  PackCommand pack;
  pack.add(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  set_threads(threads);
  try {
    if (*run) {
      return cmd_run(case_path, out_dir, force, quiet, restart);
    }
    if (*check) return cmd_check(case_path);
    if (*pack.sub) return pack.run();
    if (*flow) {
      if (out_dir.empty()) out_dir = "runs/" + std::filesystem::path(case_path).stem().string();
      RunFolder folder;  // made after the case's checks, locked while the flow runs
      return run_flow_command(case_path, out_dir, [&] { folder = RunFolder::create(out_dir, force); });
    }
    if (*plot) return cmd_plot(plot_dir);
    if (*bench) return bench_dem_main(nx, ny, nz, threads > 0 ? threads : 1, steps);
    if (*bench_flow) {
      // Sizes nodes/100, nodes/10 and nodes (default 1e4 .. 1e6).
      return bench_flow_main(flow_nodes > 0 ? flow_nodes : 1000000, stochastic, repeats);
    }
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const PhysicsError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
