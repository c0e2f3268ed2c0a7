#pragma once
// VTK XML writers (ParaView opens them): particles and bonds as
// UnstructuredGrid (.vtu) files, collected over time in .pvd files.
#include <string>
#include <vector>

#include "sim/simulation.hpp"

namespace hfdem {

void write_particles_vtu(const std::string& path, const Simulation& sim);
void write_bonds_vtu(const std::string& path, const Simulation& sim);

// A .pvd time collection, rewritten (atomically) after each added step.
class PvdCollection {
 public:
  explicit PvdCollection(std::string path) : path_(std::move(path)) {}
  void add(double time, const std::string& file_relative);

 private:
  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
};

// Writes text to path through a temporary file and a rename.
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace hfdem
