#pragma once
// Where a scene's starting positions come from (physics.md 13): inline `positions`, a configuration
// file (`from`), or a configuration built from phi and count/box+replicate (cached by its parameters).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/case/case.hpp"

namespace froth {

struct StartingPositions {
  Positions positions;
  std::vector<double> radii;  // one per particle when they differ; empty: every particle has particles.radius
  Vec3 box_lengths = Vec3::Zero();
  Json summary = Json::object();  // how they were made: min distance, q6, cache hit, radius statistics...
};

// The realised radii's mean, sd (population), min and max, for results and `froth config`.
Json radius_statistics_json(const std::vector<double>& radii);

StartingPositions starting_positions(const Case& c, const std::string& config_cache_dir);

// The file of `config_cache_dir` the case's built configuration is read from or written to; none when
// its positions are given (inline or `from`). Whether it exists says if the case will build one.
std::optional<std::filesystem::path> configuration_cache_file(const Case& c, const std::string& config_cache_dir);

}  // namespace froth
