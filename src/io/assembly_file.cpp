#include "io/assembly_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "core/error.hpp"
#include "io/vtk.hpp"

namespace hfdem {

namespace {

std::string hex(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw InputError("", {path, 0, 0}, "cannot open the assembly file");
  }
  // The next non-comment line, split into words.
  std::vector<std::string> next(const char* what) {
    std::string s;
    while (std::getline(in_, s)) {
      ++line_;
      if (s.empty() || s[0] == '#') continue;
      std::istringstream ss(s);
      std::vector<std::string> w;
      for (std::string t; ss >> t;) w.push_back(t);
      if (!w.empty()) return w;
    }
    fail(std::string("the file ends before ") + what);
  }
  [[noreturn]] void fail(const std::string& msg) const { throw InputError("", {path_, line_, 1}, msg); }
  double number(const std::string& t) const {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) fail("'" + t + "' is not a finite number");
    return v;
  }
  long long integer(const std::string& t) const {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (end == t.c_str() || *end != '\0' || errno == ERANGE || v < 0) fail("'" + t + "' is not an integer >= 0");
    return v;
  }
  void expect(const std::vector<std::string>& w, std::size_t n, const char* what) const {
    if (w.size() != n) fail(std::string("expected ") + what);
  }

 private:
  std::string path_;
  std::ifstream in_;
  int line_ = 0;
};

}  // namespace

void write_assembly(const std::string& path, const BondedAssembly& a) {
  std::ostringstream o;
  o << "hfdem-assembly 1\n# numbers are C99 hex floats (%a); docs/case-file.md, \"Assembly file\"\n";
  o << "dim " << (a.dim == Dim::two ? 2 : 3) << "\n";
  o << "box " << hex(a.lo.x) << " " << hex(a.lo.y) << " " << hex(a.lo.z) << " " << hex(a.hi.x) << " " << hex(a.hi.y)
    << " " << hex(a.hi.z) << "\n";
  o << "particles " << a.s.size() << "\n";
  for (std::size_t k = 0; k < a.s.size(); ++k)
    o << a.id[k] << " " << hex(a.s[k].x.x) << " " << hex(a.s[k].x.y) << " " << hex(a.s[k].x.z) << " "
      << hex(a.s[k].r) << "\n";
  o << "bonds " << a.bi.size() << "\n";
  for (std::size_t b = 0; b < a.bi.size(); ++b)
    o << a.id[a.bi[b]] << " " << a.id[a.bj[b]] << " " << hex(a.length[b]) << "\n";
  o << "end\n";
  write_file_atomic(path, o.str());
}

BondedAssembly read_assembly(const std::string& path) {
  LineReader in(path);
  BondedAssembly a;
  auto w = in.next("the header");
  if (w.size() != 2 || w[0] != "hfdem-assembly" || w[1] != "1") in.fail("expected the header 'hfdem-assembly 1'");
  w = in.next("'dim'");
  if (w.size() != 2 || w[0] != "dim" || (w[1] != "2" && w[1] != "3")) in.fail("expected 'dim 2' or 'dim 3'");
  a.dim = w[1] == "2" ? Dim::two : Dim::three;
  w = in.next("'box'");
  if (w.size() != 7 || w[0] != "box") in.fail("expected 'box lo_x lo_y lo_z hi_x hi_y hi_z'");
  for (int c = 0; c < 3; ++c) {
    a.lo[c] = in.number(w[1 + c]);
    a.hi[c] = in.number(w[4 + c]);
  }
  w = in.next("'particles'");
  if (w.size() != 2 || w[0] != "particles") in.fail("expected 'particles N'");
  const long long n = in.integer(w[1]);
  if (n < 1 || n > 10000000) in.fail("the particle count must be in [1, 1e7]");
  std::unordered_map<long long, std::uint32_t> index;
  for (long long k = 0; k < n; ++k) {
    w = in.next("all particles are listed");
    in.expect(w, 5, "'id x y z radius'");
    const long long id = in.integer(w[0]);
    if (!index.emplace(id, static_cast<std::uint32_t>(k)).second) in.fail("particle id " + w[0] + " appears twice");
    Sphere s{{in.number(w[1]), in.number(w[2]), in.number(w[3])}, in.number(w[4])};
    if (!(s.r > 0)) in.fail("the radius must be > 0");
    if (a.dim == Dim::two && s.x.z != 0) in.fail("a 2-D assembly has z = 0");
    a.id.push_back(id);
    a.s.push_back(s);
  }
  w = in.next("'bonds'");
  if (w.size() != 2 || w[0] != "bonds") in.fail("expected 'bonds M'");
  const long long m = in.integer(w[1]);
  for (long long b = 0; b < m; ++b) {
    w = in.next("all bonds are listed");
    in.expect(w, 3, "'id_i id_j length'");
    auto i = index.find(in.integer(w[0])), j = index.find(in.integer(w[1]));
    if (i == index.end() || j == index.end()) in.fail("the bond names a particle id that is not listed");
    if (i->second == j->second) in.fail("a bond joins a particle to itself");
    const double L = in.number(w[2]);
    if (!(L > 0)) in.fail("the bond length must be > 0");
    a.bi.push_back(i->second);
    a.bj.push_back(j->second);
    a.length.push_back(L);
  }
  w = in.next("'end'");
  if (w.size() != 1 || w[0] != "end") in.fail("expected 'end'");
  return a;
}

BondedAssembly read_assembly_for_case(const CaseNode& n, const std::string& key, Dim expected, std::string* resolved) {
  std::filesystem::path f = n.string(key);
  const std::string case_file = n.mark().file;
  if (f.is_relative() && !case_file.empty()) f = std::filesystem::path(case_file).parent_path() / f;
  if (resolved) *resolved = std::filesystem::absolute(f).lexically_normal().string();
  BondedAssembly a;
  try {
    a = read_assembly(f.string());
  } catch (const InputError& e) {
    n.fail_key(key, e.what());
  }
  if (a.dim != expected)
    n.fail_key(key, f.string() + " holds a " + std::string(a.dim == Dim::two ? "2" : "3") +
                        "-D assembly; the case's dimension differs");
  return a;
}

void write_assembly_vtu(const std::string& path, const BondedAssembly& a) {
  std::ostringstream o;
  o.precision(17);
  const std::size_t n = a.s.size(), m = a.bi.size();
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "<UnstructuredGrid><Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n + m << "\">\n"
    << "<PointData Scalars=\"radius\"><DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (const auto& s : a.s) o << s.r << "\n";
  o << "</DataArray><DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">\n";
  for (auto id : a.id) o << id << "\n";
  o << "</DataArray></PointData>\n<CellData><DataArray type=\"Float64\" Name=\"bond_length\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) o << "0\n";
  for (double L : a.length) o << L << "\n";
  o << "</DataArray></CellData>\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& s : a.s) o << s.x.x << " " << s.x.y << " " << s.x.z << "\n";
  o << "</DataArray></Points>\n<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) o << k << "\n";
  for (std::size_t b = 0; b < m; ++b) o << a.bi[b] << " " << a.bj[b] << "\n";
  o << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 1; k <= n; ++k) o << k << "\n";
  for (std::size_t b = 1; b <= m; ++b) o << n + 2 * b << "\n";
  o << "</DataArray><DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) o << "1\n";   // VTK_VERTEX
  for (std::size_t b = 0; b < m; ++b) o << "3\n";   // VTK_LINE
  o << "</DataArray></Cells>\n</Piece></UnstructuredGrid>\n</VTKFile>\n";
  write_file_atomic(path, o.str());
}

}  // namespace hfdem
