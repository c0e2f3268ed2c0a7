// The command line end to end: exit codes, error messages, nothing written
// on bad input, outputs readable by VTK, determinism.
#include <gtest/gtest.h>

#include "cli_run.hpp"
#include "core/parallel.hpp"
#include "io/coupled_case.hpp"

#include <sys/wait.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

using hfdem::cli_test::kDir;
using hfdem::cli_test::Result;
using hfdem::cli_test::run;
using hfdem::cli_test::scratch;
using hfdem::test_util::slurp;

namespace {

// The fixtures of tests/cli/malformed, sorted.
std::vector<fs::path> malformed_fixtures() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kDir + "/malformed"))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// The lines of a fixture's .expect (blank lines dropped): every one must
// occur in the error output.
std::vector<std::string> expect_lines(const fs::path& fixture) {
  std::istringstream in(slurp(fixture.string() + ".expect"));
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) {
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ')) l.pop_back();
    if (!l.empty()) out.push_back(l);
  }
  return out;
}

// `text` with every occurrence of `path` removed: a message starts with the
// case file's path, and the fixture's name must not be what matches.
std::string without(std::string text, const std::string& path) {
  for (std::size_t at; (at = text.find(path)) != std::string::npos;) text.erase(at, path.size());
  return text;
}
}  // namespace

// Each fixture: exit 2, "error: ", nothing written, and every line of its
// .expect in the message once the fixture's path is taken out of it (the
// ":line:column:" after the path stays, so the .expect pins the line too).
TEST(Cli, MalformedCorpusExitsTwoWithMessageAndWritesNothing) {
  int n = 0;
  for (const auto& f : malformed_fixtures()) {
    const std::vector<std::string> expect = expect_lines(f);
    fs::path out = scratch("malformed_" + f.stem().string());
    Result r = run("run " + f.string() + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << f << "\n" << r.output;
    const std::string message = without(r.output, f.string());
    EXPECT_FALSE(expect.empty()) << f << ": empty .expect";
    for (const auto& line : expect)
      EXPECT_NE(message.find(line), std::string::npos) << f << ": expected '" << line << "' in (path removed):\n"
                                                        << message;
    EXPECT_NE(r.output.find("error: "), std::string::npos) << f;
    EXPECT_FALSE(fs::exists(out)) << f << ": wrote output on bad input";
    Result c = run("check " + f.string());
    EXPECT_EQ(c.status, 2) << f;
    for (const auto& line : expect)
      EXPECT_NE(without(c.output, f.string()).find(line), std::string::npos) << f << " (check): " << line;
    ++n;
  }
  EXPECT_GE(n, 60);
}

// The .expect files themselves: a check that the fixture's own name or
// path could satisfy proves nothing (before issue 11, "nx_zero" expected
// "nx" and "empty" expected "empty"). Every line must be absent from the
// fixture's path, absolute or relative (to the source tree, to the test's
// folder, the bare file name); the first line gives the ":line:column:" of
// the error and, except for files that are no YAML mapping at all, the
// key path in quotes as the message prints it.
TEST(Cli, MalformedExpectationsCannotComeFromTheFixturePath) {
  const std::set<std::string> not_a_key = {"binary_garbage", "broken_yaml_bracket", "broken_yaml_indent", "empty",
                                           "only_comment",   "top_level_list",      "key_is_list",        "key_is_null"};
  const std::regex mark(R"(^:[0-9]+:[0-9]+: )");
  const std::regex quoted_key(R"(^:[0-9]+:[0-9]+: ('[A-Za-z_][A-Za-z0-9_.\[\]]*': |missing required key '))");
  int n = 0;
  for (const auto& f : malformed_fixtures()) {
    const std::vector<std::string> expect = expect_lines(f);
    ASSERT_FALSE(expect.empty()) << f;
    std::error_code ec;
    const std::vector<std::string> paths = {f.string(), fs::relative(f, kDir + "/../..", ec).string(),
                                            fs::relative(f, fs::current_path(), ec).string(),
                                            "malformed/" + f.filename().string(), f.filename().string()};
    for (const auto& line : expect)
      for (const auto& p : paths)
        EXPECT_EQ(p.find(line), std::string::npos) << f << ": '" << line << "' occurs in the path " << p;
    EXPECT_TRUE(std::regex_search(expect[0], mark)) << f << ": the first line gives no :line:column:";
    if (!not_a_key.count(f.stem().string())) {
      EXPECT_TRUE(std::regex_search(expect[0], quoted_key)) << f << ": the first line names no key path";
    }
    ++n;
  }
  EXPECT_GE(n, 60);
}

TEST(Cli, ErrorNamesFileLineAndKey) {
  Result r = run("check " + kDir + "/malformed/unknown_nested_key.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown_nested_key.yaml:15:3: 'material.fricton'"), std::string::npos) << r.output;
}

TEST(Cli, VersionHelpAndMissingFile) {
  EXPECT_EQ(run("--version").status, 0);
  EXPECT_EQ(run("--help").status, 0);
  // A missing case file: exit 2, and nothing written, neither the --out
  // folder nor the default runs/<name> under the current folder.
  const fs::path missing = scratch("missing"), cwd = scratch("missing_cwd");
  fs::create_directories(cwd);
  Result r = run("run /nonexistent/case.yaml --out " + missing.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("/nonexistent/case.yaml: cannot open the case file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(missing));
  Result d = run("run /nonexistent/case.yaml", "cd " + cwd.string() + " &&");
  EXPECT_EQ(d.status, 2) << d.output;
  EXPECT_TRUE(fs::is_empty(cwd)) << "a run of a missing case file wrote into the current folder";
  EXPECT_EQ(run("frobnicate").status, 2);
}

TEST(Cli, RunWritesOutputsThatVtkReads) {
  fs::path out = scratch("valid");
  Result r = run("run " + kDir + "/valid_small.yaml --out " + out.string() + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"series.csv", "summary.json", "particles.pvd", "bonds.pvd", "case.resolved.yaml", "hfdem.log"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(j["particles"], 48);
  EXPECT_EQ(j["steps"], 50);
  EXPECT_EQ(j["case"], "small");
  EXPECT_EQ(j["seed"], 3);
  // Header names each column and its unit.
  std::string header = slurp(out / "series.csv").substr(0, 200);
  EXPECT_EQ(header.rfind("step [-],time [t0],kinetic_energy [E*d^3]", 0), 0u) << header;
  // The resolved case is itself a valid case that gives the same run.
  fs::path out2 = scratch("valid_resolved");
  Result r2 = run("run " + (out / "case.resolved.yaml").string() + " --out " + out2.string() + " --quiet");
  ASSERT_EQ(r2.status, 0) << r2.output;
  EXPECT_EQ(slurp(out / "series.csv"), slurp(out2 / "series.csv"));
  // A real VTK client reads what we wrote and agrees with summary.json.
  // valid_small.yaml: radius 0.5 x U(0.94, 1.06)
  std::string cmd = "/usr/bin/python3 " + kDir + "/read_vtk.py " + out.string() + " 0.47 0.53 2>&1";
  int st = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
}

TEST(Cli, CoupledRunWritesANetworkThatVtkReads) {
  fs::path out = scratch("coupled");
  Result r = run("run " + kDir + "/coupled_small.yaml --out " + out.string() + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"network.pvd", "maps/heads_first_step.csv", "maps/heads_final.csv", "maps/bonds_final.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::string header = slurp(out / "series.csv").substr(0, 400);
  for (const char* col : {"mean_aperture_ratio [-]", "permeability_ratio [-]", "injection_rate [d^3/t0]",
                          "bonds_broken_tension [-]", "bonds_broken_shear [-]", "kinetic_energy [E*d^3]"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  // coupled_small.yaml: radius 0.5 x U(0.94, 1.06), well pressure 0.005
  std::string cmd = "/usr/bin/python3 " + kDir + "/read_vtk.py " + out.string() + " 0.47 0.53 0.005 2>&1";
  int st = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
}

namespace {
// OMP_WAIT_POLICY=passive: a waiting thread sleeps instead of spinning. On a
// loaded machine (the 2-core CI runner, builds beside the tests) a spinning
// team turns a 1.5 s two-thread run into 13 s; the results do not depend on it.
const std::string kTwoThreads = "OMP_WAIT_POLICY=passive";

// A run's summary.json says whether the build has OpenMP and how many
// threads its loops may use; without OpenMP both runs are serial, and the
// test says so in its output.
bool really_two_threads(const nlohmann::json& summary, const std::string& what) {
  if (!summary.value("openmp", false)) {
    std::cout << "[ NOTE     ] this build has no OpenMP (HFDEM_OPENMP=OFF): " << what
              << " compares a serial run with a serial run\n";
    return false;
  }
  EXPECT_EQ(summary["threads"], 2) << what;
  return true;
}
}  // namespace

#ifdef _OPENMP
// The number of threads of a fresh process (forked from the test, which
// starts no OpenMP team itself) after it built `case_file` and ran `steps`
// steps with two OpenMP threads allowed. OpenMP starts its team lazily, at
// the first parallel region that runs on more than one thread, and keeps
// it: 1 means every loop ran serially, 2 that some loop was split.
int threads_after_steps(const std::string& case_file, int steps) {
  const pid_t pid = fork();
  if (pid == 0) {
    omp_set_num_threads(2);
    auto b = hfdem::load_case(case_file);
    for (int s = 0; s < steps; ++s) b->sim.step();
    int n = 0;
    for ([[maybe_unused]] const auto& t : fs::directory_iterator("/proc/self/task")) ++n;
    _exit(n);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
#endif

// The cases of the two thread-determinism tests below really run parallel
// on two threads, and the small cases they replaced did not. Under a second.
TEST(Cli, ThreadDeterminismCasesRunTheirLoopsOnTwoThreads) {
#ifndef _OPENMP
  GTEST_SKIP() << "this build has no OpenMP (HFDEM_OPENMP=OFF): every loop is serial";
#else
  EXPECT_EQ(threads_after_steps(kDir + "/valid_small.yaml", 3), 1);
  EXPECT_EQ(threads_after_steps(kDir + "/lattice_small.yaml", 3), 1);
  EXPECT_EQ(threads_after_steps(kDir + "/parallel_case.yaml", 3), 2);
  EXPECT_EQ(threads_after_steps(kDir + "/lattice_parallel.yaml", 3), 2);
#endif
}

// The same case on one thread and on two: the same series and snapshots, bit
// for bit. parallel_case.yaml has 4,608 particles and ~13,500 bonds, above
// kParallelMin, so that the two-thread run splits its loops (valid_small.yaml,
// 48 particles, ran both serially). About 3 s.
TEST(Cli, SameCaseSameSeedBitIdentical) {
#ifndef _OPENMP
  GTEST_SKIP() << "this build has no OpenMP (HFDEM_OPENMP=OFF): one thread and two are the same serial run; "
                  "same-seed determinism is Cli.RunWritesOutputsThatVtkReads";
#endif
  fs::path a = scratch("det_a"), b = scratch("det_b");
  const std::string c = kDir + "/parallel_case.yaml";
  ASSERT_EQ(run("run " + c + " --quiet --threads 1 --out " + a.string()).status, 0);
  ASSERT_EQ(run("run " + c + " --quiet --threads 2 --out " + b.string(), kTwoThreads).status, 0);
  const auto ja = nlohmann::json::parse(slurp(a / "summary.json"));
  const auto jb = nlohmann::json::parse(slurp(b / "summary.json"));
  if (really_two_threads(jb, "Cli.SameCaseSameSeedBitIdentical")) {
    EXPECT_EQ(ja["threads"], 1);
  }
  EXPECT_GT(jb["particles"].get<long>(), hfdem::kParallelMin);
  EXPECT_GT(jb["bonds_total"].get<long>(), hfdem::kParallelMin);
  // Something to get wrong: bonds break (1,768 at step 120 when written) and
  // contacts form; a loading that stopped breaking bonds fails here.
  const double broken = jb["final"]["bonds_broken_tension"].get<double>() + jb["final"]["bonds_broken_shear"].get<double>();
  EXPECT_GT(broken, 1000) << "the crushing broke too few bonds to test much";
  EXPECT_GT(jb["final"]["contacts_active"].get<double>(), 100);
  EXPECT_EQ(slurp(a / "series.csv"), slurp(b / "series.csv"));
  for (const char* f : {"vtk/particles_000001.vtu", "vtk/bonds_000001.vtu"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f;
    EXPECT_TRUE(slurp(a / f) == slurp(b / f)) << f;
  }
}

namespace {

// A lattice-flow run end to end: the series gains the injection columns,
// the pores and cracks go to a VTK file that VTK reads, summary.json has
// the flow block, and the injected volume is rate x time.
TEST(Cli, LatticeRunWritesPoresAndCracksThatVtkReads) {
  fs::path out = scratch("lattice");
  Result r = run("run " + kDir + "/lattice_small.yaml --threads 1 --out " + out.string() + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "lattice.pvd"));
  std::string header = slurp(out / "series.csv").substr(0, 600);
  for (const char* col : {"injection_pressure [E]", "injection_rate [d^3/t0]", "injected_volume [d^3]", "wet_pores [-]"})
    EXPECT_NE(header.find(col), std::string::npos) << col << " in " << header;
  auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  ASSERT_TRUE(j.contains("flow"));
  EXPECT_EQ(j["flow"]["mode"], "lattice");
  const double t = j["time"].get<double>();
  EXPECT_NEAR(j["flow"]["wells"][0]["injected_volume"].get<double>(), 2e-4 * t, 1e-9 * 2e-4 * t);
  std::string cmd = "/usr/bin/python3 " + kDir + "/read_lattice_vtk.py " + out.string() + " 2>&1";
  int st = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
  // 3-D: the pores are tetrahedra in a .vtu.
  fs::path out3 = scratch("lattice3d");
  Result r3 = run("run " + kDir + "/lattice_small_3d.yaml --out " + out3.string() + " --quiet");
  ASSERT_EQ(r3.status, 0) << r3.output;
  std::string cmd3 = "/usr/bin/python3 " + kDir + "/read_lattice_vtk.py " + out3.string() + " 2>&1";
  st = std::system(cmd3.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd3;
  // A lattice run restarts from its checkpoints (tests/restart/test_restart_lattice.cpp);
  // a checkpoint that is not there is refused, exit 2, and nothing is written.
  const fs::path rs_out = scratch("lattice_restart");
  Result rs = run("run " + kDir + "/lattice_small.yaml --restart " + out.string() + "/checkpoints/x.chk --out " +
                  rs_out.string());
  EXPECT_EQ(rs.status, 2) << rs.output;
  EXPECT_NE(rs.output.find("cannot open checkpoint"), std::string::npos) << rs.output;
  EXPECT_FALSE(fs::exists(rs_out)) << "a refused restart wrote " << rs_out;
  EXPECT_TRUE(fs::is_directory(out / "checkpoints") && !fs::is_empty(out / "checkpoints"))
      << "the lattice run wrote no checkpoint";
}

// A lattice-flow run on one thread and on two: the same series, bit for bit.
// lattice_parallel.yaml (4,608 particles, ~9,000 pores, ~13,600 lattice
// edges) is above kParallelMin, so the two-thread run splits its loops (the
// lattice_small.yaml this compared before, 672 particles, ran both
// serially). About 3 s.
TEST(Cli, LatticeRunOnOneAndTwoThreadsBitIdentical) {
#ifndef _OPENMP
  GTEST_SKIP() << "this build has no OpenMP (HFDEM_OPENMP=OFF): one thread and two are the same serial run";
#endif
  const std::string c = kDir + "/lattice_parallel.yaml";
  fs::path one = scratch("lattice_1thread"), two = scratch("lattice_2threads");
  ASSERT_EQ(run("run " + c + " --quiet --threads 1 --out " + one.string()).status, 0);
  ASSERT_EQ(run("run " + c + " --quiet --threads 2 --out " + two.string(), kTwoThreads).status, 0);
  const auto j2 = nlohmann::json::parse(slurp(two / "summary.json"));
  really_two_threads(j2, "the two-thread lattice run");
  EXPECT_GT(j2["particles"].get<long>(), hfdem::kParallelMin);
  EXPECT_GT(j2["flow"]["pores"].get<long>(), hfdem::kParallelMin);
  EXPECT_GT(j2["flow"]["edges"].get<long>(), hfdem::kParallelMin);
  // The fluid moves and cracks the rock (145 bonds, 91 wet pores when written).
  EXPECT_GT(j2["final"]["bonds_broken_tension"].get<double>(), 50);
  EXPECT_GT(j2["flow"]["wet_pores"].get<long>(), 30);
  EXPECT_EQ(slurp(one / "series.csv"), slurp(two / "series.csv"));
}

}  // namespace
