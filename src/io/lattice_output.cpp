#include "io/lattice_output.hpp"

#include "io/flow_output.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace hfdem {

void write_lattice_vtp(std::ostream& os, const LatticeFlow& flow, const Simulation& sim) {
  const Particles& p = sim.particles;
  const PoreLattice& lat = flow.lattice();
  std::int64_t top = 0;
  for (std::int64_t id : p.id) top = std::max(top, id);
  std::vector<std::int64_t> index(static_cast<std::size_t>(top + 1), 0);
  for (std::size_t i = 0; i < p.size(); ++i) index[static_cast<std::size_t>(p.id[i])] = static_cast<std::int64_t>(i);
  auto I = [&](std::int64_t id) { return index[static_cast<std::size_t>(id)]; };

  std::vector<double> xyz;
  xyz.reserve(3 * p.size());
  for (std::size_t i = 0; i < p.size(); ++i) xyz.insert(xyz.end(), {p.x[i].x, p.x[i].y, p.x[i].z});
  std::vector<std::int64_t> line_conn, line_off, poly_conn, poly_off;
  std::vector<double> pressure, aperture, gap, volume;
  std::vector<std::int32_t> wet, kind, node, broken;
  for (std::size_t e = 0; e < lat.edges.size(); ++e) {
    const std::uint8_t k = flow.edge_kind_now(e, sim);
    if (k < 2) continue;
    line_conn.insert(line_conn.end(), {I(lat.edges[e].a), I(lat.edges[e].b)});
    line_off.push_back(static_cast<std::int64_t>(line_conn.size()));
    aperture.push_back(flow.edge_aperture(e));
    gap.push_back(flow.edge_gap(e));
    kind.push_back(k);
    broken.push_back(k == 2 ? 1 : 0);
    pressure.push_back(std::nan(""));
    wet.push_back(-1);
    node.push_back(-1);
    volume.push_back(std::nan(""));
  }
  const std::size_t lines = line_off.size();
  const int nc = lat.corners();
  for (std::size_t k = 0; k < lat.pores.size(); ++k) {
    for (int v = 0; v < nc; ++v) poly_conn.push_back(I(lat.pores[k].particle[static_cast<std::size_t>(v)]));
    poly_off.push_back(static_cast<std::int64_t>(poly_conn.size()));
    const auto n = static_cast<std::size_t>(flow.node_of_pore(k));
    pressure.push_back(flow.pressure()[n]);
    wet.push_back(flow.wet(n) ? 1 : 0);
    node.push_back(static_cast<std::int32_t>(n));
    volume.push_back(flow.pore_volume(k));
    aperture.push_back(std::nan(""));
    gap.push_back(std::nan(""));
    kind.push_back(0);
    broken.push_back(0);
  }
  auto cell_data = [&] {
    vtk_data_array(os, "Float64", "pressure", 1, pressure);
    vtk_data_array(os, "Int32", "wet", 1, wet);
    vtk_data_array(os, "Float64", "pore_volume", 1, volume);
    vtk_data_array(os, "Int32", "node", 1, node);
    vtk_data_array(os, "Float64", "aperture", 1, aperture);
    vtk_data_array(os, "Float64", "gap", 1, gap);
    vtk_data_array(os, "Int32", "kind", 1, kind);
    vtk_data_array(os, "Int32", "broken", 1, broken);
  };
  if (lat.dim == Dim::three) {  // UnstructuredGrid: crack lines (VTK_LINE), then tetrahedra (VTK_TETRA)
    std::vector<std::int64_t> conn = line_conn, off = line_off;
    for (std::int64_t c : poly_conn) conn.push_back(c);
    for (std::int64_t o : poly_off) off.push_back(o + static_cast<std::int64_t>(line_conn.size()));
    std::vector<std::uint8_t> types(lines, 3);
    types.resize(lines + lat.pores.size(), 10);
    os << "<?xml version=\"1.0\"?>\n"
       << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
       << "  <UnstructuredGrid>\n"
       << "    <Piece NumberOfPoints=\"" << p.size() << "\" NumberOfCells=\"" << lines + lat.pores.size() << "\">\n"
       << "      <CellData Scalars=\"pressure\">\n";
    cell_data();
    os << "      </CellData>\n      <Points>\n";
    vtk_data_array(os, "Float64", "Points", 3, xyz);
    os << "      </Points>\n      <Cells>\n";
    vtk_data_array(os, "Int64", "connectivity", 1, conn);
    vtk_data_array(os, "Int64", "offsets", 1, off);
    vtk_data_array(os, "UInt8", "types", 1, types);
    os << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    return;
  }
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
     << "  <PolyData>\n"
     << "    <Piece NumberOfPoints=\"" << p.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << lines
     << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << lat.pores.size() << "\">\n"
     << "      <CellData Scalars=\"pressure\">\n";
  cell_data();
  os << "      </CellData>\n      <Points>\n";
  vtk_data_array(os, "Float64", "Points", 3, xyz);
  os << "      </Points>\n      <Lines>\n";
  vtk_data_array(os, "Int64", "connectivity", 1, line_conn);
  vtk_data_array(os, "Int64", "offsets", 1, line_off);
  os << "      </Lines>\n      <Polys>\n";
  vtk_data_array(os, "Int64", "connectivity", 1, poly_conn);
  vtk_data_array(os, "Int64", "offsets", 1, poly_off);
  os << "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

}  // namespace hfdem
