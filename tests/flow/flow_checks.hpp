#pragma once
// Checks of a steady solve shared by the 2-D and 3-D network tests.
#include <gtest/gtest.h>

#include <cmath>

#include "flow/eigen_solver.hpp"
#include "flow/steady_flow.hpp"

namespace hfdem::test {

// Mass balance at every free node with a pressure, to 1e-12 of the flows
// through it (sum of C |p| over its segments, plus its source), and the
// transmissivity matrix exactly symmetric (the same C_s is added to (a,b)
// and (b,a)), with a positive diagonal and non-positive off-diagonal.
inline void expect_node_balance_and_symmetric_matrix(const FlowNetwork& net, const FlowBoundary& bc,
                                                     const FlowSolution& sol, const LdltFlowSolver& solver) {
  for (std::size_t i = 0; i < net.nodes.size(); ++i)
    if (!bc.is_fixed(i) && std::isfinite(sol.pressure[i])) {
      double scale = std::abs(bc.source[i]);
      for (std::size_t s = 0; s < net.segments.size(); ++s)
        if (net.segments[s].a == static_cast<int>(i) || net.segments[s].b == static_cast<int>(i))
          scale += sol.conductance[s] *
                   (std::abs(sol.pressure[net.segments[s].a]) + std::abs(sol.pressure[net.segments[s].b]));
      EXPECT_LE(std::abs(sol.balance.node_residual[i]), 1e-12 * scale) << i;
    }
  const Eigen::SparseMatrix<double>& a = solver.matrix();
  const Eigen::SparseMatrix<double> at = a.transpose();
  EXPECT_EQ((a - at).norm(), 0.0);
  for (int k = 0; k < a.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it) {
      if (it.row() == it.col()) EXPECT_GT(it.value(), 0.0);
      else EXPECT_LE(it.value(), 0.0);
    }
}

}  // namespace hfdem::test
