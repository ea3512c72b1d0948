#include "engine/scenes/scene.hpp"

namespace froth {

const std::vector<SceneEntry>& scene_registry() {
  static const std::vector<SceneEntry> scenes = {
      {"shear", run_shear_scene, "Lees-Edwards box under simple shear: relative viscosity"},
      {"squeeze", run_squeeze_scene, "two bodies pushed together head on: gap against time, contact time"},
      {"push", run_push_scene, "four bubbles, one pushed through a gate of two: LJ and elastic validation"},
  };
  return scenes;
}

const SceneEntry* find_scene(const std::string& name) {
  for (const auto& entry : scene_registry())
    if (name == entry.name) return &entry;
  return nullptr;
}

}  // namespace froth
