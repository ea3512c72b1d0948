// The diagnostic of the mixed-radius clamp (docs/polydispersity-laws.md, "Validity"): a lubricated
// pair beyond its own near-field validity inside h_cut has each coefficient that would be <= 0 set
// to zero, and the shear result reports how many pairs that happened to (pairs_with_zeroed_coefficient,
// docs/outputs.md). Monodisperse cases never clamp (their h_cut is validated) and report 0.
#include "engine/scenes/scene.hpp"
#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

Json lognormal_spheres(double sd, double h_cut) {
  return {{"scene", "shear"},
          {"seed", 3},
          {"particles",
           {{"kind", "sphere"},
            {"phi", 0.3},
            {"count", 300},
            {"radius", {{"distribution", "lognormal"}, {"mean", 0.5}, {"sd", sd}}}}},
          {"model", {{"h_cut", h_cut}}},
          {"run", {{"dt", 1e-3}, {"strain", 0.005}, {"sample_every", 1}, {"steady_from", 0.0}, {"block_strain", 0.0025}}}};
}

}  // namespace

// Two spheres of radius 0.2 at gap 0.3: xi = 2h/(a_1 + a_2) = 1.5 > 1, so ln(1/xi) < 0 and the slide
// and pump are clamped; a small sphere at gap 0.1 from a large one (xi = 0.2) is not.
TEST(ZeroedCoefficients, CountsTheLubricatedPairsBeyondTheirOwnValidity) {
  const std::vector<double> radii = {0.2, 0.2, 0.8};
  const Positions x = {Vec3(1.0, 1.0, 1.0), Vec3(1.7, 1.0, 1.0), Vec3(1.0, 2.1, 1.0)};
  Json j = {{"scene", "shear"},
            {"particles", {{"kind", "sphere"}, {"radius", 0.4}, {"positions", positions_json(x)}, {"box", 6.0}}},
            {"model", {{"h_cut", 0.35}}},
            {"run", {{"dt", 1e-3}, {"strain", 0.01}, {"max_overlap_distance", 0.1}}}};
  const Case c = load_case(j);
  Dynamics d(c, box_of(c), x, radii);
  d.step(/*measure_stress=*/true);
  EXPECT_EQ(d.pair_statistics().pairs_with_zeroed_coefficient, 1);
}

TEST(ZeroedCoefficients, ALognormalCaseWithRadiiBelowTheCutoffReportsThem) {
  const Json result = run_shear_scene(load_case(lognormal_spheres(0.25, 0.45)), RunContext{});
  ASSERT_EQ(result["status"], "ok") << result["reason"];
  // Radii below h_cut: pairs of them reach xi = 2h/(a_1 + a_2) > 1 inside the cutoff.
  EXPECT_LT(result["configuration"]["radius_statistics"]["min"].get<double>(), 0.45);
  EXPECT_GT(result["pairs_with_zeroed_coefficient"]["max"].get<int>(), 0);
  EXPECT_GT(result["pairs_with_zeroed_coefficient"]["mean"].get<double>(), 0.0);
}

TEST(ZeroedCoefficients, AMonodisperseCaseReportsNone) {
  Json user = lognormal_spheres(0.25, 0.45);
  user["particles"]["radius"] = 0.5;
  const Json result = run_shear_scene(load_case(user), RunContext{});
  ASSERT_EQ(result["status"], "ok") << result["reason"];
  EXPECT_EQ(result["pairs_with_zeroed_coefficient"], Json({{"max", 0}, {"mean", 0.0}}));
}
