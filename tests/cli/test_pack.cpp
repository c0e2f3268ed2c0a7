// `hfdem pack` and `particles: {from: FILE}` (issue 12): a small 2-D genesis
// packed, packed again (bit for bit), read back by a run, and bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.hpp"
#include "io/assembly_file.hpp"

using namespace hfdem::cli_test;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

// About 250 discs: R_max/R_min = 1.66, mean diameter 1, a 16 x 16 box.
const char* kPackCase = R"(name: pack_small
seed: 5
dimension: 2
particles:
  packing: genesis
  size: [16, 16]
  radii: [0.376, 0.624]
  isotropic_stress: 1.0e-4
material:
  modulus: 1
  bond:
    tensile_strength: 0.003
    shear_strength: 0.003
time:
  steps: 20
)";

std::string run_case(const std::string& from) {
  return "name: from_file\nseed: 2\ndimension: 2\nparticles:\n  from: " + from +
         "\nmaterial:\n  modulus: 1\n  bond:\n    tensile_strength: 0.003\n    shear_strength: 0.003\n"
         "time:\n  steps: 20\noutput:\n  vtk: false\n";
}

}  // namespace

// pack writes the assembly and a summary with the packing block; the 2-D
// targets hold on this small box (interior window 2 D_max in from the walls:
// 16 - 2 x 5 = a 6 x 6 window of some 45 discs, so the fraction's sampling
// noise is ~0.01: the floor asserted is 0.83, not 0.84; the full target is
// asserted on the 40 x 40 box of test_genesis and on cases/rock_2d.yaml
// under `long`). Packing twice gives the same bytes.
TEST(Pack, WritesAssemblySummaryAndIsDeterministic) {
  fs::path dir = scratch("pack");
  fs::create_directories(dir);
  write(dir / "pack.yaml", kPackCase);
  Result r = run("pack " + (dir / "pack.yaml").string() + " --out " + (dir / "a").string());
  ASSERT_EQ(r.status, 0) << r.output;
  Result r2 = run("pack " + (dir / "pack.yaml").string() + " --out " + (dir / "b").string());
  ASSERT_EQ(r2.status, 0) << r2.output;
  const std::string fa = slurp(dir / "a" / "assembly.hfa"), fb = slurp(dir / "b" / "assembly.hfa");
  EXPECT_GT(fa.size(), 1000u);
  EXPECT_EQ(fa, fb) << "same seed, different assembly";
  EXPECT_TRUE(fs::exists(dir / "a" / "assembly.vtu"));
  auto j = nlohmann::json::parse(slurp(dir / "a" / "summary.json"));
  const auto& pk = j.at("packing");
  EXPECT_GE(pk.at("solid_fraction").get<double>(), 0.83);
  EXPECT_LE(pk.at("floaters_fraction").get<double>(), 0.01);
  EXPECT_GT(pk.at("coordination_number").get<double>(), 3.0);
  EXPECT_GT(pk.at("locked_in_stress").get<double>(), 0.0);
  EXPECT_EQ(j.at("particles").get<std::size_t>(), hfdem::read_assembly((dir / "a" / "assembly.hfa").string()).s.size());
}

// The file round-trips bit for bit: read, written again, the same bytes;
// and a run with `from:` has the file's particles and bonds.
TEST(Pack, FromFileRoundTripsAndRuns) {
  fs::path dir = scratch("pack_from");
  fs::create_directories(dir);
  write(dir / "pack.yaml", kPackCase);
  ASSERT_EQ(run("pack " + (dir / "pack.yaml").string() + " --out " + (dir / "a").string()).status, 0);
  const auto a = hfdem::read_assembly((dir / "a" / "assembly.hfa").string());
  hfdem::write_assembly((dir / "again.hfa").string(), a);
  EXPECT_EQ(slurp(dir / "a" / "assembly.hfa"), slurp(dir / "again.hfa"));
  write(dir / "run.yaml", run_case("a/assembly.hfa"));  // relative to the case file
  Result r = run("run " + (dir / "run.yaml").string() + " --out " + (dir / "run").string() + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  auto j = nlohmann::json::parse(slurp(dir / "run" / "summary.json"));
  EXPECT_EQ(j.at("particles").get<std::size_t>(), a.s.size());
  EXPECT_EQ(j.at("bonds_total").get<std::size_t>(), a.bi.size());
  // The run reports the metrics of the assembly it read: the same numbers
  // `hfdem pack` wrote (same assembly, same window, same modulus).
  auto p = nlohmann::json::parse(slurp(dir / "a" / "summary.json"));
  ASSERT_TRUE(j.contains("packing"));
  for (const char* k : {"solid_fraction", "coordination_number", "floaters_fraction", "fabric_anisotropy",
                        "locked_in_stress"})
    EXPECT_EQ(j["packing"].at(k).get<double>(), p["packing"].at(k).get<double>()) << k;
}

// Bad input: exit 2, the key path and the case line; for a defect in the
// file also the file's line.
TEST(Pack, BadInputNamesKeyAndLine) {
  fs::path dir = scratch("pack_bad");
  fs::create_directories(dir);
  write(dir / "pack.yaml", kPackCase);
  ASSERT_EQ(run("pack " + (dir / "pack.yaml").string() + " --out " + (dir / "a").string()).status, 0);
  std::string text = slurp(dir / "a" / "assembly.hfa");
  // Line 7 is the second particle: spoil its radius.
  std::istringstream in(text);
  std::string out, line;
  for (int k = 1; std::getline(in, line); ++k) out += (k == 7 ? std::string("1 0x1p+0 0x1p+0 0x0p+0 zero") : line) + "\n";
  write(dir / "bad.hfa", out);
  write(dir / "run.yaml", run_case("bad.hfa"));
  Result r = run("check " + (dir / "run.yaml").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'particles.from'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run.yaml:5:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad.hfa:7:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'zero' is not a finite number"), std::string::npos) << r.output;

  write(dir / "missing.yaml", run_case("nowhere.hfa"));
  r = run("check " + (dir / "missing.yaml").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot open the assembly file"), std::string::npos) << r.output;

  std::string typo = kPackCase;
  typo.replace(typo.find("isotropic_stress"), 16, "isotropic_stres");
  write(dir / "typo.yaml", typo);
  r = run("pack " + (dir / "typo.yaml").string() + " --out " + (dir / "t").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("particles.isotropic_stres"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "t"));

  std::string noradii = kPackCase;
  noradii.replace(noradii.find("  radii: [0.376, 0.624]\n"), 24, "");
  write(dir / "noradii.yaml", noradii);
  r = run("pack " + (dir / "noradii.yaml").string() + " --out " + (dir / "n").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'radii: [R_min, R_max]' or 'size_fractions'"), std::string::npos) << r.output;
}
