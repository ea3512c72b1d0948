// The result's `known_defects` lists the physics.md 9 defects of every term the case computes,
// whatever the preset: a corrected case that selects a published term carries its defects too.
#include <gtest/gtest.h>

#include "engine/case/case.hpp"
#include "engine/scenes/result_common.hpp"

using namespace froth;

namespace {

std::vector<std::string> defects(const std::string& kind, const Json& model, const std::string& scene = "shear") {
  Json user = {{"scene", scene}, {"particles", {{"kind", kind}}}, {"model", model}};
  if (scene == "shear") user["particles"].update({{"phi", 0.3}, {"count", 50}});
  const Json list = base_result(load_case(user))["known_defects"];
  return list.get<std::vector<std::string>>();
}

// How many entries mention each fragment, in order.
void expect_defects(const std::vector<std::string>& list, const std::vector<std::string>& fragments,
                    const std::string& what) {
  EXPECT_EQ(list.size(), fragments.size()) << what << ": " << Json(list).dump(1);
  for (const std::string& fragment : fragments) {
    const auto found = std::count_if(list.begin(), list.end(),
                                     [&](const std::string& d) { return d.find(fragment) != std::string::npos; });
    EXPECT_EQ(found, 1) << what << ": '" << fragment << "' in " << Json(list).dump(1);
  }
}

}  // namespace

TEST(KnownDefects, CorrectedDefaultsHaveNone) {
  expect_defects(defects("bubble", Json::object()), {}, "corrected bubbles");
  expect_defects(defects("sphere", Json::object()), {}, "corrected spheres");
}

TEST(KnownDefects, PublishedBubblesListEveryReproducedDefect) {
  expect_defects(defects("bubble", {{"preset", "published"}}),
                 {"twice the exact value", "contact-point lever", "rigid-sphere far field", "gap floor only once",
                  "attractive", "only on overlap"},
                 "published bubbles");
}

TEST(KnownDefects, PublishedSpheresListSlidePumpLeverAndMissingRepulsion) {
  expect_defects(defects("sphere", {{"preset", "published"}}),
                 {"4x too weak", "pump coefficient a quarter", "contact-point lever", "no contact repulsion"},
                 "published spheres");
}

TEST(KnownDefects, CorrectedCaseWithAPublishedTermListsThatTermsDefects) {
  expect_defects(defects("bubble", {{"bubble_squeeze", "published"}}), {"twice the exact value", "contact-point lever"},
                 "corrected bubbles, published squeeze");
  expect_defects(defects("bubble", {{"gap_floor", "overlap"}, {"far_field", "rigid"}}),
                 {"gap floor only once", "rigid-sphere far field"}, "corrected bubbles, published floor and far field");
  expect_defects(defects("bubble", {{"elastic", {{"sign", "published"}}}}), {"attractive"},
                 "corrected bubbles, published elastic sign");
  expect_defects(defects("sphere", {{"lubrication", "lammps"}}),
                 {"stock LAMMPS pump", "xi L terms", "contact-point lever"}, "corrected spheres, lammps");
  expect_defects(defects("sphere", {{"repulsion", nullptr}}), {"no contact repulsion"},
                 "corrected spheres without repulsion");
}

TEST(KnownDefects, TwoBodySqueezeOfSpheresDoesNotListTheMissingRepulsion) {
  expect_defects(defects("sphere", Json::object(), "squeeze"), {}, "squeeze scene");
}
