// Polydispersity (issue 17) must leave every monodisperse case as it was: the same resolved case and
// so the same case_id, on which the campaigns' results are keyed. The ids below were computed by the
// build before particles.radius accepted distributions (commit 47d5b02) and are frozen here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "engine/case/case.hpp"

namespace froth {
namespace {

struct FrozenCase {
  const char* name;
  const char* json;
  const char* id;
};

const FrozenCase frozen_cases[] = {
    {"shear bubbles, count",
     R"({"scene": "shear", "seed": 1, "particles": {"kind": "bubble", "radius": 0.5, "phi": 0.3, "count": 1000},
         "model": {"preset": "corrected", "lj": {"epsilon": 0.008, "sigma": 0.9}},
         "flow": {"shear_rate": 1.0}, "run": {"dt": 0.001, "strain": 20}})",
     "9aa790252a89f868"},
    {"shear spheres, paper construction",
     R"({"scene": "shear", "seed": 2, "particles": {"kind": "sphere", "phi": 0.5, "box": 10, "replicate": 4},
         "flow": {"shear_rate": 0.05}, "run": {"strain": 40, "steady_from": 10}})",
     "0e38369458d3e6fb"},
    {"shear spheres, published, radius 0.7",
     R"({"scene": "shear", "particles": {"kind": "sphere", "radius": 0.7, "phi": 0.4, "count": 200},
         "model": {"preset": "published"}})",
     "4bbb230e39d63a6b"},
    {"shear bubbles, inline positions",
     R"({"scene": "shear", "particles": {"kind": "bubble", "positions": [[0, 0, 0], [1.2, 0, 0], [0, 1.5, 0.3]],
         "box": [4, 5, 6]}})",
     "68deea80d0455abb"},
    {"squeeze bubbles", R"({"scene": "squeeze", "particles": {"kind": "bubble"}})", "b0535d2d546e0ef2"},
    {"squeeze spheres, radius 0.7",
     R"({"scene": "squeeze", "particles": {"kind": "sphere", "radius": 0.7}, "scene_params": {"initial_gap": 0.3}})",
     "9684fc8410cf3577"},
    {"push", R"({"scene": "push", "particles": {"kind": "bubble"}})", "a51cabd8e867854a"},
};

// A configuration file: the id depends on its content hash, so its bytes are fixed here.
constexpr const char* configuration_text =
    R"({"box_lengths": [4, 5, 6], "positions": [[0,0,0],[1.5,0,0],[0,2,2]], "radius": 0.5})";
constexpr const char* from_file_id = "6c3a573e38cab2ba";

TEST(MonodisperseCaseIds, AreThoseBeforePolydispersity) {
  for (const FrozenCase& c : frozen_cases) {
    const Json resolved = resolve_case(Json::parse(c.json));
    EXPECT_EQ(case_id(resolved), c.id) << c.name << "\n" << resolved.dump();
    EXPECT_TRUE(resolved["particles"]["radius"].is_number()) << c.name;
    EXPECT_FALSE(resolved["particles"].contains("radii")) << c.name;
  }
}

TEST(MonodisperseCaseIds, FromAFileIsThatBeforePolydispersity) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("froth-frozen-" + std::to_string(::getpid()) + ".json")).string();
  std::ofstream(path, std::ios::binary) << configuration_text;
  const Json user = {{"scene", "shear"}, {"particles", {{"kind", "bubble"}, {"radius", 0.5}, {"from", path}}}};
  EXPECT_EQ(case_id(resolve_case(user)), from_file_id);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace froth
