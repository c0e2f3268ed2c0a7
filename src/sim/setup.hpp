#pragma once
// Builds a Simulation from a CaseConfig: packing, perturbed properties,
// bonds between particles closer than the gap tolerance, walls, time step.
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "sim/config.hpp"
#include "sim/simulation.hpp"

namespace hfdem {

struct SetupReport {
  double dt_crit = 0;
  double dt = 0;
  bool dt_above_estimate = false;
  std::size_t bonds_formed = 0;
  std::vector<std::string> warnings;
};

// Forms bonds between pairs whose gap is below tol * min(R). Each bond's
// modulus is bc.modulus times the particles' perturbation of E
// (p.modulus / contact_modulus).
std::size_t form_bonds(Simulation& sim, const BondConfig& bc, double contact_modulus, Rng& rng);

// The whole set-up. Throws InputError for what cannot be (naming the key).
SetupReport build_simulation(const CaseConfig& c, Simulation& sim);

}  // namespace hfdem
