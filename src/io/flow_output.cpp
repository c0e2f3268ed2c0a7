#include "io/flow_output.hpp"

#include "io/flow_permeability.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "io/flow_case.hpp"

namespace hfdem {

namespace {

static_assert(std::endian::native == std::endian::little, "network.vtp is written little-endian");

// Numbers with 15 significant digits; every NaN as "nan".
struct Num {
  double v;
};
std::ostream& operator<<(std::ostream& os, Num n) {
  if (std::isnan(n.v)) return os << "nan";
  return os << std::setprecision(15) << n.v;
}

// One inline binary DataArray: a UInt64 byte count, then the data, each
// base64-encoded on its own (VTK's layout for uncompressed binary data).
std::ofstream open_out(const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path);
  return f;
}

std::string sides_text(std::uint8_t s) {
  std::string out;
  for (BoundarySide b : {side_xmin, side_xmax, side_ymin, side_ymax, side_zmin, side_zmax})
    if (s & b) out += (out.empty() ? "" : "+") + std::string(side_name(b));
  return out;
}

// A well's position: [x, y] in 2-D, [x, y, z] in 3-D.
nlohmann::json position_json(const Vec3& p, bool three_d) {
  return three_d ? nlohmann::json{p.x, p.y, p.z} : nlohmann::json{p.x, p.y};
}

// The 3-D network's report for flow_summary.json.
void add_3d_summary(nlohmann::json& j, const FlowProblem& problem, const FlowCaseConfig& cfg) {
  const Network3DReport& r = problem.build3d;
  j["dimension"] = 3;
  j["fractures"] = cfg.fractures.fractures_3d().size();
  j["fractures_outside"] = r.fractures_outside;
  j["fractures_isolated"] = r.fractures_isolated;
  j["fractures_single_node"] = r.fractures_single;
  j["intersections"] = r.intersections;
  j["face_traces"] = r.face_traces;
  j["boundary_nodes"] = r.boundary_nodes;
  j["tips"] = r.tips;
}

// The first line of the report: the network's size.
std::string network_line(const FlowCaseConfig& cfg, const FlowProblem& problem) {
  std::ostringstream s;
  if (problem.three_d) {
    const Network3DReport& r = problem.build3d;
    s << "flow network (3-D pipes): " << problem.network.nodes.size() << " nodes (" << r.intersections
      << " intersection traces, " << r.face_traces << " face traces, " << r.boundary_nodes << " on the faces, "
      << r.tips << " tips), " << problem.network.segments.size() << " pipes; "
      << cfg.fractures.fractures_3d().size() << " fractures, " << r.fractures_isolated.size()
      << " isolated (no trace), " << r.fractures_single.size() << " with a single node\n";
    if (!r.fractures_isolated.empty()) {
      s << "isolated fractures (no intersection, no face; left out):";
      for (std::size_t k = 0; k < r.fractures_isolated.size() && k < 20; ++k) s << ' ' << r.fractures_isolated[k];
      if (r.fractures_isolated.size() > 20) s << " ...";
      s << "\n";
    }
    return s.str();
  }
  s << "flow network: " << problem.network.nodes.size() << " nodes (" << problem.build.intersections
    << " intersections, " << problem.build.boundary_nodes << " on the boundary, " << problem.build.tips
    << " tips), " << problem.network.segments.size() << " segments";
  return s.str();
}

}  // namespace

std::string base64_encode(const void* data, std::size_t bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes; i += 3) {
    const unsigned b0 = p[i], b1 = i + 1 < bytes ? p[i + 1] : 0u, b2 = i + 2 < bytes ? p[i + 2] : 0u;
    const unsigned w = (b0 << 16) | (b1 << 8) | b2;
    out += table[(w >> 18) & 63];
    out += table[(w >> 12) & 63];
    out += i + 1 < bytes ? table[(w >> 6) & 63] : '=';
    out += i + 2 < bytes ? table[w & 63] : '=';
  }
  return out;
}

void write_nodes_csv(std::ostream& os, const FlowNetwork& net, const FlowBoundary& bc, const FlowSolution& sol) {
  os << "id,x,y,z,pressure,head,aperture,cluster,fixed,initial_aperture,sides,boundary_flow\n";
  for (std::size_t i = 0; i < net.nodes.size(); ++i) {
    const FlowNode& n = net.nodes[i];
    os << i << ',' << Num{n.position.x} << ',' << Num{n.position.y} << ',' << Num{n.position.z} << ','
       << Num{sol.pressure[i]} << ',' << Num{sol.head[i]} << ',' << Num{n.aperture} << ',' << n.cluster << ','
       << (bc.is_fixed(i) ? 1 : 0) << ',' << Num{n.initial_aperture} << ',' << sides_text(n.sides) << ','
       << Num{sol.balance.boundary_flow[i]} << '\n';
  }
}

void write_segments_csv(std::ostream& os, const FlowNetwork& net, const FlowSolution& sol, bool with_width) {
  os << "id,node_a,node_b,length,aperture,conductance,flow,fracture" << (with_width ? ",width,area\n" : "\n");
  for (std::size_t s = 0; s < net.segments.size(); ++s) {
    const FlowSegment& g = net.segments[s];
    os << s << ',' << g.a << ',' << g.b << ',' << Num{g.length} << ',' << Num{net.segment_aperture(s)} << ','
       << Num{sol.conductance[s]} << ',' << Num{sol.balance.segment_flow[s]} << ',' << g.fracture;
    if (with_width) os << ',' << Num{g.width} << ',' << Num{g.fracture_area()};
    os << '\n';
  }
}

void write_network_vtp(std::ostream& os, const FlowNetwork& net, const FlowBoundary& bc, const FlowSolution& sol,
                       bool with_width) {
  const std::size_t n = net.nodes.size(), m = net.segments.size();
  std::vector<double> xyz, aperture(n), initial(n), seg_aperture(m), length(m), width(m), area(m);
  std::vector<std::int32_t> cluster(n), fixed(n), sides(n), fracture(m);
  std::vector<std::int64_t> connectivity, offsets;
  for (std::size_t i = 0; i < n; ++i) {
    const FlowNode& nd = net.nodes[i];
    xyz.insert(xyz.end(), {nd.position.x, nd.position.y, nd.position.z});
    aperture[i] = nd.aperture;
    initial[i] = nd.initial_aperture;
    cluster[i] = nd.cluster;
    fixed[i] = bc.is_fixed(i) ? 1 : 0;
    sides[i] = nd.sides;
  }
  for (std::size_t s = 0; s < m; ++s) {
    connectivity.insert(connectivity.end(), {net.segments[s].a, net.segments[s].b});
    offsets.push_back(static_cast<std::int64_t>(2 * (s + 1)));
    seg_aperture[s] = net.segment_aperture(s);
    length[s] = net.segments[s].length;
    width[s] = net.segments[s].width;
    area[s] = net.segments[s].fracture_area();
    fracture[s] = net.segments[s].fracture;
  }
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
     << "  <PolyData>\n"
     << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << m
     << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
     << "      <PointData Scalars=\"pressure\">\n";
  vtk_data_array(os, "Float64", "pressure", 1, sol.pressure);
  vtk_data_array(os, "Float64", "head", 1, sol.head);
  vtk_data_array(os, "Float64", "aperture", 1, aperture);
  vtk_data_array(os, "Float64", "initial_aperture", 1, initial);
  vtk_data_array(os, "Float64", "boundary_flow", 1, sol.balance.boundary_flow);
  vtk_data_array(os, "Int32", "cluster", 1, cluster);
  vtk_data_array(os, "Int32", "fixed", 1, fixed);
  vtk_data_array(os, "Int32", "sides", 1, sides);
  os << "      </PointData>\n      <CellData Scalars=\"flow\">\n";
  vtk_data_array(os, "Float64", "flow", 1, sol.balance.segment_flow);
  vtk_data_array(os, "Float64", "aperture", 1, seg_aperture);
  vtk_data_array(os, "Float64", "length", 1, length);
  vtk_data_array(os, "Float64", "conductance", 1, sol.conductance);
  vtk_data_array(os, "Int32", "fracture", 1, fracture);
  if (with_width) {
    vtk_data_array(os, "Float64", "width", 1, width);
    vtk_data_array(os, "Float64", "area", 1, area);
  }
  os << "      </CellData>\n      <Points>\n";
  vtk_data_array(os, "Float64", "Points", 3, xyz);
  os << "      </Points>\n      <Lines>\n";
  vtk_data_array(os, "Int64", "connectivity", 1, connectivity);
  vtk_data_array(os, "Int64", "offsets", 1, offsets);
  os << "      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

void write_fractures_vtp(std::ostream& os, const FractureSet& fractures, const DomainBox& box,
                         const Network3DReport& report) {
  std::vector<double> xyz, aperture, area;
  std::vector<std::int32_t> index, set, isolated;
  std::vector<std::int64_t> connectivity, offsets;
  const auto& f3 = fractures.fractures_3d();
  for (std::size_t f = 0; f < f3.size(); ++f) {
    const std::vector<Vec3> poly = clip_fracture_to_box(f3[f], box);
    if (poly.size() < 3) continue;
    for (const Vec3& p : poly) {
      connectivity.push_back(static_cast<std::int64_t>(xyz.size() / 3));
      xyz.insert(xyz.end(), {p.x, p.y, p.z});
    }
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    index.push_back(static_cast<std::int32_t>(f));
    set.push_back(f3[f].set);
    aperture.push_back(f3[f].aperture);
    area.push_back(fracture_area_in_box(f3[f], box));
    const auto& iso = report.fractures_isolated;
    isolated.push_back(std::find(iso.begin(), iso.end(), static_cast<int>(f)) != iso.end() ? 1 : 0);
  }
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
     << "  <PolyData>\n"
     << "    <Piece NumberOfPoints=\"" << xyz.size() / 3 << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
     << "NumberOfStrips=\"0\" NumberOfPolys=\"" << offsets.size() << "\">\n"
     << "      <CellData Scalars=\"aperture\">\n";
  vtk_data_array(os, "Int32", "fracture", 1, index);
  vtk_data_array(os, "Int32", "set", 1, set);
  vtk_data_array(os, "Float64", "aperture", 1, aperture);
  vtk_data_array(os, "Float64", "area", 1, area);
  vtk_data_array(os, "Int32", "isolated", 1, isolated);
  os << "      </CellData>\n      <Points>\n";
  vtk_data_array(os, "Float64", "Points", 3, xyz);
  os << "      </Points>\n      <Polys>\n";
  vtk_data_array(os, "Int64", "connectivity", 1, connectivity);
  vtk_data_array(os, "Int64", "offsets", 1, offsets);
  os << "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

nlohmann::json flow_summary(const FlowNetwork& net, const FlowSolution& sol) {
  const SolveReport& r = sol.report;
  const FlowBalance& b = sol.balance;
  nlohmann::json j;
  j["nodes"] = net.nodes.size();
  j["segments"] = net.segments.size();
  j["clusters"] = r.clusters;
  j["clusters_isolated"] = r.clusters_isolated;
  j["nodes_isolated"] = r.nodes_isolated;
  j["isolated_source"] = r.isolated_source;
  j["fixed_nodes"] = r.fixed_nodes;
  j["unknowns"] = r.unknowns;
  j["total_inflow"] = b.total_inflow;
  j["total_outflow"] = b.total_outflow;
  j["mass_balance_relative"] = b.mass_balance_relative;
  j["max_node_residual_relative"] = b.max_residual_relative;
  j["solver"] = r.solver;
  j["converged"] = r.converged;
  j["iterations"] = r.iterations;
  j["residual"] = r.residual;
  j["mean_aperture_ratio"] = sol.ratios.mean_aperture;
  j["permeability_ratio"] = sol.ratios.permeability;
  return j;
}

void write_flow_outputs(const std::string& out_dir, const FlowCaseConfig& cfg, const FlowProblem& problem,
                        const FlowSolution& sol) {
  const FlowNetwork& net = problem.network;
  {
    auto f = open_out(out_dir + "/nodes.csv");
    write_nodes_csv(f, net, problem.boundary, sol);
  }
  {
    auto f = open_out(out_dir + "/segments.csv");
    write_segments_csv(f, net, sol, problem.three_d);
  }
  {
    auto f = open_out(out_dir + "/network.vtp");
    write_network_vtp(f, net, problem.boundary, sol, problem.three_d);
  }
  nlohmann::json j = flow_summary(net, sol);
  j["permeability_tensor"] = permeability_json(network_permeability(net, {problem.three_d ? 3 : 2}));
  if (problem.three_d) {
    add_3d_summary(j, problem, cfg);
    auto f = open_out(out_dir + "/fractures.vtp");
    write_fractures_vtp(f, cfg.fractures, cfg.domain.box, problem.build3d);
  }
  j["units"] = cfg.units.name();
  j["case"] = cfg.case_file;
  nlohmann::json wells = nlohmann::json::array();
  for (std::size_t k = 0; k < cfg.flow.wells.size(); ++k) {
    const int node = problem.well_nodes[k];
    const WellSpec& w = cfg.flow.wells[k];
    const double rate = w.control == WellControl::rate ? w.value : sol.balance.boundary_flow[node];
    wells.push_back({{"node", node},
                     {"position", position_json(w.position, problem.three_d)},
                     {"distance_to_node", problem.well_distance[k]},
                     {"control", w.control == WellControl::rate ? "rate" : "pressure"},
                     {"pressure", sol.pressure[node]},
                     {"rate", rate}});
  }
  j["wells"] = wells;
  auto f = open_out(out_dir + "/flow_summary.json");
  f << j.dump(2) << '\n';
}

void write_well_history_header(std::ostream& os, std::size_t wells) {
  os << "time,dt";
  for (std::size_t k = 0; k < wells; ++k)
    os << ",well" << k << "_pressure,well" << k << "_rate,well" << k << "_volume,well" << k << "_state";
  os << ",injected_volume,stored_volume,pore_volume,outflow_volume,balance_relative\n";
}

void write_well_history_row(std::ostream& os, const TransientFlow& flow, double dt, double balance_relative) {
  os << Num{flow.time()} << ',' << Num{dt};
  for (std::size_t k = 0; k < flow.wells().size(); ++k)
    os << ',' << Num{flow.well_pressure(k)} << ',' << Num{flow.well_rate(k)} << ',' << Num{flow.well_volume(k)} << ','
       << well_state_name(flow.well_state(k));
  os << ',' << Num{flow.injected_volume()} << ',' << Num{flow.stored_volume()} << ',' << Num{flow.pore_volume_change()}
     << ',' << Num{flow.outflow_volume()} << ',' << Num{balance_relative} << '\n';
}

FlowSolution transient_end_state(const FlowNetwork& net, const TransientFlow& flow, const FluidProperties& fluid,
                                 FlowBoundary& bc) {
  bc = flow.boundary();
  for (std::size_t k = 0; k < flow.wells().size(); ++k) {
    const WellState st = flow.well_state(k);
    if (st == WellState::pressure || st == WellState::limited) bc.fix(flow.wells()[k].node, flow.well_pressure(k));
  }
  FlowSolution sol;
  sol.conductance = flow.conductance();
  sol.pressure = flow.pressure();
  sol.head.resize(sol.pressure.size());
  for (std::size_t i = 0; i < sol.pressure.size(); ++i) sol.head[i] = fluid.head(sol.pressure[i]);
  evaluate_balance(net, bc, sol.conductance, sol.pressure, sol.balance);
  sol.ratios = aperture_ratios(net);
  return sol;
}

nlohmann::json transient_summary(const FlowCaseConfig& cfg, const FlowProblem& problem, const TransientFlow& flow,
                                 const TransientRunStats& stats) {
  const TransientSettings& t = *cfg.transient;
  const ApertureRatios ratios = aperture_ratios(problem.network);
  nlohmann::json j;
  j["mode"] = "transient";
  j["nodes"] = problem.network.nodes.size();
  j["segments"] = problem.network.segments.size();
  j["fixed_nodes"] = flow.boundary().fixed_count();
  j["solver"] = flow.solver().name();
  j["scheme"] = t.scheme;
  j["compressibility"] = t.compressibility;
  j["end_time"] = t.end_time;
  j["time"] = flow.time();
  j["converged"] = stats.converged;
  if (!stats.converged) j["stopped_at"] = stats.stopped_at;
  j["steps"] = stats.steps;
  j["solves"] = stats.solves;
  j["well_switches"] = stats.switches;
  j["factorizations"] = stats.factorizations;
  j["min_dt"] = stats.min_dt;
  j["max_dt"] = stats.max_dt;
  j["injected_volume"] = flow.injected_volume();
  j["stored_volume"] = flow.stored_volume();
  j["pore_volume_change"] = flow.pore_volume_change();
  j["outflow_volume"] = flow.outflow_volume();
  j["cumulative_balance_relative"] = flow.cumulative_balance_relative();
  j["max_step_balance_relative"] = flow.max_step_balance_relative();
  j["mean_aperture_ratio"] = ratios.mean_aperture;
  j["permeability_ratio"] = ratios.permeability;
  j["units"] = cfg.units.name();
  j["case"] = cfg.case_file;
  nlohmann::json wells = nlohmann::json::array();
  for (std::size_t k = 0; k < cfg.flow.wells.size(); ++k) {
    const WellSpec& w = cfg.flow.wells[k];
    wells.push_back({{"node", problem.well_nodes[k]},
                     {"position", position_json(w.position, problem.three_d)},
                     {"distance_to_node", problem.well_distance[k]},
                     {"control", w.control == WellControl::rate ? "rate" : "pressure"},
                     {"state", well_state_name(flow.well_state(k))},
                     {"pressure", flow.well_pressure(k)},
                     {"rate", flow.well_rate(k)},
                     {"volume", flow.well_volume(k)},
                     {"peak_pressure", flow.well_peak_pressure(k)},
                     {"peak_time", flow.well_peak_time(k)}});
  }
  j["wells"] = wells;
  if (problem.three_d) add_3d_summary(j, problem, cfg);
  return j;
}

void write_transient_outputs(const std::string& out_dir, const FlowCaseConfig& cfg, const FlowProblem& problem,
                             const TransientFlow& flow, const TransientRunStats& stats) {
  const FlowNetwork& net = problem.network;
  FlowBoundary bc;
  const FlowSolution sol = transient_end_state(net, flow, cfg.fluid, bc);
  {
    auto f = open_out(out_dir + "/nodes.csv");
    write_nodes_csv(f, net, bc, sol);
  }
  {
    auto f = open_out(out_dir + "/segments.csv");
    write_segments_csv(f, net, sol, problem.three_d);
  }
  {
    auto f = open_out(out_dir + "/network.vtp");
    write_network_vtp(f, net, bc, sol, problem.three_d);
  }
  if (problem.three_d) {
    auto f = open_out(out_dir + "/fractures.vtp");
    write_fractures_vtp(f, cfg.fractures, cfg.domain.box, problem.build3d);
  }
  nlohmann::json j = transient_summary(cfg, problem, flow, stats);
  j["permeability_tensor"] = permeability_json(network_permeability(net, {problem.three_d ? 3 : 2}));
  auto f = open_out(out_dir + "/flow_summary.json");
  f << j.dump(2) << '\n';
}

void print_transient_report(std::ostream& os, const FlowCaseConfig& cfg, const FlowProblem& problem,
                            const TransientFlow& flow, const TransientRunStats& stats, const std::string& out_dir) {
  std::ostringstream s;
  s << std::setprecision(6);
  if (problem.three_d) s << network_line(cfg, problem) << "fixed nodes: " << flow.boundary().fixed_count() << "\n";
  else s << network_line(cfg, problem) << ", " << flow.boundary().fixed_count() << " fixed nodes\n";
  s << "transient (" << cfg.transient->scheme << ", " << flow.solver().name() << "): " << stats.steps
    << " steps to t = " << flow.time() << ", dt " << stats.min_dt << " .. " << stats.max_dt << ", " << stats.solves
    << " solves, " << stats.factorizations << " factorisations, " << stats.switches << " well switches"
    << (stats.converged ? "" : ", NOT CONVERGED (stopped)") << "\n";
  s << "volumes: injected " << flow.injected_volume() << ", stored " << flow.stored_volume() << ", pore change "
    << flow.pore_volume_change() << ", outflow " << flow.outflow_volume() << "; relative imbalance "
    << flow.cumulative_balance_relative() << " (max per step " << flow.max_step_balance_relative() << ")\n";
  if (flow.max_step_balance_relative() > 1e-10)
    s << "warning: a step's mass balance is off by more than 1e-10 relative (an inaccurate solve; try ldlt or "
         "a lower flow.tolerance)\n";
  for (std::size_t k = 0; k < cfg.flow.wells.size(); ++k)
    s << "well " << k << ": node " << problem.well_nodes[k] << ", " << well_state_name(flow.well_state(k))
      << ", pressure " << flow.well_pressure(k) << " (peak " << flow.well_peak_pressure(k) << " at t = "
      << flow.well_peak_time(k) << "), rate " << flow.well_rate(k) << ", volume " << flow.well_volume(k) << "\n";
  s << "wrote " << out_dir << "/{well_history.csv, nodes.csv, segments.csv, network.vtp, "
    << (problem.three_d ? "fractures.vtp, " : "") << "flow_summary.json}\n";
  os << s.str();
}

void print_flow_report(std::ostream& os, const FlowCaseConfig& cfg, const FlowProblem& problem,
                       const FlowSolution& sol, const std::string& out_dir) {
  const SolveReport& r = sol.report;
  const FlowBalance& b = sol.balance;
  std::ostringstream s;
  s << std::setprecision(6);
  s << network_line(cfg, problem) << (problem.three_d ? "" : "\n");
  s << "clusters: " << r.clusters << ", isolated (not solved): " << r.clusters_isolated << " with "
    << r.nodes_isolated << " nodes\n";
  s << "solver " << r.solver << ": " << r.unknowns << " unknowns, " << r.fixed_nodes << " fixed nodes, "
    << (r.converged ? "converged" : "NOT CONVERGED") << ", iterations " << r.iterations << ", residual "
    << r.residual << "\n";
  s << "mass balance: inflow " << b.total_inflow << ", outflow " << b.total_outflow << ", relative imbalance "
    << b.mass_balance_relative << ", max node residual " << b.max_residual_relative << "\n";
  for (std::size_t k = 0; k < cfg.flow.wells.size(); ++k) {
    const int node = problem.well_nodes[k];
    const double rate = cfg.flow.wells[k].control == WellControl::rate ? cfg.flow.wells[k].value
                                                                      : b.boundary_flow[node];
    s << "well " << k << ": node " << node << " (" << problem.well_distance[k] << " from its position), pressure "
      << sol.pressure[node] << ", rate " << rate << "\n";
  }
  if (r.isolated_source > 0) s << "warning: sources of total " << r.isolated_source << " lie in isolated clusters\n";
  s << "eq. 22: mean aperture ratio " << sol.ratios.mean_aperture << ", permeability ratio "
    << sol.ratios.permeability << "\n";
  s << "wrote " << out_dir << "/{nodes.csv, segments.csv, network.vtp, " << (problem.three_d ? "fractures.vtp, " : "")
    << "flow_summary.json}\n";
  os << s.str();
}

}  // namespace hfdem
