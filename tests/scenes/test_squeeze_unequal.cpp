// Scene squeeze with two bodies of different radii (particles.radii, docs/polydispersity-laws.md),
// a != 1/2, mu != 1, f != 1: unequal bubbles touch at the contact time of the unequal squeeze law,
// with or without a far field, and that law's contact time agrees with the exact bispherical table
// (tests/reference/data/two_bubble_unequal_squeeze.csv) within its stated accuracy; unequal rigid
// spheres follow the Jeffrey-Onishi lubrication time; the refusals name their keys.
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "engine/core/vec.hpp"
#include "engine/interactions/bubble_squeeze.hpp"
#include "engine/scenes/scene.hpp"
#include "tests/common/unequal_bubble_table.hpp"
#include "tests/scenes/squeeze_fixtures.hpp"

using namespace froth;

namespace {

constexpr double a_1 = 0.3;
constexpr double mu = 1.3;
constexpr double f = 0.7;

using froth::testing::run_squeeze;

Json squeeze_case(const std::string& kind, double a_2, Json model, Json scene_params) {
  return froth::testing::squeeze_case_json({{"kind", kind}, {"radii", {a_1, a_2}}}, std::move(model), mu, std::move(scene_params));
}

// t_c = (1/f) int_0^h0 R_rel dh for R_rel = 2 pi mu a* [ln(a*/h) + C(beta)].
double two_term_contact_time(double a_2, double h0) {
  const double reduced = a_1 * a_2 / (a_1 + a_2);
  return 2 * pi * mu * reduced * h0 / f * (std::log(reduced / h0) + 1 + bubble_squeeze_constant(a_1, a_2));
}

// The exact table's R_rel / (pi mu a1) for one beta, by h/a1 (increasing).
std::map<double, double> exact_r_rel(double beta) {
  std::map<double, double> out;
  for (const auto& row : froth::testing::unequal_bubble_table())
    if (row.beta == beta) out[row.h_over_a1] = row.bubble_r_rel;
  return out;
}

// The exact contact time from h0 = 0.1 a1: the two-term time plus the integral of (R_exact - R_two_term)
// over the table's gaps (trapezoids in ln h; the difference is smooth and small, and below the
// table's 1e-4 a1 it is under 2e-5 of R_rel).
double exact_contact_time(double beta, double h0_over_a1) {
  const double a_2 = beta * a_1, reduced = a_1 * a_2 / (a_1 + a_2);
  const auto two_term = [&](double h) {
    return 2 * pi * mu * reduced * (std::log(reduced / h) + bubble_squeeze_constant(a_1, a_2));
  };
  double correction = 0, previous_s = 0, previous_value = 0;
  bool first = true;
  for (const auto& [h_over_a1, r_rel] : exact_r_rel(beta)) {
    if (h_over_a1 > h0_over_a1 * (1 + 1e-12)) break;
    const double h = h_over_a1 * a_1, s = std::log(h);
    const double value = (r_rel * pi * mu * a_1 - two_term(h)) * h;  // d h = h d s
    if (!first) correction += 0.5 * (value + previous_value) * (s - previous_s);
    first = false;
    previous_s = s;
    previous_value = value;
  }
  return two_term_contact_time(a_2, h0_over_a1 * a_1) + correction / f;
}

}  // namespace

TEST(SqueezeSceneUnequal, UnequalBubblesTouchAtTheUnequalLawsContactTime) {
  for (const double beta : {2.0, 5.0}) {
    const double a_2 = beta * a_1, h0 = 0.1 * a_1;
    for (const std::string far_field : {"none", "bubble"}) {
      const Json result = run_squeeze(squeeze_case("bubble", a_2, {{"h_min", 1e-5 * a_1}, {"far_field", far_field}},
                                                   {{"force", f}, {"initial_gap", h0}}));
      EXPECT_EQ(result["end_reason"], "contact") << beta << " " << far_field;
      ASSERT_TRUE(result["contact_time"].is_number()) << beta << " " << far_field;
      const double t = result["contact_time"];
      const double law = two_term_contact_time(a_2, h0);
      EXPECT_NEAR(t, law, 0.005 * law) << "beta " << beta << " far field " << far_field;
      // Against the exact solution: low by the two-term form's error, under 0.3 h/a1.
      const double exact = exact_contact_time(beta, 0.1);
      EXPECT_LT(t / exact - 1, 0.005) << "beta " << beta << " " << far_field;
      EXPECT_GT(t / exact - 1, -0.3 * 0.1 - 0.005) << "beta " << beta << " " << far_field;
      EXPECT_LT(law / exact - 1, 0.0) << beta;
      // The gap reported is the bodies' own: it closed from h0 to (nearly) contact.
      EXPECT_LT(result["min_gap"].get<double>(), 0.01 * h0) << beta << " " << far_field;
    }
  }
}

TEST(SqueezeSceneUnequal, EqualRadiiAreTheMonodisperseScene) {
  Json equal = squeeze_case("bubble", a_1, {{"h_min", 1e-4 * a_1}}, {{"force", f}, {"initial_gap", 0.2 * a_1}});
  Json mono = equal;
  mono["particles"] = {{"kind", "bubble"}, {"radius", a_1}};
  const Json x = run_squeeze(equal), y = run_squeeze(mono);
  EXPECT_EQ(x["case_id"], y["case_id"]);
  EXPECT_EQ(x["contact_time"], y["contact_time"]);
}

// int a_sq dh for the Jeffrey-Onishi squeeze of radii a1, a2 (s = a1 + a2, p = a1 a2, K = s/2):
// a_sq = 6 pi mu [p^2/(s^2 h) + c2 ln(K/h) + c3 (h/K) ln(K/h)].
double unequal_full_antiderivative(double a_2, double h) {
  const double s = a_1 + a_2, p = a_1 * a_2, K = s / 2;
  const double c2 = p * (s * s + 5 * p) / (5 * s * s * s);
  const double c3 = (s * s * s * s + 14 * s * s * p - 63 * p * p) / (42 * s * s * s);
  const double log_term = std::log(K / h);
  return 6 * pi * mu *
         (p * p / (s * s) * std::log(h) + c2 * (h * log_term + h) + c3 / K * (h * h / 2 * log_term + h * h / 4));
}

TEST(SqueezeSceneUnequal, UnequalSpheresFollowTheJeffreyOnishiLubricationTime) {
  const double a_2 = 2.5 * a_1, mean = (a_1 + a_2) / 2, h0 = 0.5 * a_1;
  const Json result = run_squeeze(squeeze_case("sphere", a_2, {{"lubrication", "full"}, {"h_min", 2e-5 * a_1}},
                                               {{"force", f}, {"initial_gap", h0}, {"end_gap", 1e-3 * a_1}}));
  EXPECT_EQ(result["end_reason"], "end_gap");
  EXPECT_DOUBLE_EQ(result["case"]["particles"]["radius"].get<double>(), mean);
  const double i0 = unequal_full_antiderivative(a_2, h0);
  int checked = 0;
  for (const auto& sample : result["gap_series"]) {
    const double t = sample[0], h = sample[1];
    if (h < 1e-3 * a_1 || t == 0) continue;
    const double expected = (i0 - unequal_full_antiderivative(a_2, h)) / f;
    EXPECT_NEAR(t, expected, 5e-3 * expected) << "at h/a1 = " << h / a_1;
    ++checked;
  }
  EXPECT_GE(checked, 200);
}

TEST(SqueezeSceneUnequal, PublishedSpheresAndAnInvalidInitialGapAreRefused) {
  try {
    run_squeeze_scene(load_case(squeeze_case("sphere", 2 * a_1, {{"preset", "published"}}, {{"force", f}})), RunContext{});
    FAIL() << "published spheres with two radii ran";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "model.lubrication");
  }
  // Bubble `exact` with the rigid far field: a_sq > 0 only below a* exp(C(5) - 3) = 0.143 (0.48 a1) at beta 5,
  // while the reference pair (the mean radius 0.9) would allow 0.57.
  try {
    run_squeeze_scene(load_case(squeeze_case("bubble", 5 * a_1, {{"far_field", "rigid"}},
                                             {{"force", f}, {"initial_gap", 0.2}})),
                      RunContext{});
    FAIL() << "an initial gap beyond the pair's validity ran";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "scene_params.initial_gap");
  }
}
