#pragma once
// The case file -> CaseConfig (units converted here and nowhere else).
// Every key is documented in docs/case-file.md.
#include <string>

#include "io/case_reader.hpp"
#include "sim/config.hpp"
#include "sim/setup.hpp"

namespace hfdem {

// Parses the DEM part of a case. Keys of other sections (fractures, flow,
// coupling) are left to their own parsers; call doc.reject_unknown_keys()
// after all parsers ran.
CaseConfig parse_case(CaseDocument& doc);

// Loads a case file whole: parse, reject unknown keys. Throws InputError.
CaseConfig load_case_file(const std::string& path);

// Loads a case and builds its simulation; an error found while building
// (e.g. time step above stability) is reported at its key's line.
SetupReport load_and_build(const std::string& path, CaseConfig& c, Simulation& sim);

}  // namespace hfdem
