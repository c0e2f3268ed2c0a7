#pragma once
// The permeability outputs of a coupled run (issue 17): summary.json
// `permeability_tensor` (the network's tensor at the start, with the initial
// apertures, and now) and `stimulated_region`, and the optional series
// columns k_xx, k_yy, k_xy (coupling.permeability_series).
#include <vector>

#include <nlohmann/json.hpp>

#include "coupling/coupling.hpp"
#include "sim/runner.hpp"

namespace hfdem {

// Adds "permeability_tensor" and "stimulated_region" to j.
void add_coupled_permeability(nlohmann::json& j, const HydroCoupling& c);
// Columns and values of the series when c.config().permeability_series.
void permeability_series_columns(const HydroCoupling& c, std::vector<SeriesColumn>& cols);
void permeability_series_values(const HydroCoupling& c, std::vector<double>& row);

}  // namespace hfdem
