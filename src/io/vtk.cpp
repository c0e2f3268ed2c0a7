#include "io/vtk.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hfdem {

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    f << text;
    if (!f) throw std::runtime_error("error writing " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

namespace {
void open_grid(std::ostringstream& o, std::size_t npoints, std::size_t ncells) {
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
    << npoints << "\" NumberOfCells=\"" << ncells << "\">\n";
}
template <class F>
void scalar_array(std::ostringstream& o, const char* type, const char* name, std::size_t n, F value) {
  o << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) o << value(k) << (k % 8 == 7 ? '\n' : ' ');
  o << "\n</DataArray>\n";
}
template <class F>
void vector_array(std::ostringstream& o, const char* name, std::size_t n, F value) {
  o << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 v = value(k);
    o << v.x << ' ' << v.y << ' ' << v.z << '\n';
  }
  o << "</DataArray>\n";
}
void points(std::ostringstream& o, const std::vector<Vec3>& x) {
  o << "<Points>\n";
  vector_array(o, "Points", x.size(), [&](std::size_t k) { return x[k]; });
  o << "</Points>\n";
}
void cells(std::ostringstream& o, std::size_t ncells, int per_cell, int vtk_type,
           const std::vector<std::uint32_t>& conn) {
  o << "<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < conn.size(); ++k) o << conn[k] << (k % 16 == 15 ? '\n' : ' ');
  o << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < ncells; ++k) o << (k + 1) * static_cast<std::size_t>(per_cell) << (k % 16 == 15 ? '\n' : ' ');
  o << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < ncells; ++k) o << vtk_type << (k % 32 == 31 ? '\n' : ' ');
  o << "\n</DataArray>\n</Cells>\n";
}
void close_grid(std::ostringstream& o) { o << "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n"; }
}  // namespace

void write_particles_vtu(const std::string& path, const Simulation& sim) {
  const auto& p = sim.particles;
  const std::size_t n = p.size();
  std::vector<int> broken(n, 0);
  for (std::size_t k = 0; k < sim.bonds.size(); ++k)
    if (sim.bonds.status[k] != BondStatus::intact) {
      ++broken[sim.bonds.i[k]];
      ++broken[sim.bonds.j[k]];
    }
  std::ostringstream o;
  o.precision(10);
  open_grid(o, n, n);
  points(o, p.x);
  std::vector<std::uint32_t> conn(n);
  for (std::size_t k = 0; k < n; ++k) conn[k] = static_cast<std::uint32_t>(k);
  cells(o, n, 1, 1 /*VTK_VERTEX*/, conn);
  o << "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  scalar_array(o, "Int64", "id", n, [&](std::size_t k) { return p.id[k]; });
  scalar_array(o, "Float64", "radius", n, [&](std::size_t k) { return p.radius[k]; });
  vector_array(o, "displacement", n, [&](std::size_t k) { return p.displacement(k); });
  vector_array(o, "velocity", n, [&](std::size_t k) { return p.v[k]; });
  vector_array(o, "angular_velocity", n, [&](std::size_t k) { return p.w[k]; });
  vector_array(o, "force", n, [&](std::size_t k) { return p.f[k]; });
  vector_array(o, "fluid_force", n, [&](std::size_t k) { return p.f_ext[k]; });
  scalar_array(o, "Int32", "broken_bonds", n, [&](std::size_t k) { return broken[k]; });
  o << "</PointData>\n";
  close_grid(o);
  write_file_atomic(path, o.str());
}

void write_bonds_vtu(const std::string& path, const Simulation& sim) {
  const auto& p = sim.particles;
  const auto& b = sim.bonds;
  const std::size_t nb = b.size();
  std::ostringstream o;
  o.precision(10);
  open_grid(o, p.size(), nb);
  points(o, p.x);
  std::vector<std::uint32_t> conn(2 * nb);
  for (std::size_t k = 0; k < nb; ++k) {
    conn[2 * k] = b.i[k];
    conn[2 * k + 1] = b.j[k];
  }
  cells(o, nb, 2, 3 /*VTK_LINE*/, conn);
  o << "<CellData Scalars=\"status\">\n";
  // status: 0 intact, 1 broken in tension, 2 broken in shear
  scalar_array(o, "UInt8", "status", nb, [&](std::size_t k) { return static_cast<int>(b.status[k]); });
  scalar_array(o, "Float64", "normal_force", nb, [&](std::size_t k) { return b.state[k].fn; });
  scalar_array(o, "Float64", "shear_force", nb, [&](std::size_t k) { return norm(b.state[k].fs); });
  std::vector<double> tbreak(nb, -1);
  for (const auto& e : b.breaks) tbreak[e.bond] = e.time;
  scalar_array(o, "Float64", "break_time", nb, [&](std::size_t k) { return tbreak[k]; });
  o << "</CellData>\n";
  close_grid(o);
  write_file_atomic(path, o.str());
}

void PvdCollection::add(double time, const std::string& file_relative) {
  entries_.emplace_back(time, file_relative);
  std::ostringstream o;
  o.precision(12);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
  for (const auto& [t, f] : entries_) o << "<DataSet timestep=\"" << t << "\" file=\"" << f << "\"/>\n";
  o << "</Collection>\n</VTKFile>\n";
  write_file_atomic(path_, o.str());
}

}  // namespace hfdem
