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

// Two particles touching along x (r = 2a = 1.2, floored gap h_min = 0.01 a), a = 0.6, mu = 2, gdot = 1.
// Along x, n E n = 0: no squeeze drive, and the direct forces (along x) have no xy virial.
// Bubbles (squeeze only) therefore feel nothing from the flow: U' = 0, the pair stays on the x axis
// while the direct forces push it apart along x, and eta_r = 1 + stresslet for the whole run.
// Spheres feel the slide drive 2 l P E n = l gdot e_y. By symmetry U'_1 = -U'_2 = u e_y and
// W'_1 = W'_2 = w e_z; with Q = 2u + 2 l w - l gdot the force and torque balances
// R0 u = -a_sh Q, RT0 w = -a_sh l Q give Q = -l gdot / (1 + 2 a_sh (1/R0 + l^2/RT0)), the pair force
// on 1 f_y = -a_sh Q and Sigma_xy = 2a f_y / V at the first evaluation (the series' first sample).
TEST(Extremes, TouchingPairRunsToTheViscosityTheTwoBodyBalanceGives) {
  const double a = 0.6, mu = 2.0, V = 343.0;
  const double phi = 2 * sphere_volume(a) / V;
  for (const char* kind : {"bubble", "sphere"}) {
    const Json result = run_inline(kind, {Vec3(3, 3, 3), Vec3(4.2, 3, 3)}, 7.0);
    ASSERT_EQ(result["status"], "ok") << kind << " " << result.value("reason", "");
    const bool sphere = std::string(kind) == "sphere";
    const double dilute = 1 + (sphere ? 2.5 : 1.0) * phi * (1 + 3.64 * phi - 6.95 * phi * phi);
    if (!sphere) {
      for (const Json& sample : result["series"]) EXPECT_NEAR(sample[1].get<double>(), dilute, 1e-12);
      EXPECT_NEAR(result["eta_r"].get<double>(), dilute, 1e-12);
      continue;
    }
    const double l = a, a_sh = pi * mu * a * std::log(100.0);
    const double drag = 6 * pi * mu * a * (1 + 2.725 * phi - 6.583 * phi * phi);
    const double spin = 8 * pi * mu * a * a * a * (1 + 0.749 * phi - 2.469 * phi * phi);
    const double Q = -l / (1 + 2 * a_sh * (1 / drag + l * l / spin));
    const double expected = dilute + 2 * a * (-a_sh * Q) / (V * mu);
    EXPECT_NEAR(result["series"][0][1].get<double>(), expected, 1e-6 * expected);
    EXPECT_GT(result["eta_r"].get<double>(), dilute);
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
