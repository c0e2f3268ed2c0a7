#include "sim/simulation.hpp"

#include "core/parallel.hpp"
#include <cmath>

#include "core/error.hpp"

namespace hfdem {

namespace {


// Adds the interaction results to the particles' force and moment (gather:
// each particle sums its own entries in a fixed order; no atomics).
void add_interactions(Particles& p, const Incidence& inc, const std::vector<Vec3>& fj, const std::vector<Vec3>& mi,
                      const std::vector<Vec3>& mj) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    Vec3 F = p.f[i], M = p.m[i];
    for (std::uint32_t s = inc.start[i]; s < inc.start[i + 1]; ++s) {
      std::uint32_t e = inc.entry[s];
      std::uint32_t k = e >> 1;
      if (e & 1u) {
        F += fj[k];
        M += mj[k];
      } else {
        F -= fj[k];
        M += mi[k];
      }
    }
    p.f[i] = F;
    p.m[i] = M;
  }
}
}  // namespace

void Simulation::initialise() {
  contacts.rebuild(particles, neighbors, contact_params);
  bond_forces.resize(bonds, particles);
  walls.update_areas(particles);
  compute_accelerations();
}

void Simulation::interaction_forces(double dt, PhaseClock& clk) {
  contacts.compute(particles, dt);
  clk.tick(ph_contacts);
  compute_bond_forces(bonds, particles, dt, time, step_count, bond_forces);
  clk.tick(ph_bonds);
  gather();
  if (!walls.empty()) {
    walls.update_areas(particles);
    walls.apply(particles);
  }
  clk.tick(ph_walls);
}

void Simulation::compute_accelerations() {
  // dt = 0: no shear increment, the incremental laws keep their state.
  PhaseClock clk{timers, false};
  interaction_forces(0.0, clk);
  update_accelerations(particles, integrator);
}

TimeStepEstimate Simulation::critical_timestep() const {
  return estimate_critical_timestep(particles, bonds, bond_forces.incidence, contacts, walls, contact_params);
}

void Simulation::gather() {
  auto& p = particles;
  std::fill(p.f.begin(), p.f.end(), Vec3{});
  std::fill(p.m.begin(), p.m.end(), Vec3{});
  add_interactions(p, contacts.incidence, contacts.force_j, contacts.moment_i, contacts.moment_j);
  add_interactions(p, bond_forces.incidence, bond_forces.force_j, bond_forces.moment_i, bond_forces.moment_j);
}

void Simulation::step() {
  PhaseClock clk{timers, time_phases};
  const double dt = integrator.dt;
  verlet_first_half(particles, dt);
  walls.move(dt);
  time += dt;
  ++step_count;
  clk.tick(ph_positions);

  if (hook) hook->before_forces(*this);
  clk.tick(ph_coupling);

  if (neighbors.needs_rebuild(particles)) contacts.rebuild(particles, neighbors, contact_params);
  clk.tick(ph_neighbors);
  interaction_forces(dt, clk);

  std::ptrdiff_t bad = verlet_second_half(particles, integrator);
  walls.servo(dt);
  clk.tick(ph_velocities);
  if (bad >= 0) {
    const auto i = static_cast<std::size_t>(bad);
    bool finite = std::isfinite(norm(particles.v[i])) && std::isfinite(norm(particles.x[i]));
    throw PhysicsError(step_count, particles.id[i],
                       finite ? "moved more than its radius in one step; the time step is too large for the "
                                "stiffness (reduce time.dt or time.safety, or check the moduli)"
                              : "non-finite position or velocity (NaN); the time step is likely unstable "
                                "for the stiffness, or an input is not finite");
  }
}

void Simulation::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

}  // namespace hfdem
