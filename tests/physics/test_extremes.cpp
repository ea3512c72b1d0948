// Issue 7's edge cases that must run or fail precisely: a single particle, a touching pair, and
// coincident centres in the input.
#include "tests/physics/shear_fixtures.hpp"

#include "engine/scenes/scene.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

Json run_inline(const std::string& kind, const Positions& x, double edge) {
  const Case c = load_case({{"scene", "shear"},
                            {"particles", {{"kind", kind}, {"radius", 0.6}, {"positions", positions_json(x)}, {"box", edge}}},
                            {"flow", {{"viscosity", 2.0}}},
                            {"run", {{"strain", 0.05}, {"sample_every", 5}, {"block_strain", 0.01}}}});
  RunContext context;
  return run_shear_scene(c, context);
}

}  // namespace

TEST(Extremes, SingleParticleGivesTheDiluteViscosity) {
  for (const char* kind : {"bubble", "sphere"}) {
    const Json result = run_inline(kind, {Vec3(3, 3, 3)}, 7.0);
    ASSERT_EQ(result["status"], "ok") << kind;
    const double phi = sphere_volume(0.6) / 343.0;
    const double per_phi = std::string(kind) == "bubble" ? 1.0 : 2.5;
    EXPECT_NEAR(result["eta_r"].get<double>(), 1 + per_phi * phi * (1 + 3.64 * phi - 6.95 * phi * phi), 1e-12) << kind;
  }
}

TEST(Extremes, TouchingPairRunsToAFiniteViscosity) {
  for (const char* kind : {"bubble", "sphere"}) {
    const Json result = run_inline(kind, {Vec3(3, 3, 3), Vec3(4.2, 3, 3)}, 7.0);
    ASSERT_EQ(result["status"], "ok") << kind << " " << result.value("reason", "");
    EXPECT_TRUE(result["eta_r"].is_number()) << kind;
    EXPECT_GT(result["eta_r"].get<double>(), 1.0);
  }
}

TEST(Extremes, CoincidentCentresFailWithAPreciseReason) {
  for (const char* kind : {"bubble", "sphere"}) {
    const Json result = run_inline(kind, {Vec3(1, 1, 1), Vec3(3, 3, 3), Vec3(3, 3, 3)}, 7.0);
    EXPECT_EQ(result["status"], "failed") << kind;
    const std::string reason = result.value("reason", "");
    EXPECT_NE(reason.find("particles 1 and 2 coincide"), std::string::npos) << reason;
    EXPECT_TRUE(result["eta_r"].is_null());
  }
}

TEST(Extremes, DeepOverlapInTheInputNamesThePairAndTheLimit) {
  const Json result = run_inline("sphere", {Vec3(3, 3, 3), Vec3(3.5, 3, 3)}, 7.0);  // 0.42 d apart
  EXPECT_EQ(result["status"], "failed");
  const std::string reason = result.value("reason", "");
  EXPECT_NE(reason.find("centre distance 0.417 d between particles 0 and 1"), std::string::npos) << reason;
}
