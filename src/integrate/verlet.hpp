#pragma once
// Velocity Verlet (paper eqs. 16-18) for translation and rotation, with
// local non-viscous damping (eq. 1) per degree of freedom:
//   x(t+dt)   = x + v dt + a dt^2/2           (first_half: v_half = v + a dt/2, x += v_half dt)
//   F(t+dt)   from x(t+dt) (and v_half for the incremental shear laws)
//   F_d,k     = -alpha |F_k| sign(v_half,k)   (each component k; gravity is part of F)
//   a(t+dt)   = (F + F_d)/m
//   v(t+dt)   = v_half + a(t+dt) dt/2          (second_half)
// Spheres and discs have isotropic inertia, so omega' = M/I.
#include "particles/particles.hpp"

namespace hfdem {

struct IntegratorParams {
  double dt = 0;
  double damping = 0.7;  // alpha
  Vec3 gravity;
};

void verlet_first_half(Particles& p, double dt);
// Adds gravity and damping to p.f / p.m, then finishes the step.
// Returns the index of the first particle that moved more than its radius
// in this step or holds a non-finite value, or -1.
std::ptrdiff_t verlet_second_half(Particles& p, const IntegratorParams& ip);

// a = (F + F_d)/m and alpha = (M + M_d)/I from the current forces, without
// touching the velocities (the initial state of a run).
void update_accelerations(Particles& p, const IntegratorParams& ip);

// Local damping of one component (eq. 1).
inline double damped(double f, double v, double alpha) {
  return f - alpha * std::abs(f) * (v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0));
}

}  // namespace hfdem
