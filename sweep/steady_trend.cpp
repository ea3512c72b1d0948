#include "sweep/steady_trend.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "db/store.hpp"
#include "engine/observables/viscosity.hpp"

namespace froth::sweep {

double student_t_critical_1_percent(int dof) {
  // t_{0.995, dof}: exact to the digits shown for dof <= 30, then the Cornish-Fisher expansion about the
  // normal point 2.5758 (good to 1e-3 there and better beyond).
  static constexpr std::array<double, 30> table{63.657, 9.925, 5.841, 4.604, 4.032, 3.707, 3.499, 3.355, 3.250, 3.169,
                                                3.106,  3.055, 3.012, 2.977, 2.947, 2.921, 2.898, 2.878, 2.861, 2.845,
                                                2.831,  2.819, 2.807, 2.797, 2.787, 2.779, 2.771, 2.763, 2.756, 2.750};
  if (dof < 1) return std::numeric_limits<double>::infinity();
  if (dof <= 30) return table[dof - 1];
  const double z = 2.5758293035489004, n = dof;
  const double z3 = z * z * z, z5 = z3 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n);
}

std::optional<SteadyTrend> steady_trend(const std::vector<std::pair<double, double>>& series, double steady_from,
                                        double block_strain, double end_strain) {
  std::vector<std::pair<double, double>> finite;
  for (const auto& sample : series)
    if (std::isfinite(sample.second)) finite.push_back(sample);
  const std::vector<double> means = steady_block_means(finite, steady_from, block_strain, end_strain);
  const int k = static_cast<int>(means.size());
  if (k < min_trend_blocks) return std::nullopt;
  // Least squares on the block index; the line's change over the window is slope (k - 1).
  const double index_mean = 0.5 * (k - 1);
  double value_mean = 0;
  for (const double m : means) value_mean += m;
  value_mean /= k;
  double sxx = 0, sxy = 0;
  for (int b = 0; b < k; ++b) {
    sxx += (b - index_mean) * (b - index_mean);
    sxy += (b - index_mean) * (means[b] - value_mean);
  }
  const double slope = sxy / sxx;
  double residuals = 0;
  for (int b = 0; b < k; ++b) {
    const double fitted = value_mean + slope * (b - index_mean);
    residuals += (means[b] - fitted) * (means[b] - fitted);
  }
  SteadyTrend trend;
  trend.blocks = k;
  trend.change = slope * (k - 1);
  trend.change_stderr = std::sqrt(residuals / (k - 2) / sxx) * (k - 1);
  trend.t = trend.change_stderr > 0 ? trend.change / trend.change_stderr
                                    : (trend.change == 0 ? 0 : std::copysign(INFINITY, trend.change));
  trend.critical_t = student_t_critical_1_percent(k - 2);
  trend.drifting = std::abs(trend.t) > trend.critical_t;
  return trend;
}

std::map<std::string, SteadyTrend> steady_trends(const db::Database& database,
                                                 const std::vector<db::CaseOutcome>& outcomes) {
  std::map<std::string, SteadyTrend> trends;
  for (const db::CaseOutcome& outcome : outcomes) {
    if (outcome.status != db::CaseStatus::done || !outcome.resolved.contains("run")) continue;
    const auto& run = outcome.resolved["run"];
    auto number = [&run](const char* key) -> std::optional<double> {
      if (!run.contains(key) || !run[key].is_number()) return std::nullopt;
      return run[key].get<double>();
    };
    const auto strain = number("strain"), steady_from = number("steady_from"), block_strain = number("block_strain");
    if (!strain || !steady_from || !block_strain || *block_strain <= 0) continue;
    const auto series = db::case_series(database, outcome.case_id);
    if (auto trend = steady_trend(series, *steady_from, *block_strain, *strain)) trends.emplace(outcome.case_id, *trend);
  }
  return trends;
}

}  // namespace froth::sweep
