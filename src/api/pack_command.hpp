#pragma once
// `hfdem pack CASE.yaml --out DIR`: the genesis of the case's `particles`
// section (packing: genesis), written as DIR/assembly.hfa (io/assembly_file,
// read back by `particles: {from: FILE}`), DIR/assembly.vtu (ParaView) and
// DIR/summary.json (the genesis report and the `packing` metrics).
#include <string>

#include <nlohmann/json.hpp>

#include "genesis/genesis.hpp"

namespace hfdem {

// Returns the exit status (0); throws InputError on a bad case.
int run_pack_command(const std::string& case_path, const std::string& out_dir, bool force);

}  // namespace hfdem
