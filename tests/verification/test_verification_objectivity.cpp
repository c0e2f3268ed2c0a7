// Objectivity of the incremental laws (issue 11, defect 1): a pair carried
// in rigid rotation keeps its forces and moments fixed in the rotating
// frame. The shear force, bending moment and shear displacement are
// history vectors in the contact plane; they must turn with the pair, by
// the tilt of the normal and by the spin about it (pair_kinematics.hpp,
// PlaneTurn).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "verification_util.hpp"

using namespace hfdem;
using hfdem::verif::report_value;

namespace {

Vec3 unit(const Vec3& v) { return v / norm(v); }

// Rodrigues: R(a, theta) v, a unit.
Vec3 rotate(const Vec3& a, double theta, const Vec3& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return v * c + cross(a, v) * s + a * (dot(a, v) * (1 - c));
}

struct Frame {
  std::vector<Vec3> f, m;  // gathered force and moment of each particle
  Vec3 fs, ms, us;         // bond state (history vectors)
  double fn = 0, mn = 0;
  Vec3 cfs;                // contact shear history
};

Frame frame_of(const Simulation& s) {
  Frame r;
  r.f = s.particles.f;
  r.m = s.particles.m;
  const BondState& b = s.bonds.state[0];
  r.fs = b.fs;
  r.ms = b.ms;
  r.us = b.us;
  r.fn = b.fn;
  r.mn = b.mn;
  r.cfs = s.contacts.fs.at(0);
  return r;
}

// Largest |R^T v(t) - v(0)| / |v(0)| over the vectors of a frame.
double frame_error(const Frame& now, const Frame& start, const Vec3& a, double theta) {
  double e = 0;
  auto cmp = [&](const Vec3& v, const Vec3& v0) {
    if (norm(v0) == 0) return;
    e = std::max(e, norm(rotate(a, -theta, v) - v0) / norm(v0));
  };
  for (std::size_t i = 0; i < now.f.size(); ++i) {
    cmp(now.f[i], start.f[i]);
    cmp(now.m[i], start.m[i]);
  }
  cmp(now.fs, start.fs);
  cmp(now.ms, start.ms);
  cmp(now.us, start.us);
  cmp(now.cfs, start.cfs);
  e = std::max(e, std::abs(now.fn - start.fn) / std::abs(start.fn));
  if (start.mn != 0) e = std::max(e, std::abs(now.mn - start.mn) / std::abs(start.mn));
  return e;
}

// Two pairs far apart, every particle fix_all (each keeps the velocity and
// spin it is given): particles 0-1 bonded across a gap (R = 0.45, L0 = 1,
// stretched by 1e-3), particles 2-3 in contact without a bond (R = 0.5,
// overlap 1e-3, friction 0.5). Both pairs lie along the same direction n0.
// Loading: 40 steps of prescribed spins at fixed centres give the bond a
// shear force (equal tangential spins), a bending moment (opposite
// tangential spins) and, in 3-D, a twist (opposite normal spins); the
// contact gets a shear force (equal tangential spins) at 0.35 of its
// Coulomb limit. Then every pair is carried in rigid rotation about an
// axis a through its midpoint at rate Omega: before each step the centres
// are placed so that the step's drift x += v dt lands on the rotated
// position, and v = Omega a x (x - c), w = Omega a are the rigid body's
// velocities at that position. Then the contact velocity of each pair
// vanishes to round-off (v_j - v_i = Omega a x d = -w x (c_j - c_i)), the
// relative spin is zero, the centre distance is fixed: nothing loads the
// springs, and the pair's force and moment, seen from the rotating frame,
// must stay what they were (the normal force and twist as scalars, every
// vector turned by R(a, Omega t)).
struct RigidRun {
  double max_err = 0;
  double turned = 0;  // total angle
};

RigidRun rigid_rotation(Dim dim, const Vec3& n0, const Vec3& axis_in, double omega_dt, int steps) {
  const bool three = dim == Dim::three;
  Simulation s;
  s.particles.dim = dim;
  const double Lb = 1.0, Rb = 0.45, Rc = 0.5, U = 1e-3;
  const Vec3 cb{0, 0, 0}, cc{0, 10, 0};  // pair midpoints
  const double db = Lb * (1 + 1e-3), dc = 2 * Rc - U;
  s.particles.add(0, cb - n0 * (db / 2), Rb, 1.0, 1.0, 0.5);
  s.particles.add(1, cb + n0 * (db / 2), Rb, 1.0, 1.0, 0.5);
  s.particles.add(2, cc - n0 * (dc / 2), Rc, 1.0, 1.0, 0.5);
  s.particles.add(3, cc + n0 * (dc / 2), Rc, 1.0, 1.0, 0.5);
  for (auto& f : s.particles.fixed) f = fix_all;
  const BondSection sec = verif::closed_form_section(dim, 0.8 * Rb);
  s.bonds.add(0, 1, 1.3, 0.52, Lb, sec, BondLimits{BreakCriterion::strain, 1e300, 1e300});
  s.neighbors = NeighborSearch(0.02);
  s.integrator.damping = 0;
  s.initialise();
  EXPECT_EQ(s.contacts.size(), 1u);  // the contacting pair only (the bond's gap exceeds the skin)
  const double dt = 1e-2;
  s.integrator.dt = dt;
  // Loading: tangents t1, t2 of n0.
  const Vec3 t1 = unit(tangential(three ? Vec3{0.3, -0.2, 1} : Vec3{-n0.y, n0.x, 0}, n0));
  const Vec3 t2 = cross(n0, t1);
  auto& p = s.particles;
  const double ws = 5e-6 / dt;  // relative tangential slip ~ ws d dt per step
  if (three) {
    p.w[0] = t1 * (0.7 * ws) + t2 * (0.4 * ws) - (t2 * 0.5 * ws + n0 * 0.6 * ws);
    p.w[1] = t1 * (0.7 * ws) + t2 * (0.4 * ws) + (t2 * 0.5 * ws + n0 * 0.6 * ws);
    p.w[2] = p.w[3] = t1 * (0.3 * ws) - t2 * (0.8 * ws);
  } else {  // spins along z only
    p.w[0] = {0, 0, 0.4 * ws};
    p.w[1] = {0, 0, 1.1 * ws};
    p.w[2] = p.w[3] = {0, 0, -0.8 * ws};
  }
  for (int q = 0; q < 40; ++q) s.step();
  const Frame start = frame_of(s);
  const double mu_fn = 0.5 * s.contacts.fn[0];
  EXPECT_LT(norm(start.cfs), 0.5 * mu_fn) << "the contact's shear must stay below the Coulomb limit";
  EXPECT_GT(norm(start.cfs), 0.2 * mu_fn);
  EXPECT_GT(norm(start.ms), 0);
  if (three) {
    EXPECT_NE(start.mn, 0);
  }
  // Rigid rotation.
  const Vec3 a = unit(axis_in);
  const double omega = omega_dt / dt;
  const std::vector<Vec3> x0 = p.x;
  const Vec3 centre[4] = {cb, cb, cc, cc};
  RigidRun r;
  for (int q = 1; q <= steps; ++q) {
    const double theta = omega * dt * q;
    for (std::size_t i = 0; i < 4; ++i) {
      const Vec3 target = centre[i] + rotate(a, theta, x0[i] - centre[i]);
      p.w[i] = a * omega;
      p.v[i] = cross(a * omega, target - centre[i]);
      p.x[i] = target - p.v[i] * dt;
    }
    s.step();
    r.max_err = std::max(r.max_err, frame_error(frame_of(s), start, a, theta));
  }
  r.turned = omega * dt * steps;
  return r;
}
}  // namespace

// Round-off: each step rounds the turned history (a few dozen operations
// of relative error 1e-16) and the normal force is a difference (L0 - d,
// or R_i + R_j - d) of 1e-3 of its terms, so its relative rounding is
// ~1e-13 per step, not accumulated (it is recomputed from the positions);
// the history's rounding accumulates over the 1,000 steps, at most linearly:
// ~1e-13 at 1e-16 per step, more where a step's operations add up. Measured
// (printed): <= 2.2e-12; 1e-11 leaves a factor ~5. The defect it catches:
// without the turn about the normal, the shear force of a pair spinning
// about its normal stays fixed in space, an error of the order of the whole
// angle turned (0.5 rad over the 1,000 steps at Omega dt = 5e-4: 0.49
// measured before the fix); the tilt-only projection also drifts at second
// order per step in 3-D (6.3e-5 over the run about a tangent).
TEST(Objectivity, RigidlyRotatingPairsKeepForceAndMomentInTheBodyFrame) {
  verif::SerialThreads serial;
  const Vec3 n0 = unit(Vec3{1, 0.4, -0.3});
  const Vec3 t = unit(tangential(Vec3{0, 1, 0}, n0));
  struct AxisCase {
    const char* name;
    Vec3 axis;
  };
  const AxisCase axes[] = {{"about the normal", n0}, {"oblique", n0 + t * 0.8 + cross(n0, t) * 0.5},
                           {"about a tangent", t}};
  for (double omega_dt : {5e-4, 5e-2}) {  // series (h^2 < 1e-4) and trigonometric paths of plane_turn
    for (const AxisCase& ac : axes) {
      const RigidRun r = rigid_rotation(Dim::three, n0, ac.axis, omega_dt, 1000);
      const std::string tag = std::string("3-D rigid rotation ") + ac.name + ", Omega dt=" +
                              (omega_dt < 1e-3 ? "5e-4" : "5e-2") + ": max rel. change in body frame";
      EXPECT_LT(report_value(tag, r.max_err, 1e-11), 1e-11) << ac.name << " over " << r.turned << " rad";
    }
  }
  // 2-D: in-plane normal, spins along z; the rotation is about z (an axis
  // normal to n): the tilt-only projection is exact there, and stays so.
  const Vec3 n2 = unit(Vec3{1, 0.4, 0});
  for (double omega_dt : {5e-4, 5e-2}) {
    const RigidRun r = rigid_rotation(Dim::two, n2, Vec3{0, 0, 1}, omega_dt, 1000);
    EXPECT_LT(report_value(std::string("2-D rigid rotation about z, Omega dt=") + (omega_dt < 1e-3 ? "5e-4" : "5e-2") +
                               ": max rel. change in body frame",
                           r.max_err, 1e-11),
              1e-11);
  }
}
