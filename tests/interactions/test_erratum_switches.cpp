// The erratum switches (physics.md 9, docs/case-reference.md): one term of a lubrication model in the
// other preset's form. Sphere `published` with every switch repaired must be `full` exactly, and `full`
// with every switch made must be `published`: the switches are the whole difference between the two.
#include <gtest/gtest.h>

#include "engine/case/case.hpp"
#include "engine/interactions/lubrication.hpp"
#include "interaction_fixtures.hpp"

namespace froth {
namespace {

using testing::radius;

void expect_same_coefficients(const LubricationModel& a, const LubricationModel& b) {
  for (const double xi : {2e-3, 0.05, 0.3, 0.9}) {
    const double gap = xi * radius, r = 2 * radius + gap;
    const LubricationCoefficients x = a.coefficients(r, gap), y = b.coefficients(r, gap);
    EXPECT_NEAR(x.squeeze, y.squeeze, 1e-13 * std::abs(y.squeeze)) << "xi " << xi;
    EXPECT_NEAR(x.slide, y.slide, 1e-13 * std::abs(y.slide)) << "xi " << xi;
    EXPECT_NEAR(x.pump, y.pump, 1e-13 * std::abs(y.pump)) << "xi " << xi;
    EXPECT_NEAR(x.lever, y.lever, 1e-15) << "xi " << xi;
  }
}

// A sphere model with every switch set: the lever and both terms in `form`'s shape.
Case every_switch(const std::string& model, const std::string& lever, const std::string& form) {
  Case c = testing::sphere_case(model);
  c.model.lever_arm = lever;
  c.model.sphere_slide = form;
  c.model.sphere_pump = form;
  return c;
}

TEST(ErratumSwitches, PublishedSpheresWithEveryErratumRepairedAreFull) {
  expect_same_coefficients(*make_lubrication_model(every_switch("published", "midpoint", "full")),
                           *make_lubrication_model(testing::sphere_case("full")));
}

TEST(ErratumSwitches, FullSpheresWithEveryErratumMadeArePublished) {
  expect_same_coefficients(*make_lubrication_model(every_switch("full", "contact", "published")),
                           *make_lubrication_model(testing::sphere_case("published")));
}

TEST(ErratumSwitches, EachSwitchChangesOnlyItsOwnTerm) {
  const auto published = make_lubrication_model(testing::sphere_case("published"));
  const double gap = 0.05 * radius, r = 2 * radius + gap;
  const LubricationCoefficients base = published->coefficients(r, gap);
  Case slide = testing::sphere_case("published");
  slide.model.sphere_slide = "full";
  const LubricationCoefficients s = make_lubrication_model(slide)->coefficients(r, gap);
  EXPECT_NEAR(s.slide, base.slide / (0.25 * r * r), 1e-13 * s.slide);  // 4x at d = 1: (r/2)^2 = 1/4
  EXPECT_EQ(s.pump, base.pump);
  EXPECT_EQ(s.lever, base.lever);
  Case pump = testing::sphere_case("published");
  pump.model.sphere_pump = "full";
  const LubricationCoefficients p = make_lubrication_model(pump)->coefficients(r, gap);
  EXPECT_NEAR(p.pump, 4 * base.pump, 1e-13 * p.pump);
  EXPECT_EQ(p.slide, base.slide);
  Case lever = testing::sphere_case("published");
  lever.model.lever_arm = "midpoint";
  const LubricationCoefficients l = make_lubrication_model(lever)->coefficients(r, gap);
  EXPECT_EQ(l.lever, 0.5 * r);
  EXPECT_EQ(l.slide, base.slide);
  EXPECT_EQ(base.lever, radius);
}

TEST(ErratumSwitches, BubbleLeverAloneKeepsTheSqueeze) {
  const auto published = make_lubrication_model(testing::bubble_case("published", "rigid"));
  Case midpoint = testing::bubble_case("published", "rigid");
  midpoint.model.lever_arm = "midpoint";
  const auto switched = make_lubrication_model(midpoint);
  Case contact = testing::bubble_case("exact", "bubble");
  contact.model.lever_arm = "contact";
  const double gap = 0.02 * radius, r = 2 * radius + gap;
  EXPECT_EQ(switched->coefficients(r, gap).squeeze, published->coefficients(r, gap).squeeze);
  EXPECT_EQ(switched->coefficients(r, gap).lever, 0.5 * r);
  EXPECT_EQ(published->coefficients(r, gap).lever, radius);
  EXPECT_EQ(make_lubrication_model(contact)->coefficients(r, gap).lever, radius);
  EXPECT_FALSE(switched->couples_rotation());
}

Json sphere_user_case(const std::string& preset) {
  return {{"scene", "shear"},
          {"particles", {{"kind", "sphere"}, {"phi", 0.2}, {"count", 20}}},
          {"model", {{"preset", preset}}}};
}

TEST(ErratumSwitches, ASwitchToTheModelsOwnFormIsTheSameCase) {
  Json user = sphere_user_case("published");
  const std::string plain = case_id(resolve_case(user));
  user["model"]["lever_arm"] = "contact";
  user["model"]["sphere_slide"] = "published";
  user["model"]["sphere_pump"] = "published";
  const Json resolved = resolve_case(user);
  EXPECT_FALSE(resolved["model"].contains("lever_arm"));
  EXPECT_FALSE(resolved["model"].contains("sphere_slide"));
  EXPECT_EQ(case_id(resolved), plain);
  user["model"]["sphere_slide"] = "full";
  const Json switched = resolve_case(user);
  EXPECT_EQ(switched["model"]["sphere_slide"], "full");
  EXPECT_NE(case_id(switched), plain);
  EXPECT_EQ(load_case(user).model.sphere_slide, "full");
}

void expect_rejected(const Json& user, const std::string& path) {
  try {
    resolve_case(user);
    ADD_FAILURE() << "accepted " << user.dump();
  } catch (const CaseError& error) {
    EXPECT_EQ(error.path(), path) << error.what();
  }
}

TEST(ErratumSwitches, MisplacedSwitchesNameTheirKey) {
  Json bubble = sphere_user_case("corrected");
  bubble["particles"]["kind"] = "bubble";
  bubble["model"]["sphere_pump"] = "published";
  expect_rejected(bubble, "model.sphere_pump");
  Json lammps = sphere_user_case("corrected");
  lammps["model"]["lubrication"] = "lammps";
  lammps["model"]["sphere_slide"] = "full";
  expect_rejected(lammps, "model.sphere_slide");
  Json unknown = sphere_user_case("corrected");
  unknown["model"]["lever_arm"] = "centre";
  expect_rejected(unknown, "model.lever_arm");
}

}  // namespace
}  // namespace froth
