// Defaults of resolve_case for each (preset, kind, scene) and their precedence (physics.md 1, 9, 13).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/case/case.hpp"
#include "engine/case/presets.hpp"
#include "engine/core/vec.hpp"

namespace froth {
namespace {

// a != 1/2 so that a default written as a plain number instead of a multiple of a shows.
constexpr double a = 0.35;

Json shear_case(const std::string& kind, const std::string& preset = "corrected") {
  return {{"scene", "shear"},
          {"particles", {{"kind", kind}, {"radius", a}, {"phi", 0.3}, {"count", 200}}},
          {"model", {{"preset", preset}}}};
}

TEST(CaseDefaults, CorrectedBubbles) {
  const Json r = resolve_case(shear_case("bubble"));
  const Json& m = r["model"];
  EXPECT_EQ(m["bubble_squeeze"], "exact");
  EXPECT_FALSE(m.contains("lubrication"));
  EXPECT_EQ(m["far_field"], "bubble");
  EXPECT_EQ(m["gap_floor"], "always");
  EXPECT_DOUBLE_EQ(m["h_min"].get<double>(), 0.01 * a);
  EXPECT_DOUBLE_EQ(m["h_cut"].get<double>(), 0.5 * a);
  EXPECT_DOUBLE_EQ(m["lj"]["epsilon"].get<double>(), 0.008);
  EXPECT_DOUBLE_EQ(m["lj"]["sigma"].get<double>(), 1.8 * a);
  EXPECT_DOUBLE_EQ(m["lj"]["cutoff"].get<double>(), 2.5 * 1.8 * a);
  EXPECT_DOUBLE_EQ(m["elastic"]["E"].get<double>(), 100);
  EXPECT_DOUBLE_EQ(m["elastic"]["delta_max"].get<double>(), 0.05 * a);
  EXPECT_EQ(m["elastic"]["onset"], "film");
  EXPECT_EQ(m["elastic"]["sign"], "repulsive");
  EXPECT_TRUE(m["repulsion"].is_null());
  EXPECT_DOUBLE_EQ(r["run"]["max_overlap_distance"].get<double>(), 0.5 * 2 * a);
}

TEST(CaseDefaults, PublishedBubbles) {
  const Json m = resolve_case(shear_case("bubble", "published"))["model"];
  EXPECT_EQ(m["preset"], "published");
  EXPECT_EQ(m["bubble_squeeze"], "published");
  EXPECT_EQ(m["far_field"], "rigid");
  EXPECT_EQ(m["gap_floor"], "overlap");
  EXPECT_EQ(m["elastic"]["onset"], "overlap");
  EXPECT_EQ(m["elastic"]["sign"], "published");
  EXPECT_DOUBLE_EQ(m["lj"]["epsilon"].get<double>(), 0.008);
  EXPECT_TRUE(m["repulsion"].is_null());
}

TEST(CaseDefaults, CorrectedSpheres) {
  const Json r = resolve_case(shear_case("sphere"));
  const Json& m = r["model"];
  EXPECT_EQ(m["lubrication"], "full");
  EXPECT_FALSE(m.contains("bubble_squeeze"));
  EXPECT_EQ(m["far_field"], "rigid");
  EXPECT_EQ(m["gap_floor"], "always");
  EXPECT_TRUE(m["lj"].is_null());
  EXPECT_TRUE(m["elastic"].is_null());
  EXPECT_DOUBLE_EQ(m["repulsion"]["strength"].get<double>(), 50);
  EXPECT_DOUBLE_EQ(m["repulsion"]["kappa"].get<double>(), 50 / a);
  EXPECT_DOUBLE_EQ(m["repulsion"]["range"].get<double>(), 0.12 * a);
  EXPECT_DOUBLE_EQ(r["run"]["max_overlap_distance"].get<double>(), 0.9 * 2 * a);
}

TEST(CaseDefaults, PublishedSpheres) {
  const Json m = resolve_case(shear_case("sphere", "published"))["model"];
  EXPECT_EQ(m["lubrication"], "published");
  EXPECT_EQ(m["far_field"], "rigid");
  EXPECT_EQ(m["gap_floor"], "always");
  EXPECT_TRUE(m["repulsion"].is_null());
  EXPECT_TRUE(m["lj"].is_null());
}

TEST(CaseDefaults, RunSolverOutputSeed) {
  const Json r = resolve_case(shear_case("bubble"));
  EXPECT_EQ(r["seed"], 1);
  EXPECT_DOUBLE_EQ(r["flow"]["shear_rate"].get<double>(), 1);
  EXPECT_DOUBLE_EQ(r["flow"]["viscosity"].get<double>(), 1);
  EXPECT_DOUBLE_EQ(r["run"]["dt"].get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(r["run"]["strain"].get<double>(), 10);
  EXPECT_DOUBLE_EQ(r["run"]["steady_from"].get<double>(), 2);
  EXPECT_DOUBLE_EQ(r["run"]["block_strain"].get<double>(), 1);
  EXPECT_DOUBLE_EQ(r["run"]["density"].get<double>(), 1);
  EXPECT_EQ(r["run"]["integrator"], "euler");
  EXPECT_EQ(r["run"]["sample_every"], 10);
  EXPECT_DOUBLE_EQ(r["solver"]["tolerance"].get<double>(), 1e-6);
  EXPECT_EQ(r["solver"]["max_iterations"], 1000);
  EXPECT_EQ(r["output"]["trajectory_every"], 0);
  EXPECT_EQ(r["output"]["checkpoint_every"], 0);
  EXPECT_EQ(r["scene_params"], Json::object());
}

TEST(CaseDefaults, SteadyFromFollowsTheResolvedStrain) {
  Json user = shear_case("bubble");
  user["run"]["strain"] = 35;
  EXPECT_DOUBLE_EQ(resolve_case(user)["run"]["steady_from"].get<double>(), 7);
}

TEST(CaseDefaults, CountAndPhiGiveACubicBox) {
  const Json p = resolve_case(shear_case("bubble"))["particles"];
  const double edge = std::cbrt(200 * sphere_volume(a) / 0.3);
  ASSERT_EQ(p["box_lengths"].size(), 3u);
  for (const auto& length : p["box_lengths"]) EXPECT_NEAR(length.get<double>(), edge, 1e-12 * edge);
  EXPECT_EQ(p["count"], 200);
  EXPECT_FALSE(p.contains("box"));
}

TEST(CaseDefaults, BoxAndReplicateFollowThePaperConstruction) {
  const Json user = {{"scene", "shear"},
                     {"particles", {{"kind", "sphere"}, {"radius", a}, {"phi", 0.2}, {"box", 10 * a}, {"replicate", 3}}}};
  const Json p = resolve_case(user)["particles"];
  const double base = 10 * a;
  const long per_box = std::lround(0.2 * base * base * base / sphere_volume(a));
  EXPECT_EQ(p["count"].get<long>(), per_box * 27);
  for (const auto& length : p["box_lengths"]) EXPECT_DOUBLE_EQ(length.get<double>(), 3 * base);
  EXPECT_EQ(p["replicate"], 3);
  Json no_replicate = user;
  no_replicate["particles"].erase("replicate");
  EXPECT_EQ(resolve_case(no_replicate)["particles"]["replicate"], 1);
}

TEST(CaseDefaults, InlinePositionsTakeANumberOrThreeLengths) {
  Json user = {{"scene", "shear"},
               {"particles", {{"kind", "bubble"}, {"radius", a}, {"positions", {{0, 0, 0}, {1, 0.5, 0}}}, {"box", 4}}}};
  const Json cubic = resolve_case(user)["particles"];
  EXPECT_EQ(cubic["count"], 2);
  EXPECT_EQ(cubic["box_lengths"], Json({4.0, 4.0, 4.0}));
  EXPECT_DOUBLE_EQ(cubic["phi"].get<double>(), 2 * sphere_volume(a) / 64);
  EXPECT_FALSE(cubic.contains("box"));
  user["particles"]["box"] = {4, 5, 6};
  const Json box = resolve_case(user)["particles"];
  EXPECT_EQ(box["box_lengths"], Json({4.0, 5.0, 6.0}));
  EXPECT_DOUBLE_EQ(box["phi"].get<double>(), 2 * sphere_volume(a) / 120);
}

TEST(CaseDefaults, SqueezeScene) {
  for (const std::string kind : {"bubble", "sphere"}) {
    const Json r = resolve_case({{"scene", "squeeze"}, {"particles", {{"kind", kind}, {"radius", a}}}});
    const Json& m = r["model"];
    EXPECT_EQ(m["far_field"], "none") << kind;
    EXPECT_TRUE(m["h_cut"].is_null());
    EXPECT_TRUE(m["lj"].is_null());
    EXPECT_TRUE(m["elastic"].is_null());
    EXPECT_TRUE(m["repulsion"].is_null());
    EXPECT_EQ(r["particles"]["count"], 2);
    EXPECT_EQ(r["particles"]["box_lengths"], Json::array());
    EXPECT_DOUBLE_EQ(r["particles"]["phi"].get<double>(), 0);
    EXPECT_DOUBLE_EQ(r["flow"]["shear_rate"].get<double>(), 0);
    EXPECT_DOUBLE_EQ(r["run"]["max_overlap_distance"].get<double>(), 0);
    EXPECT_FALSE(r["run"].contains("strain"));
    const Json& s = r["scene_params"];
    EXPECT_DOUBLE_EQ(s["force"].get<double>(), 1);
    EXPECT_DOUBLE_EQ(s["initial_gap"].get<double>(), a);
    EXPECT_TRUE(s["duration"].is_null());
    if (kind == "sphere")
      EXPECT_DOUBLE_EQ(s["end_gap"].get<double>(), 1e-3 * a);
    else
      EXPECT_FALSE(s.contains("end_gap"));
    const Case typed = case_from_resolved(r);
    EXPECT_TRUE(std::isinf(typed.model.h_cut));
    EXPECT_TRUE(typed.particles.box_lengths.empty());
  }
}

TEST(CaseDefaults, PushScene) {
  for (const std::string preset : {"corrected", "published"}) {
    const Json r = resolve_case(
        {{"scene", "push"}, {"particles", {{"kind", "bubble"}, {"radius", a}}}, {"model", {{"preset", preset}}}});
    EXPECT_EQ(r["model"]["far_field"], preset == "corrected" ? "bubble" : "rigid");
    EXPECT_EQ(r["particles"]["count"], 4);
    const Json expected_box = {16 * a, 8 * a, 8 * a};
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(r["particles"]["box_lengths"][i].get<double>(), expected_box[i].get<double>());
    EXPECT_DOUBLE_EQ(r["flow"]["shear_rate"].get<double>(), 0);
    EXPECT_DOUBLE_EQ(r["run"]["max_overlap_distance"].get<double>(), 0);
    EXPECT_DOUBLE_EQ(r["scene_params"]["force"].get<double>(), 1);
    EXPECT_TRUE(r["scene_params"]["duration"].is_null());
  }
}

TEST(CasePrecedence, AKeySetInTheCaseOverridesItsPreset) {
  Json user = shear_case("bubble", "published");
  user["model"]["far_field"] = "bubble";
  user["model"]["gap_floor"] = "always";
  user["model"]["elastic"] = {{"sign", "repulsive"}};
  const Json m = resolve_case(user)["model"];
  EXPECT_EQ(m["far_field"], "bubble");
  EXPECT_EQ(m["gap_floor"], "always");
  EXPECT_EQ(m["elastic"]["sign"], "repulsive");
  EXPECT_EQ(m["elastic"]["onset"], "overlap");  // still the preset's
  EXPECT_EQ(m["bubble_squeeze"], "published");
}

TEST(CasePrecedence, AKeySetInTheCaseOverridesTheScene) {
  const Json r = resolve_case({{"scene", "squeeze"},
                               {"particles", {{"kind", "bubble"}, {"radius", a}}},
                               {"model", {{"far_field", "bubble"}, {"h_cut", 0.4 * a}}},
                               {"run", {{"max_overlap_distance", 0.2}}}});
  EXPECT_EQ(r["model"]["far_field"], "bubble");
  EXPECT_DOUBLE_EQ(r["model"]["h_cut"].get<double>(), 0.4 * a);
  EXPECT_DOUBLE_EQ(r["run"]["max_overlap_distance"].get<double>(), 0.2);
}

TEST(CaseMerging, AnObjectValueMergesWithTheDefaultObject) {
  Json user = shear_case("bubble");
  user["model"]["lj"] = {{"epsilon", 0.1}};
  const Json lj = resolve_case(user)["model"]["lj"];
  EXPECT_DOUBLE_EQ(lj["epsilon"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(lj["sigma"].get<double>(), 1.8 * a);
}

TEST(CaseMerging, LjCutoffFollowsAUserSigma) {
  Json user = shear_case("bubble");
  user["model"]["lj"] = {{"sigma", 0.3}};
  EXPECT_DOUBLE_EQ(resolve_case(user)["model"]["lj"]["cutoff"].get<double>(), 0.75);
  user["model"]["lj"]["cutoff"] = 0.5;
  EXPECT_DOUBLE_EQ(resolve_case(user)["model"]["lj"]["cutoff"].get<double>(), 0.5);
}

TEST(CaseMerging, AForceOffByDefaultMergesWithItsTemplate) {
  Json user = shear_case("sphere");
  user["model"]["elastic"] = {{"E", 20}};
  user["model"]["lj"] = Json::object();
  const Json m = resolve_case(user)["model"];
  EXPECT_DOUBLE_EQ(m["elastic"]["E"].get<double>(), 20);
  EXPECT_DOUBLE_EQ(m["elastic"]["delta_max"].get<double>(), 0.05 * a);
  EXPECT_DOUBLE_EQ(m["lj"]["sigma"].get<double>(), 1.8 * a);
  Json bubbles = shear_case("bubble");
  bubbles["model"]["repulsion"] = {{"strength", 5}};
  const Json repulsion = resolve_case(bubbles)["model"]["repulsion"];
  EXPECT_DOUBLE_EQ(repulsion["strength"].get<double>(), 5);
  EXPECT_DOUBLE_EQ(repulsion["kappa"].get<double>(), 50 / a);
}

TEST(CaseMerging, NullTurnsAForceOff) {
  Json user = shear_case("bubble");
  user["model"]["lj"] = nullptr;
  user["model"]["elastic"] = {{"E", 0}};
  const Json m = resolve_case(user)["model"];
  EXPECT_TRUE(m["lj"].is_null());
  EXPECT_TRUE(m["elastic"].is_null());
}

TEST(CaseTyped, CaseFromResolvedReadsEveryField) {
  Json user = shear_case("sphere");
  user["seed"] = 42;
  user["model"]["lj"] = {{"epsilon", 0.2}};
  user["run"] = {{"dt", 0.002}, {"integrator", "midpoint"}, {"sample_every", 7}};
  user["solver"] = {{"tolerance", 1e-8}, {"max_iterations", 77}};
  user["output"] = {{"trajectory_every", 100}, {"checkpoint_every", 1000}};
  user["flow"] = {{"shear_rate", 0.05}, {"viscosity", 2.5}};
  const Case c = load_case(user);
  EXPECT_EQ(c.scene, "shear");
  EXPECT_EQ(c.seed, 42u);
  EXPECT_FALSE(c.is_bubble());
  EXPECT_DOUBLE_EQ(c.particles.radius, a);
  EXPECT_DOUBLE_EQ(c.particles.phi, 0.3);
  EXPECT_EQ(c.particles.count, 200);
  EXPECT_EQ(c.particles.box_lengths.size(), 3u);
  EXPECT_EQ(c.model.lubrication, "full");
  EXPECT_EQ(c.model.far_field, "rigid");
  EXPECT_DOUBLE_EQ(c.model.h_cut, 0.5 * a);
  const Json* lj = c.model.direct_force("lj");
  ASSERT_TRUE(lj);
  EXPECT_DOUBLE_EQ(lj->at("epsilon").get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(lj->at("cutoff").get<double>(), 2.5 * 1.8 * a);
  EXPECT_FALSE(c.model.direct_force("elastic"));
  const Json* repulsion = c.model.direct_force("repulsion");
  ASSERT_TRUE(repulsion);
  EXPECT_DOUBLE_EQ(repulsion->at("kappa").get<double>(), 50 / a);
  EXPECT_DOUBLE_EQ(c.flow.shear_rate, 0.05);
  EXPECT_DOUBLE_EQ(c.flow.viscosity, 2.5);
  EXPECT_DOUBLE_EQ(c.run.dt, 0.002);
  EXPECT_EQ(c.run.integrator, "midpoint");
  EXPECT_EQ(c.run.sample_every, 7);
  EXPECT_DOUBLE_EQ(c.run.strain, 10);
  EXPECT_DOUBLE_EQ(c.run.steady_from, 2);
  EXPECT_DOUBLE_EQ(c.solver.tolerance, 1e-8);
  EXPECT_EQ(c.solver.max_iterations, 77);
  EXPECT_EQ(c.output.trajectory_every, 100);
  EXPECT_EQ(c.output.checkpoint_every, 1000);
  EXPECT_EQ(c.resolved, resolve_case(user));
  EXPECT_EQ(c.case_id, case_id(c.resolved));
  EXPECT_EQ(c.case_id.size(), 16u);
}

TEST(CaseTyped, ResolvingAResolvedCaseChangesNothing) {
  const std::vector<Json> cases = {
      shear_case("bubble"),
      shear_case("sphere", "published"),
      {{"scene", "shear"}, {"particles", {{"kind", "sphere"}, {"radius", a}, {"phi", 0.2}, {"box", 4}, {"replicate", 2}}}},
      {{"scene", "shear"}, {"particles", {{"kind", "bubble"}, {"positions", {{0, 0, 0}, {1.5, 0, 0}}}, {"box", {3, 4, 5}}}}},
      {{"scene", "squeeze"}, {"particles", {{"kind", "sphere"}, {"radius", a}}}},
      {{"scene", "push"}, {"particles", {{"kind", "bubble"}, {"radius", a}}}},
  };
  for (const auto& user : cases) {
    const Json once = resolve_case(user);
    EXPECT_EQ(resolve_case(once), once) << user.dump();
  }
}

TEST(CaseLimits, CoefficientSignLimits) {
  EXPECT_DOUBLE_EQ(lubrication_xi_limit(ParticleKind::sphere, "full", "rigid"), 1.0);
  const double c0_constant = 2 * (euler_gamma + std::log(2.0));
  EXPECT_NEAR(std::log(lubrication_xi_limit(ParticleKind::bubble, "exact", "bubble")), 0.5407, 1e-4);
  EXPECT_NEAR(std::log(lubrication_xi_limit(ParticleKind::bubble, "exact", "rigid")), -0.4593, 1e-4);
  EXPECT_NEAR(std::log(lubrication_xi_limit(ParticleKind::bubble, "exact", "none")), c0_constant, 1e-12);
  EXPECT_NEAR(lubrication_xi_limit(ParticleKind::bubble, "exact", "rigid"), 0.632, 1e-3);
  EXPECT_NEAR(std::log(lubrication_xi_limit(ParticleKind::bubble, "published", "rigid")), c0_constant, 1e-12);
}

}  // namespace
}  // namespace froth

namespace froth {
namespace {

TEST(CaseLimits, SphereSqueezeLimitIsTheRootOfASq) {
  const double xi = squeeze_xi_limit(ParticleKind::sphere, "full", "none");
  const auto a_sq = [](double x) { return 1 / (4 * x) - (9.0 / 40) * std::log(x) - (3.0 / 112) * x * std::log(x); };
  EXPECT_NEAR(xi, 1.71, 0.005);
  EXPECT_GT(a_sq(xi * (1 - 1e-9)), 0);
  EXPECT_LT(a_sq(xi * (1 + 1e-9)), 0);
  EXPECT_DOUBLE_EQ(squeeze_xi_limit(ParticleKind::sphere, "published", "none"), xi);
  const double lammps = squeeze_xi_limit(ParticleKind::sphere, "lammps", "none");
  EXPECT_NEAR(1 / (4 * lammps), (9.0 / 40) * std::log(lammps), 1e-12);
  EXPECT_DOUBLE_EQ(squeeze_xi_limit(ParticleKind::bubble, "exact", "rigid"),
                   lubrication_xi_limit(ParticleKind::bubble, "exact", "rigid"));
}

}  // namespace
}  // namespace froth

namespace froth {
namespace {

TEST(CaseDefaults, TidyDefaultsOnlyRemoveRoundingArtefacts) {
  EXPECT_EQ(tidy_default(1.8 * 0.4), 0.72);
  EXPECT_EQ(tidy_default(50 / 0.35), 50 / 0.35);
  EXPECT_EQ(tidy_default(0.1 + 0.2), 0.3);
  EXPECT_EQ(tidy_default(1.0 / 3.0), 1.0 / 3.0);
}

}  // namespace
}  // namespace froth
