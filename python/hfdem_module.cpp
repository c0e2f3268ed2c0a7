// _hfdem: the compiled half of the Python module `hfdem` (python/hfdem/ is
// the other half). A thin face over api/ (Session, run_command,
// check_report): no run logic here. Arrays of the engine are NumPy views of
// its memory, kept alive by the Core object they came from. See docs/python.md.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "api/commands.hpp"
#include "api/flow_run.hpp"
#include "api/session.hpp"
#include "core/error.hpp"
#include "io/run_folder.hpp"

namespace py = pybind11;
using namespace hfdem;

namespace {

struct Core {
  std::unique_ptr<Session> s;
};

// A view of n items of T (k components each) at p, owned by `owner`.
template <class T>
py::array view(const T* p, std::size_t n, std::size_t k, py::handle owner, bool writable) {
  py::array a;
  if (k == 1)
    a = py::array_t<T>({static_cast<py::ssize_t>(n)}, {static_cast<py::ssize_t>(sizeof(T))}, p, owner);
  else
    a = py::array_t<T>({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(k)},
                       {static_cast<py::ssize_t>(k * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))}, p, owner);
  if (!writable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array vec3_view(const std::vector<Vec3>& v, py::handle owner, bool writable) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three packed doubles");
  return view(reinterpret_cast<const double*>(v.data()), v.size(), 3, owner, writable);
}

py::array particle_array(Core& c, const std::string& name, bool writable, py::handle owner) {
  Particles& p = c.s->sim().particles;
  if (name == "x") return vec3_view(p.x, owner, writable);
  if (name == "v") return vec3_view(p.v, owner, writable);
  if (name == "w") return vec3_view(p.w, owner, writable);
  if (name == "force") return vec3_view(p.f, owner, writable);
  if (name == "moment") return vec3_view(p.m, owner, writable);
  if (name == "f_ext") return vec3_view(p.f_ext, owner, writable);
  if (name == "x0") return vec3_view(p.x0, owner, writable);
  if (name == "radius") return view(p.radius.data(), p.radius.size(), 1, owner, writable);
  if (name == "mass") return view(p.mass.data(), p.mass.size(), 1, owner, writable);
  if (name == "fixed") return view(p.fixed.data(), p.fixed.size(), 1, owner, writable);  // FixFlags
  if (name == "id") return view(p.id.data(), p.id.size(), 1, owner, false);  // ids are never written
  throw py::key_error("no particle array '" + name + "'");
}

py::array bond_array(Core& c, const std::string& name, py::handle owner) {
  Simulation& sim = c.s->sim();
  const Bonds& b = sim.bonds;
  if (name == "i") return view(b.i.data(), b.i.size(), 1, owner, false);
  if (name == "j") return view(b.j.data(), b.j.size(), 1, owner, false);
  if (name == "status")
    return view(reinterpret_cast<const std::uint8_t*>(b.status.data()), b.status.size(), 1, owner, false);
  if (name == "force") return vec3_view(sim.bond_forces.force_j, owner, false);
  if (name == "moment_i") return vec3_view(sim.bond_forces.moment_i, owner, false);
  if (name == "moment_j") return vec3_view(sim.bond_forces.moment_j, owner, false);
  throw py::key_error("no bond array '" + name + "'");
}

const FlowNetwork* network_of(Core& c) {
  BuiltCase& b = c.s->built();
  if (b.coupling) return &b.coupling->network();
  if (b.lattice) return &b.lattice->network();
  return nullptr;
}

// Copies (the network's nodes are structs, not arrays).
py::dict network_dict(Core& c) {
  const FlowNetwork* net = network_of(c);
  if (!net) throw py::value_error("this case has no flow network (no 'fractures' or 'lattice_flow' section)");
  BuiltCase& b = c.s->built();
  const std::size_t n = net->nodes.size(), m = net->segments.size();
  py::array_t<double> pos({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  py::array_t<double> ap(static_cast<py::ssize_t>(n)), pr(static_cast<py::ssize_t>(n));
  py::array_t<std::int64_t> seg({static_cast<py::ssize_t>(m), py::ssize_t{2}});
  py::array_t<double> seg_ap(static_cast<py::ssize_t>(m));
  auto P = pos.mutable_unchecked<2>();
  auto A = ap.mutable_unchecked<1>();
  auto R = pr.mutable_unchecked<1>();
  const std::vector<double>& p = b.coupling ? b.coupling->solution().pressure : b.lattice->pressure();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& nd = net->nodes[k];
    P(k, 0) = nd.position.x;
    P(k, 1) = nd.position.y;
    P(k, 2) = nd.position.z;
    A(k) = nd.aperture;
    R(k) = k < p.size() ? p[k] : std::numeric_limits<double>::quiet_NaN();
  }
  auto S = seg.mutable_unchecked<2>();
  auto SA = seg_ap.mutable_unchecked<1>();
  for (std::size_t s = 0; s < m; ++s) {
    S(s, 0) = net->segments[s].a;
    S(s, 1) = net->segments[s].b;
    SA(s) = net->segment_aperture(s);
  }
  py::dict d;
  d["position"] = pos;
  d["aperture"] = ap;
  d["pressure"] = pr;
  d["segments"] = seg;
  d["segment_aperture"] = seg_ap;
  return d;
}

py::dict pores_dict(Core& c) {
  BuiltCase& b = c.s->built();
  if (!b.lattice) throw py::value_error("this case has no pore lattice (no 'lattice_flow' section)");
  const auto& pores = b.lattice->lattice().pores;
  const std::size_t n = pores.size();
  py::array_t<std::int64_t> ids({static_cast<py::ssize_t>(n), py::ssize_t{4}});
  py::array_t<double> pr(static_cast<py::ssize_t>(n));
  py::array_t<bool> wet(static_cast<py::ssize_t>(n));
  auto I = ids.mutable_unchecked<2>();
  auto R = pr.mutable_unchecked<1>();
  auto W = wet.mutable_unchecked<1>();
  // Pore k is node k of the lattice's network (coupling/lattice_flow.hpp).
  const auto& p = b.lattice->pressure();
  for (std::size_t k = 0; k < n; ++k) {
    for (int q = 0; q < 4; ++q) I(k, q) = pores[k].particle[static_cast<std::size_t>(q)];
    R(k) = p[k];
    W(k) = b.lattice->wet(k);
  }
  py::dict d;
  d["particles"] = ids;
  d["pressure"] = pr;
  d["wet"] = wet;
  return d;
}

// Steps with the GIL released, in chunks of about 50 ms, checking for
// Ctrl-C between chunks: a KeyboardInterrupt leaves the state at a step
// boundary. `until`: a time (NaN: none); n: steps (<= 0: to the plan's end).
std::int64_t drive(Core& c, std::int64_t n, double until, bool past_end) {
  std::int64_t taken = 0, chunk = 1;
  while (n <= 0 || taken < n) {
    const std::int64_t want = n > 0 ? std::min(chunk, n - taken) : chunk;
    const auto t0 = std::chrono::steady_clock::now();
    std::int64_t k = 0;
    {
      py::gil_scoped_release release;
      k = past_end ? c.s->step(want) : c.s->run(until, want);
    }
    taken += k;
    if (k < want) break;  // the run ended (or reached `until`)
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s < 0.025) chunk = std::min<std::int64_t>(chunk * 2, 1 << 20);
    else if (s > 0.1 && chunk > 1) chunk /= 2;
  }
  return taken;
}

}  // namespace

PYBIND11_MODULE(_hfdem, m) {
  m.doc() = "hfdem's engine (use the package `hfdem`, not this module)";
  m.attr("__version__") = HFDEM_VERSION;

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<PhysicsError> physics_error(m, "PhysicsError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object ex = py::reinterpret_borrow<py::object>(input_error.ptr())(e.what());
      ex.attr("key_path") = e.key_path();
      ex.attr("file") = e.mark().file;
      ex.attr("line") = e.mark().line;
      ex.attr("column") = e.mark().column;
      PyErr_SetObject(input_error.ptr(), ex.ptr());
    } catch (const PhysicsError& e) {
      physics_error(e.what());
    }
  });

  m.def("set_threads", &set_threads, py::arg("n"));
  m.def("check_report", &check_report, py::arg("path"), py::call_guard<py::gil_scoped_release>());
  m.def(
      "run_command",
      [](const std::string& path, const std::string& out, bool force, bool quiet, const std::string& restart) {
        int rc = 0;
        {
          py::gil_scoped_release release;
          rc = run_command(path, out, force, quiet, restart);
        }
        return py::make_tuple(rc, last_stop_signal());
      },
      py::arg("path"), py::arg("out") = "", py::arg("force") = false, py::arg("quiet") = false,
      py::arg("restart") = "");
  m.def(
      "flow_command",
      [](const std::string& path, const std::string& out, bool force) {
        py::gil_scoped_release release;
        RunFolder folder;
        return run_flow_command(path, out, [&] { folder = RunFolder::create(out, force); });
      },
      py::arg("path"), py::arg("out"), py::arg("force") = false);

  py::class_<Core>(m, "Core")
      .def_static("from_file", [](const std::string& p) { return Core{Session::from_file(p)}; },
                  py::call_guard<py::gil_scoped_release>())
      .def_static("from_text",
                  [](const std::string& y, const std::string& name) { return Core{Session::from_text(y, name)}; },
                  py::call_guard<py::gil_scoped_release>())
      .def("open_outputs", [](Core& c, const std::string& d, bool f) { c.s->open_outputs(d, f); })
      .def("restart_from", [](Core& c, const std::string& ck, const std::string& d) { c.s->restart_from(ck, d); })
      .def("step", [](Core& c, std::int64_t n) { return drive(c, n, std::numeric_limits<double>::quiet_NaN(), true); })
      .def("run", [](Core& c, double until, std::int64_t n) { return drive(c, n, until, false); })
      .def_property_readonly("time", [](Core& c) { return c.s->sim().time; })
      .def_property_readonly("step_count", [](Core& c) { return c.s->sim().step_count; })
      .def_property_readonly("dt", [](Core& c) { return c.s->sim().integrator.dt; })
      .def_property_readonly("ended", [](Core& c) { return c.s->ended(); })
      .def_property_readonly("planned_steps", [](Core& c) { return c.s->planned_steps(); })
      .def_property_readonly("stop_reason", [](Core& c) { return c.s->stop_reason(); })
      .def_property_readonly("name", [](Core& c) { return c.s->config().name; })
      .def_property_readonly("units", [](Core& c) { return c.s->config().units; })
      .def_property_readonly("describe", [](Core& c) { return describe(c.s->built()); })
      .def_property_readonly("warnings", [](Core& c) { return c.s->built().setup.warnings; })
      .def_property_readonly("has_network", [](Core& c) { return network_of(c) != nullptr; })
      .def_property_readonly("has_pores", [](Core& c) { return c.s->built().lattice != nullptr; })
      .def("series_columns",
           [](Core& c) {
             py::list out;
             for (const auto& col : c.s->columns()) out.append(py::make_tuple(col.name, c.s->unit_label(col)));
             return out;
           })
      .def("series_rows",
           [](Core& c) {
             const auto& rows = c.s->rows();
             const std::size_t w = c.s->columns().size();
             py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(w)});
             auto A = a.mutable_unchecked<2>();
             for (std::size_t r = 0; r < rows.size(); ++r)
               for (std::size_t k = 0; k < w; ++k) A(r, k) = k < rows[r].size() ? rows[r][k] : 0.0;
             return a;
           })
      .def("particle_array",
           [](py::object self, const std::string& name, bool writable) {
             return particle_array(self.cast<Core&>(), name, writable, self);
           },
           py::arg("name"), py::arg("writable") = false)
      .def("bond_array",
           [](py::object self, const std::string& name) { return bond_array(self.cast<Core&>(), name, self); })
      .def("particle_count", [](Core& c) { return c.s->sim().particles.size(); })
      .def("bond_count", [](Core& c) { return c.s->sim().bonds.size(); })
      .def("network", &network_dict)
      .def("pores", &pores_dict)
      .def("write_outputs", [](Core& c, const std::string& d, bool f) { c.s->write_outputs(d, f); })
      .def("checkpoint", [](Core& c, const std::string& p) { c.s->checkpoint(p); });
}
