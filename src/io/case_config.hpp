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
// after all parsers ran (load_case in io/coupled_case.hpp does all of it).
CaseConfig parse_case(CaseDocument& doc);

// The whole case (DEM and coupled sections) is loaded by load_case in
// io/coupled_case.hpp.

}  // namespace hfdem
