#pragma once
// Effective (upscaled) permeability tensor of a fracture network in its box,
// from d independent steady solves under linear pressure on the boundary
// (the "linear boundary conditions" of equivalent-continuum upscaling,
// e.g. Durlofsky 1991, Water Resour. Res. 27; as dfnWorks users compute it).
//
// Definition. Solve j fixes every boundary node b (a node on a side of the
// box, FlowNode::sides) at p_b = g (x_b - x_c)_j, a unit gradient g = 1
// along axis j about the box centre x_c; the interior nodes are solved for
// (eqs. 19-21). Let R_b be the rate the fixed pressure injects at b. The
// fluid leaves the box at b at -R_b, so the volume-averaged Darcy flux is
//   <q>_i = (1/V) int_V q_i dV = (1/V) oint x_i (q.n) dA
//         = -(1/V) sum_b (x_b - x_c)_i R_b
// (q divergence-free; the network's fluid crosses the box boundary only at
// boundary nodes), and Darcy's law <q> = -(K/mu) grad p with grad p = e_j gives
//   K_ij = (mu / V) sum_b (x_b - x_c)_i R_b^(j).
// For gradient j along an axis this is the flux through the face normal to j
// times L_j over V, i.e. K_jj = Q mu L_j / (A_perp dp) with dp = g L_j: the
// permeameter formula "flux through the box divided by the gradient". The
// conductances C_s = e^3 w / (12 mu L) carry 1/mu, so K has units of length^2
// (the case's units of permeability) and does not depend on the fluid.
//   2-D: V = box area x W and every C_s carries the thickness W, so K is per
//        unit thickness: independent of W (the network is solved with W = 1
//        and V = area).
//   3-D: V = box volume; the pipes carry their channel widths (network3d).
// With all boundary nodes fixed, R = S p_b with S the (symmetric) Schur
// complement of the network on its boundary nodes, so K = (mu/V) X^T S X is
// symmetric positive semidefinite in exact arithmetic; the asymmetry of the
// computed K is the round-off of the solves and is reported. Nodes of
// components with no boundary node carry no flow and are left out.
// Regular sets: a set of parallel fractures of spacing s and aperture e
// spanning the box contributes k = e^3/(12 s) along its planes (Snow 1969).
#include <array>
#include <vector>

#include "flow/network.hpp"
#include "flow/solver.hpp"

namespace hfdem {

struct PermeabilityTensor {
  int dim = 2;                                   // 2 or 3
  std::array<std::array<double, 3>, 3> raw{};    // K_ij as solved (row i, solve j)
  std::array<std::array<double, 3>, 3> k{};      // symmetrised (K + K^T)/2
  // max_ij |K_ij - K_ji| / max |eigenvalue| (0 for a zero tensor).
  double asymmetry = 0.0;
  std::array<double, 3> principal{};             // eigenvalues of k, descending
  std::array<std::array<double, 3>, 3> direction{};  // direction[m] = unit eigenvector of principal[m]
  int boundary_nodes = 0;                        // nodes fixed in the solves
  bool valid = false;                            // at least two boundary nodes and a converged solve

  // Row-major nested d x d list of k (or of raw).
  std::vector<std::vector<double>> rows(bool symmetrised = true) const;
  // 2-D: angle of each principal direction from +x, degrees in (-90, 90].
  // 3-D: for each principal direction, {azimuth from +x in the xy plane,
  // elevation above the xy plane}, degrees, the sign chosen so that the
  // elevation is >= 0 (azimuth in (-180, 180]).
  std::vector<std::vector<double>> directions_deg() const;
};

struct PermeabilityOptions {
  int dim = 2;  // 2: sides xmin..ymax, V = area; 3: the six faces, V = volume
};

// The tensor of `net` in net.domain with apertures as they are now. `solver`
// is used for the d solves (its cached pattern is rebuilt: pass a solver of
// its own, not one a coupled run keeps warm).
PermeabilityTensor network_permeability(const FlowNetwork& net, FlowSolver& solver,
                                        const PermeabilityOptions& options = {});
// The same with a fresh sparse LDL^T solver.
PermeabilityTensor network_permeability(const FlowNetwork& net, const PermeabilityOptions& options = {});

// The tensor with every node at its initial aperture (FlowNode::initial_aperture,
// e0): the network as a coupled run starts it (restart-safe: e0 is kept).
PermeabilityTensor initial_network_permeability(const FlowNetwork& net, const PermeabilityOptions& options = {});

// Eigen-decomposition of a symmetric d x d matrix (d = 2, 3): fills
// principal (descending) and direction of t from t.k.
void principal_axes(PermeabilityTensor& t);

}  // namespace hfdem
