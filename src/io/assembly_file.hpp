#pragma once
// The bonded assembly of `hfdem pack` (docs/case-file.md, "Assembly file"):
// a text file whose numbers are C99 hex floats (%a), so that a write and a
// read give the same doubles bit for bit:
//
//   hfdem-assembly 1
//   dim 2                              (2 or 3)
//   box lo_x lo_y lo_z hi_x hi_y hi_z  (the box of walls of the genesis)
//   particles N
//   id x y z radius                    (N lines; ids unique integers >= 0)
//   bonds M
//   id_i id_j length                   (M lines; the reference length L0)
//   end
//
// Lines starting with '#' are comments. assembly.vtu, written beside it,
// shows the same assembly in ParaView (points with id and radius; bonds
// as line cells).
#include <string>

#include "genesis/genesis.hpp"
#include "io/case_reader.hpp"

namespace hfdem {

void write_assembly(const std::string& path, const BondedAssembly& a);
// Throws InputError(key "", mark {path, line}) on any defect.
BondedAssembly read_assembly(const std::string& path);
// The file named by key of n (relative to the case file's folder): a
// defect is an InputError naming n's key path and line, and the file's line.
// `resolved` receives the absolute path of the file read.
BondedAssembly read_assembly_for_case(const CaseNode& n, const std::string& key, Dim expected, std::string* resolved = nullptr);
void write_assembly_vtu(const std::string& path, const BondedAssembly& a);

}  // namespace hfdem
