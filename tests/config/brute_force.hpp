#pragma once
// Helpers of the configuration tests: requests by count, and brute-force pair checks independent of
// the builder's cell grid.
#include <cmath>
#include <cstdint>

#include "engine/config/configuration.hpp"
#include "engine/geometry/box.hpp"

namespace froth::testing {

inline ConfigurationRequest request_by_count(double radius, const SizeDistribution& sizes, double phi, int count,
                                             std::uint64_t seed) {
  ConfigurationRequest request;
  request.radius = radius;
  request.sizes = sizes;
  request.phi = phi;
  request.count = count;
  request.seed = seed;
  return request;
}

// The smallest r_ij / scale(i, j) over all pairs, by minimum image.
template <class Scale>
double brute_force_min_pair(const InitialConfiguration& c, Scale scale) {
  const LeesEdwardsBox box(c.box_lengths, 0);
  double smallest = INFINITY;
  for (std::size_t i = 0; i < c.positions.size(); ++i)
    for (std::size_t j = i + 1; j < c.positions.size(); ++j)
      smallest = std::min(smallest, box.minimum_image(c.positions[j] - c.positions[i]).norm() / scale(i, j));
  return smallest;
}

}  // namespace froth::testing
