// Scene squeeze against the two-body analytic checks of physics.md 10, at a != 1/2, mu != 1, f != 1.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/vec.hpp"
#include "engine/scenes/scene.hpp"
#include "tests/scenes/squeeze_fixtures.hpp"

using namespace froth;

namespace {

constexpr double a = 0.4;
constexpr double mu = 1.3;
constexpr double f = 0.7;
constexpr double gamma_e = 0.57721566490153286;

using froth::testing::run_squeeze;

Json squeeze_case(const std::string& kind, Json model, Json scene_params) {
  return froth::testing::squeeze_case_json({{"kind", kind}, {"radius", a}}, std::move(model), mu, std::move(scene_params));
}

// Antiderivative of the three-term sphere a_sq of physics.md 4 (I' = a_sq).
double sphere_full_antiderivative(double h) {
  const double log_term = std::log(a / h);
  return 6 * pi * mu * a *
         (a / 4 * std::log(h) + 9.0 / 40 * (h * log_term + h) + 3.0 / 112 / a * (h * h / 2 * log_term + h * h / 4));
}

// t_c of two bubbles with `exact` squeeze and no far field, physics.md 10.
double bubble_contact_time(double h0) {
  return pi * mu * a * h0 / f * (std::log(a / h0) + 1 + 2 * gamma_e + 2 * std::log(2.0));
}

// Checks every sample with h >= h_floor against t(h) = expected(h) within `tolerance` (relative);
// returns how many samples were checked.
template <class Expected>
int check_gap_series(const Json& series, double h_floor, double tolerance, Expected expected) {
  int checked = 0;
  for (const auto& sample : series) {
    const double t = sample[0], h = sample[1];
    if (h < h_floor || t == 0) continue;
    EXPECT_NEAR(t, expected(h), tolerance * expected(h)) << "at h/a = " << h / a;
    ++checked;
  }
  return checked;
}

}  // namespace

TEST(SqueezeScene, SpheresFollowTheLubricationTimeDownToAThousandthOfTheRadius) {
  const double h0 = 0.8 * a;
  const Json result = run_squeeze(squeeze_case("sphere", {{"lubrication", "full"}, {"h_min", 2e-5 * a}},
                                               {{"force", f}, {"initial_gap", h0}, {"end_gap", 1e-3 * a}}));
  EXPECT_EQ(result["end_reason"], "end_gap");
  EXPECT_TRUE(result["contact_time"].is_null());
  EXPECT_GT(result["final_gap"].get<double>(), 0.0);
  EXPECT_LT(result["final_gap"].get<double>(), 1e-3 * a);
  EXPECT_GE(result["gap_series"].size(), 200u);
  const double i0 = sphere_full_antiderivative(h0);
  const int checked = check_gap_series(result["gap_series"], 1e-3 * a, 5e-3,
                                       [&](double h) { return (i0 - sphere_full_antiderivative(h)) / f; });
  EXPECT_GE(checked, 200);
  // The run really reached the smallest gap: its last sample obeys the law too.
  const double t_end = result["final_time"], h_end = result["final_gap"];
  EXPECT_NEAR(t_end, (i0 - sphere_full_antiderivative(h_end)) / f, 5e-3 * t_end);
  EXPECT_LT(result["stepping"]["dt_min"].get<double>(), 0.05);
}

TEST(SqueezeScene, ExactBubblesTouchAtTheAnalyticContactTime) {
  const double h0 = 0.5 * a;
  const Json result = run_squeeze(squeeze_case("bubble", {{"h_min", 1e-4 * a}}, {{"force", f}, {"initial_gap", h0}}));
  EXPECT_EQ(result["case"]["model"]["far_field"], "none");
  EXPECT_EQ(result["end_reason"], "contact");
  EXPECT_LE(result["final_gap"].get<double>(), 0.0);
  ASSERT_TRUE(result["contact_time"].is_number());
  EXPECT_NEAR(result["contact_time"].get<double>(), bubble_contact_time(h0), 0.01 * bubble_contact_time(h0));
  EXPECT_GE(result["gap_series"].size(), 200u);
}

TEST(SqueezeScene, PublishedBubblesTakeTwiceAsLong) {
  const double h0 = 0.3 * a;
  const Json result = run_squeeze(squeeze_case("bubble", {{"preset", "published"}, {"h_min", 1e-4 * a}},
                                               {{"force", f}, {"initial_gap", h0}}));
  EXPECT_EQ(result["case"]["model"]["bubble_squeeze"], "published");
  ASSERT_TRUE(result["contact_time"].is_number());
  EXPECT_NEAR(result["contact_time"].get<double>(), 2 * bubble_contact_time(h0), 0.02 * bubble_contact_time(h0));
}

TEST(SqueezeScene, BubbleFarFieldLeavesTheExactContactTimeUnchanged) {
  // c0 takes the isolated drags out of the pair term, so pair plus far field is the same two-body rate.
  for (const char* far_field : {"bubble", "rigid"}) {
    const double h0 = 0.5 * a;  // `exact` with `rigid` allows gaps up to 0.632 a only
    const Json result = run_squeeze(
        squeeze_case("bubble", {{"far_field", far_field}, {"h_min", 1e-4 * a}}, {{"force", f}, {"initial_gap", h0}}));
    ASSERT_TRUE(result["contact_time"].is_number()) << far_field;
    EXPECT_NEAR(result["contact_time"].get<double>(), bubble_contact_time(h0), 0.01 * bubble_contact_time(h0))
        << far_field;
  }
}

TEST(SqueezeScene, SpheresWithTheRigidFarFieldFollowTheCombinedRate) {
  // dh/dt = -2 f / (2 a_sq + R0), integrated in the test by Simpson's rule over ln h.
  const double h0 = 0.6 * a;
  const double drag = 6 * pi * mu * a;
  const Json result = run_squeeze(squeeze_case("sphere", {{"far_field", "rigid"}, {"h_min", 2e-5 * a}},
                                               {{"force", f}, {"initial_gap", h0}, {"end_gap", 1e-3 * a}}));
  const auto a_sq = [](double h) {
    const double xi = h / a, L = std::log(1 / xi);
    return 6 * pi * mu * a * (1 / (4 * xi) + 9.0 / 40 * L + 3.0 / 112 * xi * L);
  };
  const auto time_to = [&](double h) {
    const int n = 2000;  // even
    const double s0 = std::log(h), s1 = std::log(h0), ds = (s1 - s0) / n;
    double sum = 0;
    for (int k = 0; k <= n; ++k) {
      const double gap = std::exp(s0 + k * ds);
      const double weight = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      sum += weight * gap * (2 * a_sq(gap) + drag) / (2 * f);
    }
    return sum * ds / 3;
  };
  const int checked = check_gap_series(result["gap_series"], 1e-3 * a, 5e-3, time_to);
  EXPECT_GE(checked, 200);
  // The far field is not negligible here: the pure-lubrication time would miss by more than the tolerance.
  const double i_diff = sphere_full_antiderivative(h0) - sphere_full_antiderivative(1e-3 * a);
  EXPECT_GT(time_to(1e-3 * a) - i_diff / f, 0.02 * time_to(1e-3 * a));
}

TEST(SqueezeScene, DurationEndsTheRunExactlyAndLogsTheSeries) {
  const double duration = 0.37;
  const Json result = run_squeeze(
      squeeze_case("bubble", Json::object(), {{"force", f}, {"initial_gap", a}, {"duration", duration}}));
  EXPECT_EQ(result["end_reason"], "duration");
  EXPECT_NEAR(result["final_time"].get<double>(), duration, 1e-12);
  EXPECT_TRUE(result["contact_time"].is_null());
  const Json& series = result["gap_series"];
  EXPECT_GE(series.size(), 200u);
  EXPECT_EQ(series.front()[0], 0.0);
  EXPECT_EQ(series.front()[1], a);
  EXPECT_NEAR(series.back()[0].get<double>(), duration, 1e-12);
  for (std::size_t k = 1; k < series.size(); ++k) {
    EXPECT_GT(series[k][0].get<double>(), series[k - 1][0].get<double>());
    EXPECT_LT(series[k][1].get<double>(), series[k - 1][1].get<double>());
  }
}
