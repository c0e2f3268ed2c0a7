#include "flow/permeability.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "flow/boundary.hpp"

namespace hfdem {

std::vector<std::vector<double>> PermeabilityTensor::rows(bool symmetrised) const {
  const auto& m = symmetrised ? k : raw;
  std::vector<std::vector<double>> out(dim, std::vector<double>(dim));
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < dim; ++j) out[i][j] = m[i][j];
  return out;
}

std::vector<std::vector<double>> PermeabilityTensor::directions_deg() const {
  constexpr double deg = 180.0 / std::numbers::pi;
  std::vector<std::vector<double>> out;
  for (int m = 0; m < dim; ++m) {
    Vec3 d{direction[m][0], direction[m][1], direction[m][2]};
    if (dim == 2) {
      if (d.x < 0 || (d.x == 0 && d.y < 0)) d = d * -1.0;  // angle in (-90, 90]
      double a = std::atan2(d.y, d.x) * deg;
      if (a <= -90.0) a += 180.0;
      out.push_back({a});
    } else {
      if (d.z < 0) d = d * -1.0;
      const double h = std::hypot(d.x, d.y);
      out.push_back({h > 0 ? std::atan2(d.y, d.x) * deg : 0.0, std::atan2(d.z, h) * deg});
    }
  }
  return out;
}

void principal_axes(PermeabilityTensor& t) {
  const int d = t.dim;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) m(i, j) = t.k[i][j];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m.topLeftCorner(d, d));
  // Eigen sorts ascending; report descending.
  for (int r = 0; r < d; ++r) {
    const int c = d - 1 - r;
    t.principal[r] = es.eigenvalues()(c);
    t.direction[r] = {0, 0, 0};
    for (int i = 0; i < d; ++i) t.direction[r][i] = es.eigenvectors()(i, c);
  }
  for (int r = d; r < 3; ++r) t.principal[r] = 0, t.direction[r] = {0, 0, 0};
}

PermeabilityTensor network_permeability(const FlowNetwork& net, FlowSolver& solver,
                                        const PermeabilityOptions& options) {
  PermeabilityTensor t;
  const int d = options.dim == 3 ? 3 : 2;
  t.dim = d;
  const DomainBox& box = net.domain;
  const std::uint8_t mask = d == 3 ? std::uint8_t(sides_all_2d | side_zmin | side_zmax) : std::uint8_t(sides_all_2d);
  double volume = box.width() * box.height();
  if (d == 3) volume *= box.hi.z - box.lo.z;
  const Vec3 centre = (box.lo + box.hi) * 0.5;
  auto coord = [&](std::size_t i, int axis) {
    const Vec3 x = net.nodes[i].position - centre;
    return axis == 0 ? x.x : axis == 1 ? x.y : x.z;
  };

  std::vector<double> conductance;
  segment_conductances(net, CubicLaw{1.0, 1.0}, conductance);  // mu = 1, W = 1: K in length^2
  std::vector<std::size_t> boundary;
  for (std::size_t i = 0; i < net.nodes.size(); ++i)
    if (net.nodes[i].sides & mask) boundary.push_back(i);
  t.boundary_nodes = static_cast<int>(boundary.size());
  if (boundary.size() < 2 || !(volume > 0)) return t;

  bool ok = true;
  std::vector<double> pressure, injected(net.nodes.size());
  for (int j = 0; j < d; ++j) {
    FlowBoundary bc(net.nodes.size());
    for (std::size_t b : boundary) bc.fix(b, coord(b, j));
    pressure.clear();  // no warm start: each solve stands alone
    const SolveReport rep = solver.solve(net, bc, conductance, pressure);
    ok = ok && rep.converged;
    std::fill(injected.begin(), injected.end(), 0.0);
    for (std::size_t s = 0; s < net.segments.size(); ++s) {
      const FlowSegment& g = net.segments[s];
      const double pa = pressure[g.a], pb = pressure[g.b];
      if (!std::isfinite(pa) || !std::isfinite(pb) || conductance[s] == 0) continue;
      const double q = conductance[s] * (pa - pb);  // from a to b
      injected[g.a] += q;
      injected[g.b] -= q;
    }
    for (int i = 0; i < d; ++i) {
      double sum = 0;
      for (std::size_t b : boundary) sum += coord(b, i) * injected[b];
      t.raw[i][j] = sum / volume;
    }
  }
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) t.k[i][j] = 0.5 * (t.raw[i][j] + t.raw[j][i]);
  principal_axes(t);
  double scale = 0, asym = 0;
  for (int m = 0; m < d; ++m) scale = std::max(scale, std::abs(t.principal[m]));
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) asym = std::max(asym, std::abs(t.raw[i][j] - t.raw[j][i]));
  t.asymmetry = scale > 0 ? asym / scale : 0.0;
  t.valid = ok;
  return t;
}

PermeabilityTensor network_permeability(const FlowNetwork& net, const PermeabilityOptions& options) {
  auto solver = make_flow_solver("ldlt");
  return network_permeability(net, *solver, options);
}

PermeabilityTensor initial_network_permeability(const FlowNetwork& net, const PermeabilityOptions& options) {
  FlowNetwork initial = net;
  for (FlowNode& n : initial.nodes) n.aperture = n.initial_aperture;
  return network_permeability(initial, options);
}

}  // namespace hfdem
