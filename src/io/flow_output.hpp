#pragma once
// Output of a network-flow solve: nodes.csv, segments.csv, network.vtp (VTK
// XML PolyData, base64 binary, opens in ParaView) and flow_summary.json.
#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

#include "flow/boundary.hpp"
#include "flow/network.hpp"
#include "flow/steady_flow.hpp"

namespace hfdem {

struct FlowCaseConfig;
struct FlowProblem;

// id,x,y,z,pressure,head,aperture,cluster,fixed,initial_aperture,sides,boundary_flow
void write_nodes_csv(std::ostream& os, const FlowNetwork& net, const FlowBoundary& bc, const FlowSolution& sol);
// id,node_a,node_b,length,aperture,conductance,flow,fracture
void write_segments_csv(std::ostream& os, const FlowNetwork& net, const FlowSolution& sol);
// Points = nodes, lines = segments; PointData pressure, head, aperture,
// initial_aperture, cluster, fixed, sides; CellData flow, aperture, length,
// conductance, fracture.
void write_network_vtp(std::ostream& os, const FlowNetwork& net, const FlowBoundary& bc, const FlowSolution& sol);
nlohmann::json flow_summary(const FlowNetwork& net, const FlowSolution& sol);

// All four files into out_dir (which must exist); the summary also names the
// units and the wells.
void write_flow_outputs(const std::string& out_dir, const FlowCaseConfig& cfg, const FlowProblem& problem,
                        const FlowSolution& sol);
// A few lines: network size, clusters, solver, inflow/outflow and mass balance.
void print_flow_report(std::ostream& os, const FlowCaseConfig& cfg, const FlowProblem& problem,
                       const FlowSolution& sol, const std::string& out_dir);

// RFC 4648 base64 (exposed for tests).
std::string base64_encode(const void* data, std::size_t bytes);

}  // namespace hfdem
