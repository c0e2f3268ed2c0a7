#include "api/pack_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "core/error.hpp"
#include "io/assembly_file.hpp"
#include "io/case_config.hpp"
#include "io/run_folder.hpp"
#include "io/run_output.hpp"
#include "io/vtk.hpp"
#include "sim/setup.hpp"

namespace hfdem {

namespace {

nlohmann::json genesis_json(const GenesisConfig& g, const GenesisReport& r) {
  nlohmann::json j;
  j["isotropic_stress_target"] = g.isotropic_stress;
  j["isotropic_stress_reached"] = r.stress_reached;
  j["locked_in_stress_before_relax"] = r.locked_in_before_relax;
  j["relax_locked_in"] = g.relax_locked_in;
  j["bond_gap"] = g.bond_gap;
  j["expansion_steps"] = r.expansion_steps;
  j["relax_iterations"] = r.relax_iterations;
  j["floater_rounds"] = r.floater_rounds;
  j["floaters_grown"] = r.floaters_grown;
  j["seconds"] = r.seconds;
  return j;
}

}  // namespace

int run_pack_command(const std::string& case_path, const std::string& out_dir, bool force) {
  CaseDocument doc = CaseDocument::from_file(case_path);
  CaseConfig c = parse_case(doc);
  // The flow sections belong to `hfdem run`; a pure DEM case is checked for unknown keys here.
  bool other = false;
  for (const char* k : {"fractures", "flow", "coupling", "lattice_flow", "fluid"}) other = other || doc.root().has(k);
  if (!other) doc.reject_unknown_keys();
  if (c.packing.type != "genesis")
    throw InputError("particles.packing", doc.locate("particles"),
                     "`hfdem pack` runs a genesis: set 'packing: genesis' (with 'size' and 'radii')");
  RunFolder folder = RunFolder::create(out_dir, force);
  const GenesisConfig g = genesis_config(c);
  GenesisReport rep;
  const BondedAssembly a = run_genesis(g, &rep);
  const PackingMetrics m = measure_packing(a, g.modulus);
  write_assembly(out_dir + "/assembly.hfa", a);
  write_assembly_vtu(out_dir + "/assembly.vtu", a);
  nlohmann::json j;
  j["command"] = "pack";
  j["case"] = c.name;
  j["case_file"] = case_path;
  j["seed"] = c.seed;
  j["dimension"] = c.dim == Dim::two ? 2 : 3;
  j["particles"] = a.s.size();
  j["bonds"] = a.bi.size();
  j["assembly"] = "assembly.hfa";
  j["genesis"] = genesis_json(g, rep);
  j["packing"] = packing_json(m);
  write_file_atomic(out_dir + "/summary.json", j.dump(2) + "\n");
  char line[256];
  std::snprintf(line, sizeof line,
                "%zu particles, %zu bonds in %.1f s: solid fraction %.4f, coordination %.3f, floaters %.4f, "
                "fabric anisotropy %.4f, locked-in stress %.3g\n",
                a.s.size(), a.bi.size(), rep.seconds, m.solid_fraction, m.coordination_number, m.floaters_fraction,
                m.fabric_anisotropy, m.locked_in_stress);
  std::cout << line << "wrote " << out_dir << "/assembly.hfa, assembly.vtu, summary.json\n";
  return 0;
}

}  // namespace hfdem
