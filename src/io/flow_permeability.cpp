#include "io/flow_permeability.hpp"

namespace hfdem {

namespace {
constexpr const char* kDefinition =
    "K_ij = mu/V sum_b (x_b - x_c)_i R_b^(j): boundary nodes b at p = (x - x_c)_j (unit gradient along j), "
    "R_b the rate injected at b, V the box volume (2-D: area; K per unit thickness); symmetrised (K + K^T)/2";

nlohmann::json principal_json(const PermeabilityTensor& t) {
  std::vector<double> values(t.principal.begin(), t.principal.begin() + t.dim);
  return {{"values", values}, {"directions_deg", t.directions_deg()}};
}
}  // namespace

nlohmann::json permeability_json(const PermeabilityTensor& t) {
  nlohmann::json j;
  j["tensor"] = t.rows();
  j["principal"] = principal_json(t);
  j["asymmetry"] = t.asymmetry;
  j["boundary_nodes"] = t.boundary_nodes;
  j["valid"] = t.valid;
  j["definition"] = kDefinition;
  return j;
}

nlohmann::json permeability_change_json(const PermeabilityTensor& initial, const PermeabilityTensor& final_state) {
  nlohmann::json j;
  j["initial"] = initial.rows();
  j["final"] = final_state.rows();
  j["principal_initial"] = principal_json(initial);
  j["principal_final"] = principal_json(final_state);
  j["asymmetry_initial"] = initial.asymmetry;
  j["asymmetry_final"] = final_state.asymmetry;
  j["boundary_nodes"] = final_state.boundary_nodes;
  j["valid"] = initial.valid && final_state.valid;
  j["definition"] = kDefinition;
  return j;
}

nlohmann::json stimulated_region_json(const StimulatedRegion& r) {
  nlohmann::json j;
  j["factor"] = r.factor;
  j["cell"] = r.cell;
  j["nodes"] = r.nodes;
  j[r.dim == 3 ? "volume" : "area"] = r.measure;
  const int d = r.dim;
  std::vector<double> lo{r.lo.x, r.lo.y}, hi{r.hi.x, r.hi.y};
  if (d == 3) lo.push_back(r.lo.z), hi.push_back(r.hi.z);
  j["extent"] = {{"lo", lo}, {"hi", hi}};
  return j;
}

}  // namespace hfdem
