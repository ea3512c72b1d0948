#include "engine/scenes/initial_positions.hpp"

#include <filesystem>
#include <stdexcept>

#include "engine/config/configuration.hpp"

namespace froth {

namespace {

ConfigurationRequest request_for(const Case& c) {
  ConfigurationRequest request;
  request.radius = c.particles.radius;
  request.phi = c.particles.phi;
  request.seed = c.seed;
  if (c.particles.box && c.particles.replicate) {
    request.box = *c.particles.box / (2 * c.particles.radius);  // the builder counts in diameters
    request.replicate = *c.particles.replicate;
  } else {
    request.count = c.particles.count.value_or(0);
  }
  return request;
}

Json describe(const InitialConfiguration& configuration) {
  return {{"count", configuration.positions.size()},
          {"phi", configuration.phi},
          {"min_centre_distance", configuration.min_centre_distance},
          {"mean_displacement_diameters", configuration.mean_displacement_diameters},
          {"randomise_sweeps", configuration.randomise_sweeps},
          {"mean_q6", std::isfinite(configuration.mean_q6) ? Json(configuration.mean_q6) : Json(nullptr)},
          {"crystalline_fraction", std::isfinite(configuration.crystalline_fraction)
                                       ? Json(configuration.crystalline_fraction)
                                       : Json(nullptr)}};
}

StartingPositions from_configuration(const InitialConfiguration& configuration, Json summary) {
  StartingPositions start;
  start.positions = configuration.positions;
  start.box_lengths = configuration.box_lengths;
  start.summary = describe(configuration);
  start.summary.update(summary);
  return start;
}

StartingPositions built(const Case& c, const std::string& cache_dir) {
  const ConfigurationRequest request = request_for(c);
  if (cache_dir.empty()) return from_configuration(build_configuration(request), {{"source", "built"}});
  const std::filesystem::path cached = std::filesystem::path(cache_dir) / (configuration_cache_key(request) + ".h5");
  if (std::filesystem::exists(cached))
    return from_configuration(read_initial_configuration(cached.string()),
                              {{"source", "cache"}, {"file", cached.string()}});
  const InitialConfiguration configuration = build_configuration(request);
  std::filesystem::create_directories(cache_dir);
  write_initial_configuration(cached.string(), configuration);  // atomic: concurrent builders are safe
  return from_configuration(configuration, {{"source", "built"}, {"file", cached.string()}});
}

}  // namespace

StartingPositions starting_positions(const Case& c, const std::string& config_cache_dir) {
  const auto& lengths = c.particles.box_lengths;
  if (!c.particles.positions.empty()) {
    StartingPositions start;
    start.positions = c.particles.positions;
    if (lengths.size() == 3) start.box_lengths = Vec3(lengths[0], lengths[1], lengths[2]);
    start.summary = {{"source", "inline"}, {"count", start.positions.size()}};
    return start;
  }
  if (c.particles.from)
    return from_configuration(read_initial_configuration(*c.particles.from),
                              {{"source", "file"}, {"file", *c.particles.from}});
  return built(c, config_cache_dir);
}

}  // namespace froth
