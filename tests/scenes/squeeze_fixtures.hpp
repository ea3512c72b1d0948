#pragma once
// Cases and runs of the squeeze scene shared by its suites.
#include <gtest/gtest.h>

#include "engine/case/case.hpp"
#include "engine/scenes/scene.hpp"

namespace froth::testing {

// run.dt 0.05 is larger than the gaps allow: the scene's adaptive step has to cut it.
inline Json squeeze_case_json(Json particles, Json model, double viscosity, Json scene_params) {
  return {{"scene", "squeeze"},
          {"particles", std::move(particles)},
          {"model", std::move(model)},
          {"flow", {{"viscosity", viscosity}}},
          {"run", {{"dt", 0.05}}},
          {"scene_params", std::move(scene_params)}};
}

inline Json run_squeeze(const Json& user_case) {
  const Json result = run_squeeze_scene(load_case(user_case), RunContext{});
  EXPECT_EQ(result["status"], "ok") << result["reason"];
  return result;
}

}  // namespace froth::testing
