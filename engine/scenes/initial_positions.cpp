#include "engine/scenes/initial_positions.hpp"

#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "engine/case/configuration_file.hpp"
#include "engine/config/configuration.hpp"

namespace froth {

namespace {

ConfigurationRequest request_for(const Case& c) {
  ConfigurationRequest request;
  request.radius = c.particles.radius;
  request.sizes = c.particles.size_distribution;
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

// Only where radii differ: monodisperse results stay as they were.
void add_radius_statistics(Json& summary, const std::vector<double>& radii) {
  if (!equal_radii(radii)) summary["radius_statistics"] = radius_statistics_json(radii);
}

Json describe(const InitialConfiguration& configuration) {
  Json summary = {{"count", configuration.positions.size()},
          {"phi", configuration.phi},
          {"min_centre_distance", configuration.min_centre_distance},
          {"mean_displacement_diameters", configuration.mean_displacement_diameters},
          {"randomise_sweeps", configuration.randomise_sweeps},
          {"mean_q6", std::isfinite(configuration.mean_q6) ? Json(configuration.mean_q6) : Json(nullptr)},
          {"crystalline_fraction", std::isfinite(configuration.crystalline_fraction)
                                       ? Json(configuration.crystalline_fraction)
                                       : Json(nullptr)}};
  if (!configuration.radii.empty()) summary["min_surface_gap"] = configuration.min_surface_gap;
  add_radius_statistics(summary, configuration.radii);
  return summary;
}

StartingPositions from_configuration(const InitialConfiguration& configuration, Json summary) {
  StartingPositions start;
  start.positions = configuration.positions;
  start.radii = configuration.radii;
  start.box_lengths = configuration.box_lengths;
  start.summary = describe(configuration);
  start.summary.update(summary);
  return start;
}

// Why a cached file cannot stand for `request`, or empty when it can: it must carry the key it was
// built for (a file copied over another key's name fails here), a matching content checksum (checked
// on reading: a flipped bit fails there), and the request's parameters.
std::string cache_mismatch(const InitialConfiguration& cached, const ConfigurationRequest& request,
                           const std::string& key) {
  if (!cached.checksum_verified) return "it has no content checksum";
  if (cached.cache_key != key) return "it was built for " + (cached.cache_key.empty() ? "no key" : cached.cache_key);
  if (cached.radius != request.radius || cached.seed != request.seed) return "its radius or seed differ";
  const std::size_t expected =
      request.count > 0 ? static_cast<std::size_t>(request.count)
                        : static_cast<std::size_t>(cached.base_count) * request.replicate * request.replicate *
                              request.replicate;
  if (cached.positions.size() != expected || cached.replicate != request.replicate) return "its particle count differs";
  if (request.sizes.monodisperse() != cached.radii.empty()) return "its radii do not match the size distribution";
  return "";
}

std::filesystem::path cache_file_of(const std::string& key, const std::string& cache_dir) {
  return std::filesystem::path(cache_dir) / (key + ".h5");
}

StartingPositions built(const Case& c, const std::string& cache_dir) {
  const ConfigurationRequest request = request_for(c);
  if (cache_dir.empty()) return from_configuration(build_configuration(request), {{"source", "built"}});
  const std::string key = configuration_cache_key(request);
  const std::filesystem::path cached = cache_file_of(key, cache_dir);
  if (std::filesystem::exists(cached)) {
    std::string problem;
    try {
      const InitialConfiguration configuration = read_initial_configuration(cached.string());
      problem = cache_mismatch(configuration, request, key);
      if (problem.empty())
        return from_configuration(configuration, {{"source", "cache"}, {"file", cached.string()}});
    } catch (const std::exception& error) {
      problem = error.what();
    }
    // Never used: rebuilt (deterministic, so the same configuration a good cache file would hold).
    std::cerr << "froth: configuration cache " << cached.string() << " not used (" << problem << "); rebuilding it\n";
  }
  InitialConfiguration configuration = build_configuration(request);
  configuration.cache_key = key;
  std::filesystem::create_directories(cache_dir);
  write_initial_configuration(cached.string(), configuration);  // atomic: concurrent builders are safe
  return from_configuration(configuration, {{"source", "built"}, {"file", cached.string()}});
}

// particles.from: froth's own files with their checksum and build record; H5MD and JSON as read.
StartingPositions from_file(const std::string& path) {
  const std::string bytes = case_file::read_bytes(path);
  if (case_file::is_froth_configuration(path, bytes))
    return from_configuration(read_initial_configuration(path), {{"source", "file"}, {"file", path}});
  const case_file::ConfigurationContent content = case_file::read_configuration(path, bytes);
  StartingPositions start;
  for (const auto& x : content.positions) start.positions.emplace_back(x[0], x[1], x[2]);
  start.radii = content.radii;
  start.box_lengths = Vec3(content.box_lengths[0], content.box_lengths[1], content.box_lengths[2]);
  start.summary = {{"source", "file"}, {"file", path}, {"count", start.positions.size()}};
  add_radius_statistics(start.summary, start.radii);
  return start;
}

}  // namespace

Json radius_statistics_json(const std::vector<double>& radii) {
  const RadiusStatistics s = radius_statistics(radii);
  return {{"mean", s.mean}, {"sd", s.sd}, {"min", s.min}, {"max", s.max}};
}

StartingPositions starting_positions(const Case& c, const std::string& config_cache_dir) {
  const auto& lengths = c.particles.box_lengths;
  if (!c.particles.positions.empty()) {
    StartingPositions start;
    start.positions = c.particles.positions;
    start.radii = c.particles.radii;
    if (lengths.size() == 3) start.box_lengths = Vec3(lengths[0], lengths[1], lengths[2]);
    start.summary = {{"source", "inline"}, {"count", start.positions.size()}};
    add_radius_statistics(start.summary, start.radii);
    return start;
  }
  if (c.particles.from) return from_file(*c.particles.from);
  return built(c, config_cache_dir);
}

std::optional<std::filesystem::path> configuration_cache_file(const Case& c, const std::string& config_cache_dir) {
  if (!c.particles.positions.empty() || c.particles.from) return std::nullopt;
  return cache_file_of(configuration_cache_key(request_for(c)), config_cache_dir);
}

}  // namespace froth
