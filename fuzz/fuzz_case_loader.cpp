// libFuzzer target for the case loader (issue 5). Build with the `fuzz`
// preset (clang, -fsanitize=fuzzer,address,undefined) and run `make fuzz`.
//
// Each input is taken as the bytes of a case file and goes through what
// `hfdem check CASE.yaml` does before anything is run:
//   1. in memory: CaseDocument::from_string, parse_case, and for a case with
//      a `fractures` section the coupled sections in the order load_case
//      (src/io/coupled_case.cpp) reads them: units, fluid, flow, output.maps_at,
//      fractures (against the extent the packing will have), then
//      reject_unknown_keys;
//   2. in memory: the standalone flow loader (`hfdem flow`, load_flow_case):
//      units, domain, fluid, fractures, flow, reject_unknown_keys;
//   3. when the case parsed and asks for a small packing (kMaxBuildParticles),
//      the whole of `hfdem check`: load_case on a copy of the input in a
//      temporary file (it builds the packing, bonds, the fracture network,
//      solves the first flow step), then plan_run.
// hfdem::InputError is the expected answer to a bad case and is swallowed.
// Anything else is a finding: a sanitizer report, a crash, another exception
// type (libFuzzer reports it as a deadly signal from std::terminate), a
// timeout (-timeout) or an allocation above -rss_limit_mb / -malloc_limit_mb.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>

#include "core/error.hpp"
#include "io/case_config.hpp"
#include "io/case_reader.hpp"
#include "io/coupled_case.hpp"
#include "io/flow_case.hpp"
#include "sim/runner.hpp"

namespace {

using namespace hfdem;

// Stage 3 builds the packing only below this many particles: a fuzzed case
// may legitimately ask for a packing far too large to build per execution.
constexpr double kMaxBuildParticles = 2000;

// Particle count the packing of `c` will have (before a disc cut), or
// +inf when it cannot be estimated.
double estimated_particles(const CaseConfig& c) {
  const auto& pk = c.packing;
  if (pk.type != "random") return double(pk.nx) * double(pk.ny) * double(pk.nz);
  const double rmean = 0.5 * pk.radius * (pk.radius_factor[0] + pk.radius_factor[1]);
  const bool two = c.dim == Dim::two;
  const double vol = pk.size.x * pk.size.y * (two ? 1.0 : pk.size.z);
  const double vp = two ? std::numbers::pi * rmean * rmean : 4.0 / 3.0 * std::numbers::pi * rmean * rmean * rmean;
  const double n = pk.solid_fraction * vol / vp;
  return std::isfinite(n) && n >= 0 ? n : HUGE_VAL;
}

// The rock's extent (x, y) the set-up will give, without placing particles:
// the coupled loader parses the fractures against it.
DomainBox estimated_box(const CaseConfig& c) {
  const auto& pk = c.packing;
  if (pk.type == "random") return {{0, 0, 0}, {pk.size.x, pk.size.y, 0}};
  const double rl = pk.radius * std::max(1.0, pk.radius_factor[1]);
  const double w = 2 * rl * pk.nx + rl, h = std::sqrt(3.0) * rl * (pk.ny - 1) + 2 * rl;
  return {{0, 0, 0}, {w, h, 0}};
}

// Stage 1: `hfdem check`'s parsers, in memory (the order of load_case).
// `parsed` is set once the DEM part parsed (stage 3 may build it even when
// the fractures do not fit the estimated extent).
void parse_coupled_case(const std::string& text, std::optional<CaseConfig>& parsed) {
  CaseDocument doc = CaseDocument::from_string(text, "fuzz.yaml");
  CaseConfig config = parse_case(doc);
  parsed = config;
  CaseNode root = doc.root();
  if (root.has("fractures")) {
    if (config.dim != Dim::two) root.fail_key("fractures", "the coupled flow model runs in 2-D (dimension: 2)");
    const CaseNode fractures = root.child("fractures");
    FlowCaseConfig flow;
    flow.units = parse_units(root);
    flow.fluid = parse_fluid(root.child("fluid"));
    if (auto f = root.optional_child("flow")) flow.flow = parse_flow(*f, flow.fluid);
    else flow.flow = default_flow_settings();
    // `coupling` is read by load_case's own parser (stage 3).
    (void)root.optional_child("coupling");
    if (auto o = root.optional_child("output"))
      if (o->has("maps_at")) config.output.maps_at = o->numbers("maps_at", dim::time);
    const DomainBox box = estimated_box(config);
    if (box.valid_xy() && std::isfinite(box.diagonal_xy()))
      flow.fractures = parse_fractures(fractures, box, ".");
  } else {
    for (const char* k : {"fluid", "flow", "coupling"})
      if (root.has(k)) root.fail_key(k, "needs a 'fractures' section (the flow network)");
  }
  doc.reject_unknown_keys();
}

// Stage 2: `hfdem flow`'s loader, in memory (load_flow_case).
void parse_flow_only(const std::string& text) {
  CaseDocument doc = CaseDocument::from_string(text, "fuzz.yaml");
  doc.set_units(parse_units(doc.root()));
  const FlowCaseConfig c = parse_flow_case(doc.root());
  doc.reject_unknown_keys();
}

// Stage 3: `hfdem check` whole, on a temporary copy (load_case takes a path).
void check_case_file(const std::string& text) {
  // One file per process (fork mode runs several), removed at exit.
  struct TempFile {
    std::string path =
        (std::filesystem::temp_directory_path() / ("hfdem_fuzz_" + std::to_string(::getpid()) + ".yaml")).string();
    ~TempFile() { std::remove(path.c_str()); }
  };
  static const TempFile tmp;
  const std::string& path = tmp.path;
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  auto built = load_case(path);
  const RunControl rc = plan_run(built->config, built->sim);
  (void)rc;
}

// HFDEM_FUZZ_VERBOSE=1 in the environment prints each stage's outcome
// (for replaying an input: ./fuzz_case_loader FILE).
void report(const char* stage, const char* what) {
  static const bool verbose = std::getenv("HFDEM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "%s: %s\n", stage, what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::optional<CaseConfig> config;
  try {
    parse_coupled_case(text, config);
    report("check parsers", "ok");
  } catch (const hfdem::InputError& e) {
    report("check parsers", e.what());
  }
  try {
    parse_flow_only(text);
    report("flow parsers", "ok");
  } catch (const hfdem::InputError& e) {
    report("flow parsers", e.what());
  }
  if (config && estimated_particles(*config) <= kMaxBuildParticles) {
    try {
      check_case_file(text);
      report("check (built)", "ok");
    } catch (const hfdem::InputError& e) {
      report("check (built)", e.what());
    }
  }
  return 0;
}
