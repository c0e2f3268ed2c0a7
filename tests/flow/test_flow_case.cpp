// Case-file sections, the standalone `flow` command and its outputs, and the
// InputErrors for bad input.
#include <gtest/gtest.h>

#include "flow_test_util.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/flow_run.hpp"
#include "io/flow_case.hpp"
#include "io/flow_output.hpp"
#include "flow_case_test_util.hpp"

using namespace hfdem;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) { return flow_case_files::scratch("flow_test_scratch", name); }
using flow_case_files::read_text;
using flow_case_files::write_case;

InputError expect_input_error(const std::string& text, const std::string& name) {
  return flow_case_files::expect_input_error("flow_test_scratch", text, name);
}

const char* kHeader =
    "domain: {min: [0, 0], max: [100, 100]}\n"
    "fluid: {viscosity: 1, density: 1, gravity: 1}\n";

}  // namespace

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(base64_encode("", 0), "");
  EXPECT_EQ(base64_encode("f", 1), "Zg==");
  EXPECT_EQ(base64_encode("fo", 2), "Zm8=");
  EXPECT_EQ(base64_encode("foo", 3), "Zm9v");
  EXPECT_EQ(base64_encode("foobar", 6), "Zm9vYmFy");
}

TEST(FlowCase, SiCaseReproducesVerification12EndToEnd) {
  // VERIFICATION 12 through the case file with quantities in units: e = 0.1
  // mm, mu = 1 mPa*s, heads 10 m and 0 over 10 m -> Q = 8.175e-7 m^3/s.
  const fs::path dir = scratch("si12");
  const std::string path = write_case(dir,
      "units: SI\n"
      "domain: {min: [0 m, -1 m], max: [10 m, 1 m], thickness: 1 m}\n"
      "fluid: {viscosity: 1 mPa*s, density: 1000 kg/m^3, gravity: 9.81 m/s^2}\n"
      "fractures:\n"
      "  sets:\n"
      "    - type: list\n"
      "      fractures:\n"
      "        - {points: [[-1, 0], [11, 0]], aperture: 0.1 mm}\n"
      "flow:\n"
      "  boundary: {xmin: {head: 10 m}, xmax: {head: 0 m}}\n"
      "  wells: [{position: [4, 0], rate: 0 m^3/s, attach: segment}]\n");
  testing::internal::CaptureStdout();
  EXPECT_EQ(run_flow_command(path, (dir / "out").string(), false), 0);
  const std::string report = testing::internal::GetCapturedStdout();
  EXPECT_NE(report.find("mass balance"), std::string::npos);
  const auto j = nlohmann::json::parse(read_text(dir / "out" / "flow_summary.json"));
  EXPECT_NEAR(j["total_inflow"].get<double>() / 8.175e-7, 1.0, 1e-10);
  EXPECT_NEAR(j["total_outflow"].get<double>() / 8.175e-7, 1.0, 1e-10);
  EXPECT_EQ(j["nodes"], 3);  // two boundary nodes and the (zero-rate) well inserted at x = 4
  EXPECT_EQ(j["units"], "SI");
  EXPECT_LT(j["mass_balance_relative"].get<double>(), 1e-12);
}

TEST(FlowCase, ExampleCaseRunsAndWritesAllOutputs) {
  // cases/flow_regular.yaml: 19 x 19 fractures, 361 + 76 nodes, 2*19*20 segments.
  const fs::path dir = scratch("example");
  const std::string out = (dir / "out").string();
  testing::internal::CaptureStdout();
  const int rc = run_flow_command(std::string(HFDEM_SOURCE_DIR) + "/cases/flow_regular.yaml", out, false);
  testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0);
  const auto j = nlohmann::json::parse(read_text(dir / "out" / "flow_summary.json"));
  EXPECT_EQ(j["nodes"], 437);
  EXPECT_EQ(j["segments"], 760);
  EXPECT_EQ(j["clusters_isolated"], 0);
  EXPECT_EQ(j["solver"], "eigen-ldlt");
  EXPECT_DOUBLE_EQ(j["mean_aperture_ratio"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["permeability_ratio"].get<double>(), 1.0);
  EXPECT_GT(j["total_inflow"].get<double>(), 0);
  EXPECT_LT(j["mass_balance_relative"].get<double>(), 1e-12);
  // The injection enters at the well and leaves through the four sides equally.
  EXPECT_NEAR(j["wells"][0]["rate"].get<double>(), j["total_inflow"].get<double>(), 1e-15);

  // nodes.csv: a header and one row per node; the well node at p = 0.01.
  std::ifstream nodes(dir / "out" / "nodes.csv");
  std::string line;
  std::getline(nodes, line);
  EXPECT_EQ(line, "id,x,y,z,pressure,head,aperture,cluster,fixed,initial_aperture,sides,boundary_flow");
  int rows = 0, well_rows = 0;
  double out_xmin = 0;
  while (std::getline(nodes, line)) {
    ++rows;
    std::stringstream ss(line);
    std::vector<std::string> c;
    for (std::string v; std::getline(ss, v, ',');) c.push_back(v);
    ASSERT_EQ(c.size(), 12u);
    if (std::stod(c[1]) == 50 && std::stod(c[2]) == 50) {
      ++well_rows;
      EXPECT_EQ(std::stod(c[4]), 0.01);
      EXPECT_EQ(c[8], "1");
    }
    if (c[10] == "xmin") out_xmin += std::stod(c[11]);
  }
  EXPECT_EQ(rows, 437);
  EXPECT_EQ(well_rows, 1);
  EXPECT_NEAR(-out_xmin, 0.25 * j["total_inflow"].get<double>(), 1e-12 * j["total_inflow"].get<double>());
  std::ifstream segs(dir / "out" / "segments.csv");
  std::getline(segs, line);
  EXPECT_EQ(line, "id,node_a,node_b,length,aperture,conductance,flow,fracture");
  // network.vtp: PolyData with the node and segment counts and base64 arrays.
  const std::string vtp = read_text(dir / "out" / "network.vtp");
  EXPECT_NE(vtp.find("<VTKFile type=\"PolyData\""), std::string::npos);
  EXPECT_NE(vtp.find("NumberOfPoints=\"437\""), std::string::npos);
  EXPECT_NE(vtp.find("NumberOfLines=\"760\""), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"pressure\""), std::string::npos);
  EXPECT_NE(vtp.find("Name=\"flow\""), std::string::npos);

  // The directory now exists: again without force is an InputError, with force it runs.
  EXPECT_THROW(run_flow_command(std::string(HFDEM_SOURCE_DIR) + "/cases/flow_regular.yaml", out, false), InputError);
  testing::internal::CaptureStdout();
  EXPECT_EQ(run_flow_command(std::string(HFDEM_SOURCE_DIR) + "/cases/flow_regular.yaml", out, true), 0);
  testing::internal::GetCapturedStdout();
}

TEST(FlowCase, OutputIsDeterministic) {
  const fs::path dir = scratch("determinism");
  const std::string path = write_case(dir, std::string(kHeader) +
      "fractures:\n"
      "  aperture: 0.2\n"
      "  sets:\n"
      "    - type: stochastic\n"
      "      seed: 99\n"
      "      density: {p21: 0.6}\n"
      "      orientation: {distribution: von_mises, mean: 30, kappa: 2}\n"
      "      length: {distribution: log_normal, mean: 15, sd: 6}\n"
      "flow:\n"
      "  solver: cg\n"
      "  wells: [{position: [50, 50], rate: 1e-3}]\n");
  testing::internal::CaptureStdout();
  ASSERT_EQ(run_flow_command(path, (dir / "a").string(), false), 0);
  ASSERT_EQ(run_flow_command(path, (dir / "b").string(), false), 0);
  testing::internal::GetCapturedStdout();
  const auto j = nlohmann::json::parse(read_text(dir / "a" / "flow_summary.json"));
  EXPECT_NEAR(j["total_inflow"].get<double>(), 1e-3, 1e-12);  // the well's rate reaches the boundary
  for (const char* f : {"nodes.csv", "segments.csv", "network.vtp", "flow_summary.json"})
    EXPECT_EQ(read_text(dir / "a" / f), read_text(dir / "b" / f)) << f;
}

TEST(FlowCase, CsvFracturesRelativeToTheCaseFile) {
  const fs::path dir = scratch("csv");
  std::ofstream(dir / "f.csv") << "# id,x,y\nid,x,y\nA,0,50\nA,100,50\nB,50,0\nB,50,100\n";
  const std::string path = write_case(dir, std::string(kHeader) +
      "fractures: {aperture: 0.3, sets: [{type: csv, file: f.csv}]}\n");
  const FlowCaseConfig c = load_flow_case(path);
  ASSERT_EQ(c.fractures.fractures_2d().size(), 2u);
  const FlowProblem p = setup_flow_problem(c);
  EXPECT_EQ(p.network.nodes.size(), 5u);
  EXPECT_EQ(p.boundary.fixed_count(), 4u);
}

TEST(FlowCase, NormalisedUnitsWithReferenceConvertQuantities) {
  // d = 1 mm: a spacing of 10 mm is 10 diameters.
  const fs::path dir = scratch("units");
  const std::string path = write_case(dir,
      "units: {system: normalised, reference: {length: 1 mm, stress: 10 GPa, density: 2500 kg/m^3}}\n"
      "domain: {min: [0, 0], max: [100 mm, 100]}\n"
      "fluid: {viscosity: 1, density: 1}\n"
      "fractures: {aperture: 0.5, sets: [{type: regular, angle: 0, spacing: 10 mm}]}\n");
  const FlowCaseConfig c = load_flow_case(path);
  EXPECT_EQ(c.units.name(), "normalised");
  EXPECT_NEAR(c.domain.box.hi.x, 100.0, 1e-9);
  EXPECT_EQ(c.fractures.fractures_2d().size(), 10u);
  EXPECT_EQ(c.fluid.gravity, 0.0);
}

TEST(FlowCaseErrors, NameTheKeyPath) {
  const std::string h = kHeader;
  const std::string grid = "fractures: {aperture: 1, sets: [{type: regular, angle: 0, spacing: 10}]}\n";
  struct Case {
    const char* name;
    std::string text;
    const char* key;
    const char* words;
  };
  const std::vector<Case> cases = {
      {"outside", h + "fractures: {aperture: 1, sets: [{type: list, fractures: [{points: [[0, 50], [100, 50]]}, "
                      "{points: [[200, 200], [300, 300]]}]}]}\n",
       "fractures.sets[0].fractures[1]", "outside the domain"},
      {"negative_aperture", h + "fractures: {sets: [{type: regular, angle: 0, spacing: 10, aperture: -0.1}]}\n",
       "fractures.sets[0].aperture", "positive"},
      {"zero_default", h + "fractures: {aperture: 0, sets: [{type: regular, angle: 0, spacing: 10}]}\n",
       "fractures.aperture", "positive"},
      {"no_aperture", h + "fractures: {sets: [{type: regular, angle: 0, spacing: 10}]}\n", "fractures.sets[0]",
       "aperture"},
      {"no_fixed", h + grid + "flow: {boundary: none}\n", "flow.boundary", "fixed pressure"},
      {"side_not_reached", h + grid + "flow: {boundary: {ymin: 0}}\n", "flow.boundary", "fixed pressure"},
      {"typo", h + "fractures: {aperture: 1, sets: [{type: regular, angle: 0, spacng: 10}]}\n",
       "fractures.sets[0]", "missing required key 'spacing'"},
      {"bad_type", h + "fractures: {aperture: 1, sets: [{type: voronoi}]}\n", "fractures.sets[0].type", "one of"},
      {"missing_csv", h + "fractures: {aperture: 1, sets: [{type: csv, file: nothere.csv}]}\n",
       "fractures.sets[0].file", "cannot open"},
      {"head_without_g", "domain: {min: [0, 0], max: [100, 100]}\nfluid: {viscosity: 1, density: 1}\n" + grid +
                             "flow: {boundary: {xmin: {head: 1}}}\n",
       "flow.boundary.xmin.head", "gravity"},
      {"rate_on_fixed", h + grid + "flow: {wells: [{position: [0, 5], rate: 1}]}\n", "flow.wells[0]",
       "fixed pressure"},
      {"rate_in_island", h + "fractures: {aperture: 1, sets: [{type: list, fractures: [{points: [[0, 50], [100, 50]]}, "
                             "{points: [[10, 10], [20, 20]]}]}]}\nflow: {wells: [{position: [15, 15], rate: 1}]}\n",
       "flow.wells[0]", "no steady state"},
      {"two_controls", h + grid + "flow: {wells: [{position: [5, 5], rate: 1, pressure: 2}]}\n", "flow.wells[0]",
       "exactly one"},
      {"viscosity", "domain: {min: [0, 0], max: [100, 100]}\nfluid: {viscosity: 0, density: 1}\n" + grid,
       "fluid.viscosity", "positive"},
      {"domain", "domain: {min: [0, 0], max: [0, 100]}\nfluid: {viscosity: 1, density: 1}\n" + grid, "domain.max",
       "exceed"},
      {"density", h + "fractures: {aperture: 1, sets: [{type: stochastic, density: {p20: 1, p21: 1}, "
                      "orientation: {}, length: {value: 1}}]}\n",
       "fractures.sets[0].density", "exactly one"},
      {"unknown_root", h + grid + "flwo: {}\n", "flwo", "unknown key"},
      {"three_d", h + "fractures: {aperture: 1, sets: [{type: list, fractures: [{shape: disc, centre: [1, 1, 0], "
                      "normal: [0, 0, 1], radius: 1}]}]}\n",
       "domain.max", "3-D domain"},
  };
  for (const Case& c : cases) {
    const InputError e = expect_input_error(c.text, c.name);
    EXPECT_EQ(e.key_path(), c.key) << c.name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << c.name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find("case.yaml"), std::string::npos) << c.name << ": " << e.what();
  }
}

TEST(FlowCaseErrors, CsvErrorNamesFileAndLine) {
  const fs::path dir = scratch("csv_bad");
  std::ofstream(dir / "f.csv") << "id,x,y\nA,0,50\nA,100,fifty\n";
  const std::string path = write_case(dir, std::string(kHeader) +
      "fractures: {aperture: 0.3, sets: [{type: csv, file: f.csv}]}\n");
  try {
    load_flow_case(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.mark().line, 3);
    EXPECT_EQ(fs::path(e.mark().file).filename(), "f.csv");
    EXPECT_EQ(e.key_path(), "fractures.sets[0].file");
  }
}
