#include <gtest/gtest.h>

#include <cmath>

#include "sweep/curves.hpp"
#include "sweep/report.hpp"

using namespace froth::sweep;
using froth::db::CaseOutcome;
using froth::db::CaseStatus;

namespace {

// A bubble or sphere case at phi; count is derived from phi in the resolved case (as a box would give).
CaseOutcome outcome(const std::string& kind, double phi, std::optional<double> epsilon, int seed,
                    CaseStatus status, std::optional<double> eta_r, std::optional<double> stderr_value = 0.01) {
  CaseOutcome o;
  o.case_id = kind + std::to_string(phi) + std::to_string(seed) + (epsilon ? std::to_string(*epsilon) : "");
  o.user_case = {{"particles", {{"kind", kind}, {"phi", phi}}}};
  o.resolved = {{"seed", seed}, {"particles", {{"kind", kind}, {"phi", phi}, {"count", std::lround(1000 * phi)}}},
                {"model", {{"lj", nullptr}}}};
  if (epsilon) {
    o.user_case["model"]["lj"] = {{"epsilon", *epsilon}, {"sigma", 0.9}};
    o.resolved["model"]["lj"] = {{"epsilon", *epsilon}, {"sigma", 0.9}, {"cutoff", 2.25}};
    o.user_case["model"]["elastic"] = {{"E", 100}};
  }
  o.status = status;
  o.eta_r = eta_r;
  o.eta_r_stderr = eta_r ? stderr_value : std::nullopt;
  return o;
}

}  // namespace

TEST(Curves, GroupedByTheKeysThatDifferLabelledShortly) {
  std::vector<CaseOutcome> outcomes;
  for (const double phi : {0.1, 0.2, 0.3}) {
    outcomes.push_back(outcome("bubble", phi, 0.001, 1, CaseStatus::done, 1 + 2 * phi));
    outcomes.push_back(outcome("bubble", phi, 0.008, 1, CaseStatus::done, 1 + 3 * phi));
    outcomes.push_back(outcome("sphere", phi, std::nullopt, 1, CaseStatus::done, 1 + 4 * phi));
  }
  const auto curves = build_curves(outcomes, "particles.phi", {FitForm::quadratic, FitWeighting::by_stderr});
  ASSERT_EQ(curves.size(), 3u);  // the derived count does not split curves
  EXPECT_EQ(curves[0].label, "bubble epsilon=0.001");
  EXPECT_EQ(curves[1].label, "bubble epsilon=0.008");
  EXPECT_EQ(curves[2].label, "sphere");
  EXPECT_EQ(curves[1].group_keys["model.lj.epsilon"], 0.008);
  EXPECT_FALSE(curves[1].group_keys.contains("particles.count"));
  ASSERT_EQ(curves[2].points.size(), 3u);
  ASSERT_TRUE(curves[2].fit.has_value());
  EXPECT_NEAR(curves[2].fit->c1, 4.0, 1e-9);
  EXPECT_NEAR(curves[2].fit->c2, 0.0, 1e-9);
  EXPECT_TRUE(curves[2].fit->weighted);
}

TEST(Curves, ReplicasAreAveragedWithTheirStandardError) {
  const std::vector<CaseOutcome> outcomes = {
      outcome("sphere", 0.1, std::nullopt, 1, CaseStatus::done, 1.2),
      outcome("sphere", 0.1, std::nullopt, 2, CaseStatus::done, 1.4),
      outcome("sphere", 0.2, std::nullopt, 1, CaseStatus::done, 1.5, std::nullopt),
      outcome("sphere", 0.2, std::nullopt, 2, CaseStatus::failed, std::nullopt)};
  const auto curves = build_curves(outcomes, "particles.phi", {FitForm::quadratic, FitWeighting::by_stderr});
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].label, "all");
  const auto& point = curves[0].points[0];
  EXPECT_NEAR(*point.eta_r, 1.3, 1e-12);
  EXPECT_NEAR(*point.eta_r_stderr, 0.1, 1e-12);  // sd 0.1414 / sqrt 2
  EXPECT_EQ(point.replicas_done, 2);
  const auto& single = curves[0].points[1];
  EXPECT_NEAR(*single.eta_r, 1.5, 1e-12);
  EXPECT_FALSE(single.eta_r_stderr.has_value());
  EXPECT_EQ(single.replicas_failed, 1);
  // The point with a failed replica stays out of the fit, which leaves one point: no fit.
  EXPECT_FALSE(curves[0].fit.has_value());
}

TEST(Curves, PointsWithAFailedReplicaStayOutOfTheFit) {
  std::vector<CaseOutcome> outcomes;
  for (const double phi : {0.1, 0.2, 0.3}) {
    outcomes.push_back(outcome("sphere", phi, std::nullopt, 1, CaseStatus::done, 1 + 4 * phi));
    outcomes.push_back(outcome("sphere", phi, std::nullopt, 2, CaseStatus::done, 1 + 4 * phi));
  }
  outcomes.push_back(outcome("sphere", 0.4, std::nullopt, 1, CaseStatus::done, 9.0));  // off the line
  outcomes.push_back(outcome("sphere", 0.4, std::nullopt, 2, CaseStatus::failed, std::nullopt));
  const auto curves = build_curves(outcomes, "particles.phi", {FitForm::quadratic, FitWeighting::none});
  ASSERT_EQ(curves.size(), 1u);
  ASSERT_EQ(curves[0].points.size(), 4u);
  EXPECT_NEAR(*curves[0].points[3].eta_r, 9.0, 1e-12);  // shown
  ASSERT_TRUE(curves[0].fit.has_value());
  EXPECT_EQ(curves[0].fit->points, 3);                  // not fitted
  EXPECT_NEAR(curves[0].fit->c1, 4.0, 1e-9);
  EXPECT_NEAR(curves[0].fit->c2, 0.0, 1e-9);
  EXPECT_FALSE(curves[0].fit->weighted);
}

TEST(Curves, TableShowsFailedAndMissingNeverAsNumbers) {
  const std::vector<CaseOutcome> outcomes = {
      outcome("bubble", 0.1, 0.001, 1, CaseStatus::done, 1.25),
      outcome("bubble", 0.2, 0.001, 1, CaseStatus::failed, std::nullopt),
      outcome("bubble", 0.3, 0.001, 1, CaseStatus::queued, std::nullopt),
      outcome("sphere", 0.1, std::nullopt, 1, CaseStatus::done, 1.3)};
  const auto table = figure_table(build_curves(outcomes, "particles.phi", {FitForm::quadratic, FitWeighting::none}), "particles.phi");
  ASSERT_EQ(table.header, (std::vector<std::string>{"phi", "bubble", "sphere"}));
  ASSERT_EQ(table.rows.size(), 3u + 4u);
  EXPECT_EQ(table.rows[0], (std::vector<std::string>{"0.1", "1.2500 ± 0.01", "1.3000 ± 0.01"}));
  EXPECT_EQ(table.rows[1], (std::vector<std::string>{"0.2", "failed", "—"}));
  EXPECT_EQ(table.rows[2], (std::vector<std::string>{"0.3", "pending", "—"}));
  EXPECT_EQ(table.rows[3], (std::vector<std::string>{"c1", "—", "—"}));  // one point: no fit
  EXPECT_EQ(table.rows[6][0], "fit");
}

TEST(Curves, FormNoneTabulatesPointsWithoutAFit) {
  std::vector<CaseOutcome> outcomes;
  for (const double phi : {0.1, 0.2, 0.3}) outcomes.push_back(outcome("sphere", phi, std::nullopt, 1, CaseStatus::done, 1 + 4 * phi));
  const auto curves = build_curves(outcomes, "particles.phi", {FitForm::none, FitWeighting::none});
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].points.size(), 3u);
  EXPECT_FALSE(curves[0].fit.has_value());
}

TEST(Curves, WhereKeepsTheCasesWithMatchingKeysAndLabelsByWhatStillVaries) {
  std::vector<CaseOutcome> outcomes;
  for (const double phi : {0.1, 0.2}) {
    outcomes.push_back(outcome("bubble", phi, 0.001, 1, CaseStatus::done, 1 + 2 * phi));
    outcomes.push_back(outcome("bubble", phi, 0.008, 1, CaseStatus::done, 1 + 3 * phi));
    outcomes.push_back(outcome("sphere", phi, std::nullopt, 1, CaseStatus::done, 1 + 4 * phi));
  }
  EXPECT_EQ(build_curves(outcomes, "particles.phi", {}).size(), 3u);
  const auto bubbles = build_curves(outcomes_where(outcomes, {"particles.kind=bubble"}), "particles.phi", {});
  ASSERT_EQ(bubbles.size(), 2u);
  EXPECT_EQ(bubbles[0].label, "epsilon=0.001");  // the kind no longer varies
  const auto one = outcomes_where(outcomes, {"particles.kind=bubble", "model.lj.epsilon=0.008"});
  ASSERT_EQ(one.size(), 2u);
  EXPECT_EQ(one[0].resolved["model"]["lj"]["epsilon"], 0.008);
  EXPECT_TRUE(outcomes_where(outcomes, {"particles.kind=drop"}).empty());
  EXPECT_THROW(outcomes_where(outcomes, {"particles.kind"}), std::invalid_argument);
  EXPECT_THROW(outcomes_where(outcomes, {"model.prest=corrected"}), std::invalid_argument);
}
