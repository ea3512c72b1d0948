#pragma once
// Scenes: what one case simulates (the sheared box, the two-body squeeze, the four-bubble push). Each
// scene lives in its own file, states the physics it switches on, and registers itself in
// registry.cpp. A scene returns the result JSON; the caller writes it.
#include <functional>
#include <string>
#include <vector>

#include "engine/case/case.hpp"

namespace froth {

class Progress;

struct RunContext {
  std::string out_dir;             // DIR of `froth run --out DIR`
  std::string config_cache_dir;    // where built configurations are cached ("" = no cache)
  int threads = 1;
  Progress* progress = nullptr;    // may be null
  std::function<bool()> stop_requested = [] { return false; };  // SIGINT/SIGTERM
};

using SceneRunner = Json (*)(const Case&, const RunContext&);

struct SceneEntry {
  const char* name;
  SceneRunner run;
  const char* summary;
};

// The explicit scene table (registry.cpp).
const std::vector<SceneEntry>& scene_registry();
const SceneEntry* find_scene(const std::string& name);

// Scene runners, one per file.
Json run_shear_scene(const Case& c, const RunContext& context);
Json run_squeeze_scene(const Case& c, const RunContext& context);
Json run_push_scene(const Case& c, const RunContext& context);

}  // namespace froth
