#pragma once
// VTK output of the conjugate-lattice flow (ParaView): one PolyData file (2-D) with
// the particle centres as points,
//   polys  the pores (triangles): pressure, wet (1: reached by the fluid, the
//          fluid front is its boundary), pore volume, network node
//   lines  the pipes across broken bonds and natural fractures (the cracks):
//          aperture (the pipe law's: the base aperture + the gap gained,
//          coupling/lattice_flow.hpp), gap, kind
//          (2 broken bond, 3 natural fracture), broken (1 for new cracks)
// Cell arrays list the lines first, then the polys (VTK's order). In 3-D the
// same as an UnstructuredGrid (.vtu): lines, then the tetrahedra.
#include <ostream>

#include "coupling/lattice_flow.hpp"
#include "sim/simulation.hpp"

namespace hfdem {

void write_lattice_vtp(std::ostream& os, const LatticeFlow& flow, const Simulation& sim);

}  // namespace hfdem
