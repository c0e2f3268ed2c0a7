#pragma once
// Packings: where particles go and how big they are, before any physics.
//   hex_lattice   2-D hexagonal (triangular) lattice, spacing = 2R
//   fcc_lattice   3-D face-centred cubic (close-packed) block, spacing = 2R
// (The random packings run the neighbour search: genesis/genesis.hpp.)
#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "particles/particles.hpp"

namespace hfdem {

struct Sphere {
  Vec3 x;
  double r;
};

std::vector<Sphere> hex_lattice(int nx, int ny, double radius, const Vec3& origin = {});
std::vector<Sphere> fcc_lattice(int nx, int ny, int nz, double radius, const Vec3& origin = {});

// Puts the spheres in memory order of the cells of a grid of the given
// size (Morton / Z order of the cells, stable inside a cell), so that
// neighbours sit close in memory: the interaction loops then read their
// particles from nearby cache lines. genesis/ returns its spheres in
// this order (cell = 2 rmax); the lattices are generated in row order,
// which is already local.
void sort_by_cell(std::vector<Sphere>& s, double cell);

// Keeps the spheres whose centre lies inside a disc (2-D) or cylinder along z.
std::vector<Sphere> clip_to_disc(const std::vector<Sphere>& s, const Vec3& centre, double radius);

}  // namespace hfdem
