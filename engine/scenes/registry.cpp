#include "engine/scenes/scene.hpp"

namespace froth {

const std::vector<SceneEntry>& scene_registry() {
  static const std::vector<SceneEntry> scenes = {
      {"shear", run_shear_scene, "Lees-Edwards box under simple shear: relative viscosity"},
  };
  return scenes;
}

const SceneEntry* find_scene(const std::string& name) {
  for (const auto& entry : scene_registry())
    if (name == entry.name) return &entry;
  return nullptr;
}

}  // namespace froth
