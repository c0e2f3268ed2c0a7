#include "coupling/coupling.hpp"

#include "core/parallel.hpp"
#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace hfdem {

HydroCoupling::HydroCoupling(FlowNetwork network, FlowBoundary boundary, std::vector<int> well_nodes,
                             FluidProperties fluid, CubicLaw law, std::unique_ptr<FlowSolver> solver,
                             CouplingConfig cfg)
    : net_(std::move(network)), bc_(std::move(boundary)), wells_(std::move(well_nodes)), fluid_(fluid), law_(law),
      solver_(std::move(solver)), cfg_(cfg) {
  for (const auto& n : net_.nodes) node_pos_.push_back(n.position);
}

void HydroCoupling::start(Simulation& sim) {
  const auto& p = sim.particles;
  double dmean = 0;
  for (double r : p.radius) dmean += 2 * r;
  dmean /= static_cast<double>(std::max<std::size_t>(1, p.size()));
  double cell = cfg_.porosity_cell > 0 ? cfg_.porosity_cell : 4 * dmean;
  probe_ = std::make_unique<PorosityProbe>(node_pos_, cell);
  probe_->evaluate(p, phi0_);
  phi_ = phi0_;
  aperture_law_.resize(net_.nodes.size());
  for (std::size_t k = 0; k < net_.nodes.size(); ++k) {
    double e0 = net_.nodes[k].initial_aperture;
    // A cell with no solid (outside the rock) keeps its aperture.
    double phi0 = phi0_[k] > 0 ? phi0_[k] : 1.0;
    aperture_law_[k] = {e0, phi0, cfg_.aperture_min_factor * e0, cfg_.aperture_max_factor * e0};
  }
  solve();
  rebuild_stencils(sim);
  apply_fluid_forces(sim);
}

void HydroCoupling::update_apertures(const Simulation& sim) {
  probe_->evaluate(sim.particles, phi_);
  for (std::size_t k = 0; k < net_.nodes.size(); ++k) net_.nodes[k].aperture = aperture_law_[k].evaluate(phi_[k]);
}

void HydroCoupling::solve() {
  solve_steady_flow(net_, bc_, law_, fluid_, *solver_, sol_);
  ++solves_;
  if (!sol_.report.converged) throw PhysicsError(-1, -1, "the flow solve did not converge (" + sol_.report.solver + ")");
  worst_balance_ = std::max(worst_balance_, sol_.balance.mass_balance_relative);
}

void HydroCoupling::rebuild_stencils(const Simulation& sim) {
  valid_.assign(net_.nodes.size(), 0);
  for (std::size_t k = 0; k < net_.nodes.size(); ++k) valid_[k] = std::isfinite(sol_.pressure[k]) ? 1 : 0;
  double radius = cfg_.stencil_radius;
  if (radius <= 0) {
    double len = 0;
    for (const auto& s : net_.segments) len += s.length;
    radius = 1.5 * (net_.segments.empty() ? 1.0 : len / static_cast<double>(net_.segments.size()));
  }
  stencils_.build(sim.particles.x, node_pos_, valid_, radius);
  stencil_builds_at_ = sim.neighbors.builds();
}

void HydroCoupling::apply_fluid_forces(Simulation& sim) {
  auto& p = sim.particles;
  if (!cfg_.fluid_forces) return;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    p.f_ext[i] = stencils_.has(i) ? stencils_.gradient(i, sol_.pressure) * (-p.volume(i)) : Vec3{};
  }
}

void HydroCoupling::before_forces(Simulation& sim) {
  if (sim.step_count % cfg_.interval == 0) {
    update_apertures(sim);
    solve();
  }
  // Particles move little; refresh the stencils with the neighbour list.
  bool valid_changed = false;
  for (std::size_t k = 0; k < net_.nodes.size() && !valid_changed; ++k)
    valid_changed = (std::isfinite(sol_.pressure[k]) ? 1 : 0) != valid_[k];
  if (valid_changed || sim.neighbors.builds() != stencil_builds_at_) rebuild_stencils(sim);
  apply_fluid_forces(sim);
}

double HydroCoupling::injection_rate() const {
  double q = 0;
  for (int w : wells_) q += bc_.is_fixed(static_cast<std::size_t>(w)) ? sol_.balance.boundary_flow[static_cast<std::size_t>(w)]
                                                                     : bc_.source[static_cast<std::size_t>(w)];
  return q;
}

}  // namespace hfdem
