// Lattice-flow runs restart bit for bit (issue 11): a run that killed
// itself with SIGKILL right after the checkpoint of step N
// (HFDEM_TEST_KILL_AT_STEP, src/sim/runner.cpp; no timing luck) and was
// restarted from its newest checkpoint gives the bytes of an uninterrupted
// run: series.csv, every VTK file (the lattice's pores, pressures and
// cracks included) and .pvd collection, the checkpoints written after the
// restart point (they hold the whole state, the transient solver's, the
// wet set's and the pore bookkeeping's included, at full precision), and
// summary.json (its wall-clock entries aside).
//
// The cases crack while they run (bonds break, pores turn wet) and keep
// state across steps that a rebuild would lose: 2-D, a transient flow every
// second DEM step (the step counter between flow steps), a rate well with a
// pressure limit (the well's control state); 3-D, drained sides at a
// pressure of their own.
#include <gtest/gtest.h>

#include "../common/test_files.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/coupled_case.hpp"

namespace fs = std::filesystem;
using hfdem::test_util::slurp;

namespace {
const std::string kExe = std::string(HFDEM_BINARY_DIR) + "/hfdem";
const std::string kCases = HFDEM_RESTART_DIR;

fs::path scratch(const std::string& name) { return hfdem::test_util::scratch("test_restart_lattice_scratch", name); }

struct Result {
  int status = -1;  // exit status (128 + signal when the shell reports a killed child)
  bool killed = false;
  std::string output;
};

Result run(const std::string& args, const std::string& env = "") {
  const fs::path log = fs::path(HFDEM_BINARY_DIR) / "test_restart_lattice_scratch" / "last_output.txt";
  const std::string cmd = env + " '" + kExe + "' " + args + " > '" + log.string() + "' 2>&1";
  const int st = std::system(cmd.c_str());
  Result r;
  r.output = slurp(log);
  if (WIFEXITED(st)) r.status = WEXITSTATUS(st);
  r.killed = (WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) || r.status == 128 + SIGKILL;
  return r;
}

std::vector<std::string> files_under(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  std::erase_if(out, [](const std::string& f) { return f == "hfdem.log" || f == "summary.json"; });
  return out;
}

// Runs the case whole, then killed at `kill_at` and restarted; compares.
void kill_restart_and_compare(const std::string& name, std::int64_t kill_at) {
  const std::string case_file = kCases + "/" + name + ".yaml";
  const fs::path ref = scratch(name + "_ref"), cut = scratch(name + "_killed");
  Result r = run("run " + case_file + " --quiet --out " + ref.string());
  ASSERT_EQ(r.status, 0) << r.output;

  Result k = run("run " + case_file + " --quiet --out " + cut.string(),
                 "HFDEM_TEST_KILL_AT_STEP=" + std::to_string(kill_at));
  ASSERT_TRUE(k.killed) << "the run was not killed at step " << kill_at << " (exit " << k.status << "):\n"
                        << k.output;
  auto chk = hfdem::list_checkpoints(cut.string());
  ASSERT_FALSE(chk.empty()) << "the lattice run wrote no checkpoint";
  ASSERT_EQ(chk.back().first, kill_at) << "the newest checkpoint is not of the step the run was killed at";
  EXPECT_FALSE(fs::exists(cut / "summary.json"));
  const std::string killed_series = slurp(cut / "series.csv");
  EXPECT_LT(killed_series.size(), slurp(ref / "series.csv").size());
  // Bonds broken by the kill (columns step, time, kinetic energy, intact, tension, shear).
  const std::string last_row = killed_series.substr(killed_series.rfind('\n', killed_series.size() - 2) + 1);
  double row[6] = {};
  ASSERT_EQ(std::sscanf(last_row.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &row[0], &row[1], &row[2], &row[3], &row[4],
                        &row[5]),
            6)
      << last_row;
  ASSERT_EQ(static_cast<std::int64_t>(row[0]), kill_at) << last_row;
  const double broken_at_kill = row[4] + row[5];

  Result again = run("run " + case_file + " --restart " + chk.back().second);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("restarting from " + chk.back().second), std::string::npos) << again.output;

  const std::vector<std::string> fa = files_under(ref), fb = files_under(cut);
  EXPECT_EQ(fa, fb) << "the two runs wrote different files";
  int later_checkpoints = 0, lattice_vtk = 0;
  for (const auto& f : fa) {
    if (!fs::exists(cut / f)) continue;
    EXPECT_TRUE(slurp(ref / f) == slurp(cut / f)) << f << " differs between the uninterrupted and the restarted run";
    if (f.rfind("checkpoints/", 0) == 0 && f > "checkpoints/step_" + std::string(8 - std::to_string(kill_at).size(), '0') +
                                                   std::to_string(kill_at) + ".chk")
      ++later_checkpoints;
    lattice_vtk += f.rfind("vtk/lattice_", 0) == 0;
  }
  EXPECT_GE(later_checkpoints, 1) << "no checkpoint after the restart point to compare";
  EXPECT_GE(lattice_vtk, 4);
  EXPECT_TRUE(slurp(ref / "lattice.pvd") == slurp(cut / "lattice.pvd"));
  auto ja = nlohmann::json::parse(slurp(ref / "summary.json"));
  auto jb = nlohmann::json::parse(slurp(cut / "summary.json"));
  EXPECT_EQ(jb["restarted_from"], chk.back().second);
  for (auto* j : {&ja, &jb}) {
    j->erase("wall_seconds");
    j->erase("restarted_from");
    j->erase("phase_share");
  }
  EXPECT_EQ(ja.dump(), jb.dump());
  // The run did what the test relies on: bonds broke after the restart point.
  const double broken = ja["final"]["bonds_broken_tension"].get<double>() + ja["final"]["bonds_broken_shear"].get<double>();
  std::printf("%s: %.0f bonds broken at the kill (step %lld), %.0f at the end; %lld wet pores at the end\n",
              name.c_str(), broken_at_kill, static_cast<long long>(kill_at), broken,
              static_cast<long long>(ja["flow"]["wet_pores"].get<std::int64_t>()));
  EXPECT_GT(broken, broken_at_kill);
}
}  // namespace

TEST(RestartLattice, TwoDimensionalTransientKilledMidRunContinuesBitForBit) {
  kill_restart_and_compare("lattice_2d", 300);
}

TEST(RestartLattice, ThreeDimensionalDrainedKilledMidRunContinuesBitForBit) {
  kill_restart_and_compare("lattice_3d", 150);
}

// In process: a lattice run stepped 37 steps (mid-interval: the flow steps
// every second step), checkpointed and applied to a fresh build of the case
// re-encodes to the same bytes, and both then step identically (positions,
// pressures, wet set, the next checkpoint's bytes).
TEST(RestartLattice, CheckpointRoundTripInProcessIsBitForBit) {
  using namespace hfdem;
  const std::string case_file = kCases + "/lattice_2d.yaml";
  auto a = load_case(case_file);
  auto b = load_case(case_file);
  const CaseIdentity id = case_identity(case_file);
  RunProgress pa;
  pa.plan = plan_run(a->config, a->sim);
  pa.energy.start(a->sim);
  for (int s = 0; s < 37; ++s) a->sim.step();
  const RunWriter::State out{{0.0}, false, 0};
  const std::string bytes = encode_checkpoint(id, a->sim, nullptr, pa, out, nullptr, a->lattice.get());
  CheckpointState ck = decode_checkpoint(bytes, "memory");
  ASSERT_TRUE(ck.lattice);
  EXPECT_EQ(ck.lattice_state.steps_since, 1);
  check_checkpoint_fits(ck, b->config, b->sim, nullptr, b->lattice.get());
  RunProgress pb;
  pb.plan = plan_run(b->config, b->sim);
  apply_checkpoint(std::move(ck), b->sim, nullptr, pb, nullptr, b->lattice.get());
  EXPECT_TRUE(encode_checkpoint(id, b->sim, nullptr, pb, out, nullptr, b->lattice.get()) == bytes);
  for (int s = 0; s < 60; ++s) {
    a->sim.step();
    b->sim.step();
  }
  ASSERT_EQ(a->sim.particles.size(), b->sim.particles.size());
  for (std::size_t i = 0; i < a->sim.particles.size(); ++i)
    ASSERT_TRUE(a->sim.particles.x[i] == b->sim.particles.x[i]) << i;
  EXPECT_TRUE(a->lattice->pressure() == b->lattice->pressure());
  EXPECT_EQ(a->lattice->wet_pores(), b->lattice->wet_pores());
  EXPECT_TRUE(encode_checkpoint(id, a->sim, nullptr, pa, out, nullptr, a->lattice.get()) ==
              encode_checkpoint(id, b->sim, nullptr, pb, out, nullptr, b->lattice.get()));
  // A checkpoint without the lattice's state does not fit a lattice case,
  // nor one with it a case without a lattice flow.
  CheckpointState again = decode_checkpoint(bytes, "memory");
  try {
    check_checkpoint_fits(again, b->config, b->sim, nullptr, nullptr);
    ADD_FAILURE() << "a lattice checkpoint fitted a case without a lattice flow";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lattice-flow run in one and not the other"), std::string::npos) << e.what();
  }
  const std::string no_lattice = encode_checkpoint(id, a->sim, nullptr, pa, out, nullptr, nullptr);
  EXPECT_THROW(check_checkpoint_fits(decode_checkpoint(no_lattice, "memory"), b->config, b->sim, nullptr,
                                     b->lattice.get()),
               InputError);
}
