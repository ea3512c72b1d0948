#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sweep/curves.hpp"
#include "sweep/report.hpp"
#include "sweep/steady_trend.hpp"

using namespace froth::sweep;

namespace {

// Samples every 0.01 strain from 0 to `end`: eta_r = base + slope strain + Gaussian noise (fixed seed).
std::vector<std::pair<double, double>> series(double end, double base, double slope, double noise, unsigned seed = 7) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::vector<std::pair<double, double>> samples;
  for (int i = 0; i * 0.01 <= end + 1e-12; ++i) {
    const double strain = i * 0.01;
    samples.emplace_back(strain, base + slope * strain + gauss(generator));
  }
  return samples;
}

}  // namespace

TEST(SteadyTrend, AFlatNoisyWindowIsNotDrifting) {
  // 30 blocks of pure noise, 20 seeds: a test at the 1 % level flags about 0.2 of them; 3 or more
  // would happen by chance once in 1000 such suites.
  int flagged = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto trend = steady_trend(series(40, 2.5, 0.0, 0.05, seed), 10, 1, 40);
    ASSERT_TRUE(trend);
    EXPECT_EQ(trend->blocks, 30);
    EXPECT_NEAR(trend->change, 0.0, 5 * trend->change_stderr) << seed;
    flagged += trend->drifting;
  }
  EXPECT_LE(flagged, 2);
}

TEST(SteadyTrend, ARelaxingWindowIsDriftingAndItsChangeIsTheLinesRise) {
  // eta_r falling 0.005 per strain under small noise: the line through the block centres (10.5 to 39.5)
  // changes by slope x 29 strain across the window.
  const double slope = -0.005;
  const auto trend = steady_trend(series(40, 2.5, slope, 0.02), 10, 1, 40);
  ASSERT_TRUE(trend);
  EXPECT_TRUE(trend->drifting);
  EXPECT_NEAR(trend->change, slope * 29, 0.1 * std::abs(slope * 29));
  EXPECT_LT(trend->t, -trend->critical_t);
}

TEST(SteadyTrend, TooFewBlocksAreNotTested) {
  EXPECT_FALSE(steady_trend(series(5, 2.0, 0.1, 0.01), 2, 1, 5));  // 3 blocks
  EXPECT_TRUE(steady_trend(series(6, 2.0, 0.1, 0.01), 2, 1, 6));   // 4 blocks
  // The last partial block is dropped, as for the error bar: strain 6.5 still has 4 blocks.
  EXPECT_EQ(steady_trend(series(6.5, 2.0, 0.1, 0.01), 2, 1, 6.5)->blocks, 4);
}

TEST(SteadyTrend, StudentTCriticalValues) {
  EXPECT_NEAR(student_t_critical_1_percent(1), 63.657, 1e-3);
  EXPECT_NEAR(student_t_critical_1_percent(6), 3.707, 1e-3);
  EXPECT_NEAR(student_t_critical_1_percent(28), 2.763, 1e-3);
  EXPECT_NEAR(student_t_critical_1_percent(40), 2.704, 2e-3);
  EXPECT_NEAR(student_t_critical_1_percent(120), 2.617, 2e-3);
  for (int dof = 1; dof < 200; ++dof)
    EXPECT_GT(student_t_critical_1_percent(dof), student_t_critical_1_percent(dof + 1)) << dof;
}

TEST(SteadyTrend, TheTableMarksADriftingPointButStillFitsIt) {
  std::vector<froth::db::CaseOutcome> outcomes;
  std::map<std::string, SteadyTrend> trends;
  for (const double phi : {0.1, 0.3, 0.5}) {
    froth::db::CaseOutcome o;
    o.case_id = "case" + std::to_string(phi);
    o.user_case = {{"particles", {{"phi", phi}}}};
    o.resolved = {{"seed", 1}, {"particles", {{"phi", phi}}}};
    o.status = froth::db::CaseStatus::done;
    o.eta_r = 1 + 3 * phi;
    o.eta_r_stderr = 0.01;
    outcomes.push_back(o);
    const double change = phi == 0.5 ? -0.25 : 0.001;
    trends[o.case_id] = SteadyTrend{30, change, 0.01, change / 0.01, 2.763, std::abs(change / 0.01) > 2.763};
  }
  const auto curves = build_curves(outcomes, "particles.phi", FitSpec{}, trends);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].points[2].replicas_drifting, 1);
  EXPECT_NEAR(*curves[0].points[2].drift_relative_change, -0.25 / 2.5, 1e-12);
  EXPECT_EQ(curves[0].points[0].replicas_drifting, 0);
  EXPECT_EQ(curves[0].fit->points, 3);
  const std::string table = format_markdown(figure_table(curves, "particles.phi"));
  EXPECT_NE(table.find("2.5000 ± 0.01 drifting -10 %"), std::string::npos) << table;
  EXPECT_EQ(table.find("1.3000 ± 0.01 drifting"), std::string::npos) << table;
}
