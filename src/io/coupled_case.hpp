#pragma once
// A whole case, loaded and built: the DEM, and when the case has a
// `fractures` section, the fracture network, its flow problem and the
// two-way coupling; with a `lattice_flow` section, the flow on the lattice
// conjugate to the bonds instead (coupling/lattice_flow.hpp). Every key of every section is parsed (and unknown keys
// rejected) before anything is built or written.
#include <memory>
#include <string>

#include "coupling/coupling.hpp"
#include "io/case_config.hpp"
#include "io/flow_case.hpp"
#include "io/lattice_case.hpp"

namespace hfdem {

struct BuiltCase {
  CaseConfig config;
  SetupReport setup;
  Simulation sim;
  // Present for coupled cases:
  std::unique_ptr<HydroCoupling> coupling;
  FlowCaseConfig flow;
  CouplingConfig coupling_config;
  // Present for cases with a `lattice_flow` section (the conjugate-lattice
  // mode; natural fractures, if any, are in flow.fractures):
  std::unique_ptr<LatticeFlow> lattice;
  LatticeCaseConfig lattice_config;
};

// Throws InputError (with file, line, key path) for anything wrong.
std::unique_ptr<BuiltCase> load_case(const std::string& path);
// The same from YAML text; `name` stands for the file in messages, and
// relative paths in the case start at the current folder.
std::unique_ptr<BuiltCase> load_case_text(const std::string& yaml, const std::string& name);
// The same from a parsed document; `path`: the case file (its folder is where
// relative paths in the case start).
std::unique_ptr<BuiltCase> load_case(CaseDocument doc, const std::string& path);

}  // namespace hfdem
