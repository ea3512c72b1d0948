// Scene push (the paper's Figs 6-8): four bubbles, one pushed through a gate of two. The paper's
// (eps, sigma) pairs are at d = 1; here every length is scaled by s = 2a (energies by s^3, forces by
// s^2) so that a != 1/2 gives the same geometry, and mu != 1 only stretches time.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "engine/scenes/scene.hpp"
#include "tests/common/scratch_dir.hpp"

using namespace froth;

namespace {

struct LjPair {
  double epsilon, sigma;  // at d = 1
};

// The paper's five pairs (Fig. 7) and its "too much overlap" pair (Fig. 6).
const std::vector<LjPair> paper_pairs = {{0.001, 0.9}, {0.008, 0.9}, {0.01, 0.85}, {0.1, 0.85}, {0.1, 0.9}, {0.01, 0.2}};

// The default LJ cutoff 2.5 sigma (2.25 d at sigma = 0.9 d) plus the neighbour skin exceeds half the
// box's 4 d edge, which the engine's minimum-image pair search refuses: cut at 1.8 d at most, which
// drops the attractive tail beyond it (the force there is -0.17 eps/d at sigma = 0.9 d).
constexpr double max_lj_cutoff_d = 1.8;

Json push_case(const std::string& preset, LjPair lj, double a, double mu) {
  const double s = 2 * a;
  const double cutoff = std::min(2.5 * lj.sigma, max_lj_cutoff_d) * s;
  return {{"scene", "push"},
          {"particles", {{"kind", "bubble"}, {"radius", a}}},
          {"model", {{"preset", preset}, {"lj", {{"epsilon", lj.epsilon * s * s * s}, {"sigma", lj.sigma * s}, {"cutoff", cutoff}}}}},
          {"flow", {{"viscosity", mu}}},
          {"run", {{"dt", 0.002 * mu}}},
          {"scene_params", {{"force", 1.0 * s * s}}}};
}

Json run_push_uncached(const Json& user_case, const std::string& out_dir = "") {
  RunContext context;
  context.out_dir = out_dir;
  const Json result = run_push_scene(load_case(user_case), context);
  EXPECT_EQ(result["status"], "ok") << result["reason"];
  return result;
}

// Several tests look at the same run: each case runs once.
Json run_push(const Json& user_case) {
  static std::map<std::string, Json> results;
  const std::string key = user_case.dump();
  if (!results.contains(key)) results[key] = run_push_uncached(user_case);
  return results[key];
}

double min_distance(const Json& result) { return result["outcome"]["min_distance_ever"]; }

}  // namespace

TEST(PushScene, WeakShortRangedAttractionLetsThePairOverlapTooMuch) {
  // sigma = 0.2 d: the LJ core sits far inside contact, only the capped elastic force resists.
  const Json result = run_push(push_case("corrected", {0.01, 0.2}, 0.4, 1.3));
  EXPECT_TRUE(result["outcome"]["passed_through"]);
  EXPECT_LT(min_distance(result), 0.9);
  EXPECT_EQ(result["outcome"]["classification"], "overlap too much");
  EXPECT_NEAR(result["outcome"]["max_overlap_depth"].get<double>(), 1 - min_distance(result), 1e-12);
}

TEST(PushScene, StrongLongerRangedRepulsionActsLikeHardSpheres) {
  const Json result = run_push(push_case("corrected", {0.1, 0.9}, 0.4, 1.3));
  EXPECT_TRUE(result["outcome"]["passed_through"]);
  EXPECT_GE(min_distance(result), 0.9);
  EXPECT_FALSE(result["outcome"]["outer_pair_touched"]);
  EXPECT_EQ(result["outcome"]["classification"], "hard-sphere like");
}

TEST(PushScene, StrongerRepulsionAtOneSigmaKeepsTheBubblesFurtherApart) {
  double previous = 0;
  for (const double epsilon : {0.001, 0.008, 0.1}) {
    const double distance = min_distance(run_push(push_case("corrected", {epsilon, 0.9}, 0.4, 1.3)));
    EXPECT_GT(distance, previous) << "epsilon " << epsilon;
    previous = distance;
  }
}

TEST(PushScene, ScaledCaseGivesTheSameGeometry) {
  // physics.md 1: lengths x s, forces x s^2, energies x s^3; mu only rescales time.
  const Json unit = run_push(push_case("corrected", {0.008, 0.9}, 0.5, 1.0));
  const Json scaled = run_push(push_case("corrected", {0.008, 0.9}, 0.4, 1.3));
  EXPECT_NEAR(min_distance(scaled), min_distance(unit), 1e-6);
  EXPECT_EQ(scaled["outcome"]["classification"], unit["outcome"]["classification"]);
  EXPECT_NEAR(scaled["final_time"].get<double>(), 1.3 * unit["final_time"].get<double>(), 1e-9);
}

TEST(PushScene, FramesAndTrajectoryCoverTheRun) {
  const froth::testing::ScratchDir scratch("froth-test-push-", "frames");
  const auto& dir = scratch.dir;
  const Json result = run_push_uncached(push_case("published", {0.008, 0.9}, 0.4, 1.3), dir.string());
  const Json& frames = result["frames"];
  EXPECT_GE(frames.size(), 200u);
  EXPECT_LE(frames.size(), 401u);
  EXPECT_EQ(frames.front()["time"], 0.0);
  EXPECT_FALSE(frames.front()["passed_through"]);
  EXPECT_TRUE(frames.back()["passed_through"]);
  EXPECT_EQ(frames.back()["step"], result["steps"]);
  // Start: pushed bubble 1.05 d from the second one, the gate pair at 1.1 d (surface gap 0.1 d).
  EXPECT_NEAR(frames.front()["pair_min_distance"]["0-1"].get<double>(), 1.05 * 0.8, 1e-12);
  EXPECT_NEAR(frames.front()["pair_min_distance"]["2-3"].get<double>(), 1.1 * 0.8, 1e-12);
  double overall_min = INFINITY;
  for (const auto& frame : frames)
    for (const auto& [pair, distance] : frame["pair_min_distance"].items()) overall_min = std::min(overall_min, distance.get<double>());
  EXPECT_DOUBLE_EQ(overall_min / 0.8, min_distance(result));
  ASSERT_TRUE(result.contains("trajectory"));
  EXPECT_EQ(result["trajectory"]["frames"], frames.size());
  EXPECT_TRUE(std::filesystem::exists(dir / "trajectory.h5md"));
  EXPECT_TRUE(std::filesystem::exists(dir / "trajectory.xdmf"));
}

// The full table of docs/scenes.md: both presets, all six pairs. Not part of the fast suite; run with
//   build/tests/test_scenes --gtest_filter='PushTable.*' --gtest_also_run_disabled_tests
TEST(PushTable, DISABLED_PrintPaperPairs) {
  // Long enough to pass and watch the gate afterwards, short of the pair meeting the gate again
  // through the periodic x boundary; times scale with the far-field drag (rigid 1.5 x bubble).
  std::printf("| preset | eps | sigma | passed | min distance (d) | gate closest (d) | max deflection (a) | class | t passed |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const char* preset : {"corrected", "published"}) {
    const double table_duration = std::string(preset) == "corrected" ? 120 : 180;
    for (const LjPair& lj : paper_pairs) {
      Json user_case = push_case(preset, lj, 0.5, 1.0);
      user_case["scene_params"]["duration"] = table_duration;  // a pair held at the gate would run for ever
      const Json r = run_push_uncached(user_case);
      double deflection = 0, passed_at = NAN;
      for (const auto& frame : r["frames"]) {
        deflection = std::max(deflection, frame["max_deflection"].get<double>());
        if (std::isnan(passed_at) && frame["passed_through"].get<bool>()) passed_at = frame["time"];
      }
      std::printf("| %s | %g | %g | %s | %.4f | %.4f | %.4f | %s | %.1f |\n", preset, lj.epsilon, lj.sigma,
                  r["outcome"]["passed_through"].get<bool>() ? "yes" : "no", min_distance(r),
                  r["outcome"]["gate_min_distance"].get<double>(), deflection / 0.5,
                  r["outcome"]["classification"].get<std::string>().c_str(), passed_at);
      std::fflush(stdout);
    }
  }
}
