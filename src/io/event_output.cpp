#include "io/event_output.hpp"

#include <cmath>
#include <sstream>

#include "io/vtk.hpp"

namespace hfdem {

namespace {
std::string events_csv(const EventCatalogue& ev) {
  std::ostringstream o;
  o.precision(12);
  o << "id,time,x,y,z,breaks,m0,mw,iso,dc,clvd,mode,energy,me\n";
  for (const auto& e : ev.events())
    o << e.id << "," << e.time << "," << e.centroid.x << "," << e.centroid.y << "," << e.centroid.z << ","
      << e.breaks << "," << e.parts.m0 << "," << e.magnitude << "," << e.parts.iso << "," << e.parts.dc << ","
      << e.parts.clvd << "," << e.parts.mode << "," << e.energy << "," << e.energy_magnitude << "\n";
  return o.str();
}

std::string events_vtp(const EventCatalogue& ev) {
  const auto& es = ev.events();
  std::ostringstream o;
  o.precision(12);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "<PolyData>\n<Piece NumberOfPoints=\"" << es.size() << "\" NumberOfVerts=\"" << es.size() << "\">\n<Points>\n"
    << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& e : es) o << e.centroid.x << " " << e.centroid.y << " " << e.centroid.z << "\n";
  o << "</DataArray>\n</Points>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < es.size(); ++k) o << k << "\n";
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < es.size(); ++k) o << k + 1 << "\n";
  o << "</DataArray>\n</Verts>\n<PointData Scalars=\"mw\">\n";
  auto column = [&](const char* name, auto get) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (const auto& e : es) {
      const double v = get(e);
      o << (std::isfinite(v) ? v : 0.0) << "\n";
    }
    o << "</DataArray>\n";
  };
  column("time", [](const SeismicEvent& e) { return e.time; });
  column("m0", [](const SeismicEvent& e) { return e.parts.m0; });
  column("mw", [](const SeismicEvent& e) { return e.magnitude; });
  column("breaks", [](const SeismicEvent& e) { return static_cast<double>(e.breaks); });
  column("iso", [](const SeismicEvent& e) { return e.parts.iso; });
  column("dc", [](const SeismicEvent& e) { return e.parts.dc; });
  column("clvd", [](const SeismicEvent& e) { return e.parts.clvd; });
  column("energy", [](const SeismicEvent& e) { return e.energy; });
  o << "</PointData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return o.str();
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

void write_event_outputs(const std::string& dir, const EventCatalogue& ev, const Simulation& sim,
                         const CaseConfig& c, nlohmann::json& j) {
  write_file_atomic(dir + "/events.csv", events_csv(ev));
  if (c.output.vtk) {
    write_file_atomic(dir + "/vtk/events.vtp", events_vtp(ev));
    PvdCollection pvd(dir + "/events.pvd");
    pvd.add(sim.time, "vtk/events.vtp");
  }
  std::vector<double> mags;
  for (const auto& e : ev.events()) mags.push_back(e.magnitude);
  const double dm = ev.config().magnitude_bin;
  const GutenbergRichter gr = b_value(mags, dm);
  nlohmann::json e;
  e["count"] = ev.events().size();
  e["b_value"] = gr.b;
  e["mc"] = finite_or_null(gr.mc);
  e["mw_max"] = finite_or_null(gr.m_max);
  e["magnitude_bin"] = dm;
  e["events_above_mc"] = gr.count;
  e["magnitude"] = ev.config().moment_si > 0 ? "moment magnitude Mw = 2/3 (log10 M0[N m] - 9.1)"
                                             : "relative magnitude 2/3 log10 M0 (case units, no reference scales)";
  e["window_distance"] = ev.window_length();
  e["shear_wave_speed"] = ev.shear_wave_speed();
  j["events"] = e;
  const auto h = break_orientation_histogram(sim);
  nlohmann::json d;
  d["orientation_histogram"] = h;
  d["orientation_bins_deg"] = 15;
  d["orientation_of"] = "broken-bond normal (centre to centre), angle from +x in the x-y plane modulo 180; bin k centred on 15 k deg";
  d["breaks"] = sim.bonds.breaks.size();
  j["damage"] = d;
}

}  // namespace hfdem
