#pragma once
// A whole case, loaded and built: the DEM, and when the case has a
// `fractures` section, the fracture network, its flow problem and the
// two-way coupling. Every key of every section is parsed (and unknown keys
// rejected) before anything is built or written.
#include <memory>
#include <string>

#include "coupling/coupling.hpp"
#include "io/case_config.hpp"
#include "io/flow_case.hpp"

namespace hfdem {

struct BuiltCase {
  CaseConfig config;
  SetupReport setup;
  Simulation sim;
  // Present for coupled cases:
  std::unique_ptr<HydroCoupling> coupling;
  FlowCaseConfig flow;
  CouplingConfig coupling_config;
};

// Throws InputError (with file, line, key path) for anything wrong.
std::unique_ptr<BuiltCase> load_case(const std::string& path);

}  // namespace hfdem
