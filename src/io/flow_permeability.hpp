#pragma once
// JSON of the effective permeability tensor (flow/permeability.hpp) and of
// the stimulated region (flow/stimulated_region.hpp), for summary.json and
// flow_summary.json. Tensors are row-major nested lists in the case's units
// of permeability (length^2; 2-D: per unit thickness, see permeability.hpp).
#include <nlohmann/json.hpp>

#include "flow/permeability.hpp"
#include "flow/stimulated_region.hpp"

namespace hfdem {

// {tensor, principal: {values, directions_deg}, asymmetry, boundary_nodes, valid}
nlohmann::json permeability_json(const PermeabilityTensor& t);
// summary.json's `permeability_tensor`: {initial, final, principal_final:
// {values, directions_deg}, asymmetry_initial, asymmetry_final, definition}.
nlohmann::json permeability_change_json(const PermeabilityTensor& initial, const PermeabilityTensor& final_state);
// {factor, cell, nodes, area | volume, extent: {lo, hi}}
nlohmann::json stimulated_region_json(const StimulatedRegion& r);

}  // namespace hfdem
