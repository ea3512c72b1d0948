#include <gtest/gtest.h>

#include <cmath>

#include "sweep/fit.hpp"

using namespace froth::sweep;

// Hand-computed: u = eta_r - 1 = (0.2, 0.5, 1.0) at x = (0.1, 0.2, 0.3). Normal equations
// [0.14 0.036; 0.036 0.0098] c = [0.42; 0.112] give c1 = 21/19, c2 = 140/19, residuals (3, -3, 1)/190.
TEST(Fit, UnweightedThroughOne) {
  const auto fit = fit_quadratic_through_one({{0.1, 1.2, std::nullopt}, {0.2, 1.5, 0.1}, {0.3, 2.0, 0.05}},
                                             FitWeighting::by_stderr);
  ASSERT_TRUE(fit.has_value());
  EXPECT_FALSE(fit->weighted);  // one point lacks a stderr
  EXPECT_NEAR(fit->c1, 21.0 / 19.0, 1e-12);
  EXPECT_NEAR(fit->c2, 140.0 / 19.0, 1e-12);
  EXPECT_NEAR(fit->rms_residual, std::sqrt(0.19 / 3.0) / 19.0, 1e-12);
  EXPECT_EQ(fit->points, 3);
}

// Weights 1/stderr^2 = (100, 100, 400): [0.41 0.117; 0.117 0.0341] c = [1.32; 0.382] (common factor 100),
// c1 = 159/146, c2 = 545/73, residuals (2.4, -2.4, 0.2)/146.
TEST(Fit, WeightedByInverseVariance) {
  const auto fit =
      fit_quadratic_through_one({{0.1, 1.2, 0.1}, {0.2, 1.5, 0.1}, {0.3, 2.0, 0.05}}, FitWeighting::by_stderr);
  ASSERT_TRUE(fit.has_value());
  EXPECT_TRUE(fit->weighted);
  EXPECT_NEAR(fit->c1, 159.0 / 146.0, 1e-12);
  EXPECT_NEAR(fit->c2, 545.0 / 73.0, 1e-12);
  EXPECT_NEAR(fit->rms_residual, std::sqrt(11.56 / 3.0) / 146.0, 1e-12);
}

TEST(Fit, ExactQuadraticIsRecovered) {
  std::vector<FitPoint> points;
  for (const double x : {0.1, 0.25, 0.4, 0.5}) points.push_back({x, 1 + 2.5 * x + 6.2 * x * x, 0.01});
  const auto fit = fit_quadratic_through_one(points, FitWeighting::by_stderr);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->c1, 2.5, 1e-9);
  EXPECT_NEAR(fit->c2, 6.2, 1e-9);
  EXPECT_NEAR(fit->rms_residual, 0.0, 1e-12);
}

TEST(Fit, UndeterminedWithoutTwoDistinctAbscissae) {
  EXPECT_FALSE(fit_quadratic_through_one({}, FitWeighting::none).has_value());
  EXPECT_FALSE(fit_quadratic_through_one({{0.3, 1.5, 0.1}}, FitWeighting::none).has_value());
  EXPECT_FALSE(fit_quadratic_through_one({{0.3, 1.5, 0.1}, {0.3, 1.6, 0.1}}, FitWeighting::none).has_value());
}

// The paper's fit: ordinary least squares even where every point has a stderr. Same points as
// WeightedByInverseVariance, so the hand-computed unweighted answer of UnweightedThroughOne applies.
TEST(Fit, NoneIgnoresTheErrorBars) {
  const auto fit = fit_quadratic_through_one({{0.1, 1.2, 0.1}, {0.2, 1.5, 0.1}, {0.3, 2.0, 0.05}}, FitWeighting::none);
  ASSERT_TRUE(fit.has_value());
  EXPECT_FALSE(fit->weighted);
  EXPECT_NEAR(fit->c1, 21.0 / 19.0, 1e-12);
  EXPECT_NEAR(fit->c2, 140.0 / 19.0, 1e-12);
}

TEST(Fit, WeightingNames) {
  EXPECT_EQ(parse_fit_weighting("none"), FitWeighting::none);
  EXPECT_EQ(parse_fit_weighting("stderr"), FitWeighting::by_stderr);
  EXPECT_FALSE(parse_fit_weighting("ols").has_value());
  EXPECT_EQ(fit_weighting_name(FitWeighting::by_stderr), "stderr");
  EXPECT_EQ(fit_weighting_name(FitWeighting::none), "none");
}
