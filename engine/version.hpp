#pragma once
#include <string>

namespace froth {

// Bumped only when a change alters results for some case (physics.md 13); it enters every case_id,
// so finished work survives rebuilds that do not change the physics.
inline constexpr int model_version = 1;

// "froth <semver> (<git revision>)", recorded in every result.
std::string engine_version();
std::string git_revision();

}  // namespace froth
