#pragma once
// Particle size distributions (issue 17; docs/polydispersity.md): what `particles.radius` may be
// besides a number, the radii a configuration draws from it, and the realised statistics a result
// reports. The reference radius a of a distribution is its number mean; every length default that is
// a multiple of a uses it, and the configuration builder works in units of its diameter 2a.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/config/uniform_random.hpp"

namespace froth {

enum class SizeDistributionKind { monodisperse, lognormal, bidisperse };

// Largest lognormal spread accepted, as sd / mean (the reason is in docs/polydispersity.md: beyond
// it the smallest radii of a box of thousands fall below the length defaults, which are multiples of
// the mean radius, and the builder's cell grid, sized by the largest pair, empties).
inline constexpr double max_lognormal_spread = 0.5;
// Largest radius ratio of a bidisperse mix, for the same reasons.
inline constexpr double max_bidisperse_ratio = 10.0;

struct SizeDistribution {
  SizeDistributionKind kind = SizeDistributionKind::monodisperse;
  // monodisperse: the radius; lognormal: the mean radius m (of the radius, not of its logarithm).
  double mean = 0.5;
  double sd = 0;                                // lognormal: standard deviation of the radius
  std::array<double, 2> radii{0, 0};            // bidisperse, ascending
  std::array<double, 2> number_fractions{0, 0}; // bidisperse, summing to 1

  bool monodisperse() const { return kind == SizeDistributionKind::monodisperse; }
  // The number mean: monodisperse a, lognormal m, bidisperse x1 a1 + x2 a2.
  double number_mean_radius() const;
  // <a^3> / a_ref^3 with a_ref = number_mean_radius(): the mean particle volume in units of the
  // reference particle's (lognormal (1 + (sd/m)^2)^3).
  double mean_volume_ratio() const;
  // Throws std::invalid_argument naming the bad value and the accepted range.
  void validate() const;
  // File-name-safe text naming every parameter, "" for monodisperse (cache keys).
  std::string key() const;
};

// `count` radii in units of the reference diameter 2 a_ref (a_i / (2 a_ref); 0.5 each when
// monodisperse, without drawing), drawn from `random`: lognormal a_i = m exp(mu + s z) with
// s^2 = ln(1 + (sd/m)^2), mu = -s^2 / 2 (so the mean is m) and z standard normal; bidisperse exactly
// round(x1 count) of a1, the rest a2, in an order shuffled by Fisher-Yates.
std::vector<double> sample_reduced_radii(const SizeDistribution& distribution, double reference_radius, int count,
                                         detail::UniformRandom& random);

// Realised statistics of a configuration's radii (population standard deviation).
struct RadiusStatistics {
  double mean = 0, sd = 0, min = 0, max = 0;
};
RadiusStatistics radius_statistics(const std::vector<double>& radii);

// True when `radii` is empty or holds one value only (a monodisperse configuration).
bool equal_radii(const std::vector<double>& radii);

// (4/3) pi sum of r^3.
double total_sphere_volume(const std::vector<double>& radii);

}  // namespace froth
