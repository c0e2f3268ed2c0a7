// The command line end to end: exit codes, error messages, nothing written
// on bad input, outputs readable by VTK, determinism.
#include <gtest/gtest.h>

#include "../common/test_files.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {
const std::string kExe = std::string(HFDEM_BINARY_DIR) + "/hfdem";
const std::string kDir = HFDEM_CLI_DIR;

struct Result {
  int status;
  std::string output;
};

Result run(const std::string& args) {
  std::string cmd = kExe + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  int st = p ? pclose(p) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

using hfdem::test_util::slurp;

fs::path scratch(const std::string& name) { return hfdem::test_util::scratch("test_cli_scratch", name); }
}  // namespace

TEST(Cli, MalformedCorpusExitsTwoWithMessageAndWritesNothing) {
  int n = 0;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kDir + "/malformed"))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::string expect = slurp(f.string() + ".expect");
    while (!expect.empty() && (expect.back() == '\n' || expect.back() == '\r')) expect.pop_back();
    fs::path out = scratch("malformed_" + f.stem().string());
    Result r = run("run " + f.string() + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << f << "\n" << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << f << ": expected '" << expect << "' in:\n" << r.output;
    EXPECT_NE(r.output.find("error: "), std::string::npos) << f;
    EXPECT_FALSE(fs::exists(out)) << f << ": wrote output on bad input";
    Result c = run("check " + f.string());
    EXPECT_EQ(c.status, 2) << f;
    ++n;
  }
  EXPECT_GE(n, 30);
}

TEST(Cli, ErrorNamesFileLineAndKey) {
  Result r = run("check " + kDir + "/malformed/unknown_nested_key.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown_nested_key.yaml:15:3: 'material.fricton'"), std::string::npos) << r.output;
}

TEST(Cli, VersionHelpAndMissingFile) {
  EXPECT_EQ(run("--version").status, 0);
  EXPECT_EQ(run("--help").status, 0);
  Result r = run("run /nonexistent/case.yaml --out " + scratch("missing").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cannot open"), std::string::npos);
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

TEST(Cli, ExistingOutputNeedsForce) {
  fs::path out = scratch("exists");
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "mine";
  Result r = run("run " + kDir + "/valid_small.yaml --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--force"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "keep.txt"));
  EXPECT_EQ(run("run " + kDir + "/valid_small.yaml --quiet --force --out " + out.string()).status, 0);
  EXPECT_FALSE(fs::exists(out / "keep.txt"));
}

TEST(Cli, SameCaseSameSeedBitIdentical) {
  fs::path a = scratch("det_a"), b = scratch("det_b");
  ASSERT_EQ(run("run " + kDir + "/valid_small.yaml --quiet --out " + a.string()).status, 0);
  ASSERT_EQ(run("run " + kDir + "/valid_small.yaml --quiet --threads 2 --out " + b.string()).status, 0);
  EXPECT_EQ(slurp(a / "series.csv"), slurp(b / "series.csv"));
  EXPECT_EQ(slurp(a / "vtk/particles_000001.vtu"), slurp(b / "vtk/particles_000001.vtu"));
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
  // The same run on two threads: the same series, bit for bit.
  fs::path out2 = scratch("lattice_2threads");
  ASSERT_EQ(run("run " + kDir + "/lattice_small.yaml --quiet --threads 2 --out " + out2.string()).status, 0);
  EXPECT_EQ(slurp(out / "series.csv"), slurp(out2 / "series.csv"));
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

}  // namespace
