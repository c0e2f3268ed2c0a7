#pragma once
#include <cstdint>
#include <cstring>
#include <ostream>
#include <vector>
// Output of a network-flow solve: nodes.csv, segments.csv, network.vtp (VTK
// XML PolyData, base64 binary, opens in ParaView) and flow_summary.json.
#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

#include "flow/boundary.hpp"
#include "flow/network.hpp"
#include "flow/network3d.hpp"
#include "flow/steady_flow.hpp"
#include "flow/transient.hpp"

namespace hfdem {

struct FlowCaseConfig;
struct FlowProblem;

// id,x,y,z,pressure,head,aperture,cluster,fixed,initial_aperture,sides,boundary_flow
void write_nodes_csv(std::ostream& os, const FlowNetwork& net, const FlowBoundary& bc, const FlowSolution& sol);
// id,node_a,node_b,length,aperture,conductance,flow,fracture (with_width, a
// 3-D pipe network: then also width,area).
void write_segments_csv(std::ostream& os, const FlowNetwork& net, const FlowSolution& sol, bool with_width = false);
// Points = nodes, lines = segments; PointData pressure, head, aperture,
// initial_aperture, cluster, fixed, sides; CellData flow, aperture, length,
// conductance, fracture (with_width: also width, area).
void write_network_vtp(std::ostream& os, const FlowNetwork& net, const FlowBoundary& bc, const FlowSolution& sol,
                       bool with_width = false);
nlohmann::json flow_summary(const FlowNetwork& net, const FlowSolution& sol);
// 3-D cases: the fractures clipped to the box as VTK XML PolyData polygons
// (fractures.vtp); CellData fracture (index), set, aperture (e0), area,
// isolated (1: no trace). Fractures outside the box are left out.
void write_fractures_vtp(std::ostream& os, const FractureSet& fractures, const DomainBox& box,
                         const Network3DReport& report);

// All four files into out_dir (which must exist); the summary also names the
// units and the wells.
void write_flow_outputs(const std::string& out_dir, const FlowCaseConfig& cfg, const FlowProblem& problem,
                        const FlowSolution& sol);
// A few lines: network size, clusters, solver, inflow/outflow and mass balance.
void print_flow_report(std::ostream& os, const FlowCaseConfig& cfg, const FlowProblem& problem,
                       const FlowSolution& sol, const std::string& out_dir);

// --- Transient runs -------------------------------------------------------

struct TransientRunStats {
  std::size_t steps = 0, solves = 0, switches = 0, factorizations = 0;
  double min_dt = 0.0, max_dt = 0.0;
  bool converged = true;    // every step's solve converged
  double stopped_at = 0.0;  // time of the first step that did not converge (when !converged)
};

// time,dt,well<k>_pressure,well<k>_rate,well<k>_volume,well<k>_state (per
// well),injected_volume,stored_volume,pore_volume,outflow_volume,balance_relative
void write_well_history_header(std::ostream& os, std::size_t wells);
// One row for the state after a step of length dt (0 for the initial state;
// the balance column is that step's relative imbalance).
void write_well_history_row(std::ostream& os, const TransientFlow& flow, double dt, double balance_relative);
// The end state as a FlowSolution for nodes.csv, segments.csv and network.vtp:
// pressures and heads, conductances, the segment flows and boundary flows at
// the end pressures (instantaneous rates), the last solve's report. `bc`
// receives the fixed nodes at the end (the sides and the wells held at a
// pressure).
FlowSolution transient_end_state(const FlowNetwork& net, const TransientFlow& flow, const FluidProperties& fluid,
                                 FlowBoundary& bc);
// flow_summary.json of a transient run ("mode": "transient").
nlohmann::json transient_summary(const FlowCaseConfig& cfg, const FlowProblem& problem, const TransientFlow& flow,
                                 const TransientRunStats& stats);
// nodes.csv, segments.csv, network.vtp (end state) and flow_summary.json into out_dir.
void write_transient_outputs(const std::string& out_dir, const FlowCaseConfig& cfg, const FlowProblem& problem,
                             const TransientFlow& flow, const TransientRunStats& stats);
void print_transient_report(std::ostream& os, const FlowCaseConfig& cfg, const FlowProblem& problem,
                            const TransientFlow& flow, const TransientRunStats& stats, const std::string& out_dir);

// RFC 4648 base64 (exposed for tests).
std::string base64_encode(const void* data, std::size_t bytes);

// One VTK XML DataArray in base64 binary: the UInt64 byte count and the
// data encoded together as one base64 stream (VTK's reader decodes it so
// when it reads a part of an array, e.g. the polys after the lines of a
// PolyData's cell data; encoding the two separately shifts such reads).
// `type` must name T's VTK type (Float64 for double, Int32, Int64, UInt8, ...).
template <class T>
void vtk_data_array(std::ostream& os, const char* type, const char* name, int components, const std::vector<T>& v) {
  const std::uint64_t bytes = v.size() * sizeof(T);
  std::string raw(sizeof bytes + bytes, '\0');
  std::memcpy(raw.data(), &bytes, sizeof bytes);
  if (bytes > 0) std::memcpy(raw.data() + sizeof bytes, v.data(), bytes);
  os << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << components
     << "\" format=\"binary\">\n          " << base64_encode(raw.data(), raw.size()) << "\n        </DataArray>\n";
}

}  // namespace hfdem
