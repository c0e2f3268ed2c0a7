#pragma once
// Fracture generators: regular sets (the paper's Fig. 4 network is two
// orthogonal regular sets), stochastic sets (Poisson centres, orientation and
// length distributions, P20 or P21 density), and lists read from CSV.
// All 2-D; angles in degrees, counter-clockwise from +x.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "fractures/fracture.hpp"

namespace hfdem {

// Parallel straight fractures across a box. Fracture k lies on the line
// n.x = c_min + offset + k * spacing, where n is the set's unit normal (the
// direction angle + 90 deg, turned to point into the box) and c_min the least
// n.x over the box corners. For angle 0 the fractures are y = ymin + offset +
// k spacing; for 90 they are x = xmin + offset + k spacing. Lines that would
// lie on the edge of the box are left out.
struct RegularSetSpec {
  double angle_deg = 0.0;
  double spacing = 1.0;
  double offset = -1.0;  // < 0: spacing / 2
  double aperture = 0.0;
  int set = -1;
  std::optional<DomainBox> region;  // default: the domain
};
std::vector<Fracture2D> regular_set(const RegularSetSpec& spec, const DomainBox& domain);

enum class OrientationLaw { fixed, uniform, von_mises, normal };
struct OrientationSpec {
  OrientationLaw law = OrientationLaw::fixed;
  double mean_deg = 0.0;
  double kappa = 0.0;   // von Mises concentration (dimensionless)
  double sd_deg = 0.0;  // normal: standard deviation of the angle
};

enum class LengthLaw { constant, power_law, log_normal };
struct LengthSpec {
  LengthLaw law = LengthLaw::constant;
  double value = 1.0;                    // constant
  double exponent = 2.0, min = 1.0, max = 10.0;  // power law: pdf ~ l^-exponent on [min, max]
  double mean = 1.0, sd = 0.0;           // log-normal: mean and standard deviation of l itself
};
// Expected length E[l] of the distribution (closed form).
double mean_length(const LengthSpec& spec);

enum class DensityMeasure { p20, p21 };
struct StochasticSetSpec {
  OrientationSpec orientation;
  LengthSpec length;
  DensityMeasure measure = DensityMeasure::p20;
  double density = 0.0;  // P20: centres per unit area; P21: fracture length per unit area
  double aperture = 0.0;
  std::uint64_t seed = 1;
  int set = -1;
  std::optional<DomainBox> region;  // where the centres fall; default: the domain
};
// Poisson process: N ~ Poisson(lambda) with lambda = P20 A, or P21 A / E[l]
// (P21 then counts whole fractures, before clipping to the domain); centres
// uniform in the region; straight fractures of sampled length and angle.
// The same spec (seed included) always gives the same fractures.
std::vector<Fracture2D> stochastic_set(const StochasticSetSpec& spec, const DomainBox& domain);

// Samplers (exposed for tests).
double sample_von_mises(Rng& rng, double mu, double kappa);  // radians (Best & Fisher 1979)
double sample_orientation_deg(Rng& rng, const OrientationSpec& spec);
double sample_length(Rng& rng, const LengthSpec& spec);
long long sample_poisson(Rng& rng, double lambda);

// Fracture list in CSV. Format (documented in docs/flow.md):
//   lines starting with '#' and blank lines are ignored; the first other line
//   is a header naming the columns: id, x, y (required), aperture (optional);
//   each row is one vertex; consecutive rows with the same id form one
//   polyline, in row order (at least 2 rows per id); an empty or absent
//   aperture takes `default_aperture`.
// Errors throw InputError with the file and line (key_path names the case key).
std::vector<Fracture2D> read_fracture_csv(const std::string& path, double default_aperture,
                                          const std::string& key_path = "", int set = -1);
std::vector<Fracture2D> parse_fracture_csv(std::istream& in, const std::string& name, double default_aperture,
                                           const std::string& key_path = "", int set = -1);

}  // namespace hfdem
