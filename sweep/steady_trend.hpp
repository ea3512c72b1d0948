#pragma once
// Is a finished case's steady window steady? A run too short for its system (a dense suspension still
// ordering, clusters still growing) gives a mean that depends on where the window ends; its block
// error bar says nothing about that. This fits a straight line through the block means of the steady
// window (the blocks of physics.md 7) and flags a slope significant at the 1 % level (two-sided
// Student t on blocks - 2 degrees of freedom). A flag, not a correction: the value stays as measured.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace froth::db {
class Database;
struct CaseOutcome;
}  // namespace froth::db

namespace froth::sweep {

struct SteadyTrend {
  int blocks = 0;
  double change = 0;          // fitted eta_r change from the first block's centre to the last one's
  double change_stderr = 0;   // its standard error (from the scatter about the line)
  double t = 0;               // change / change_stderr (infinite for a perfect line)
  double critical_t = 0;      // two-sided 1 % point of Student t with blocks - 2 degrees of freedom
  bool drifting = false;      // |t| > critical_t
};

// The fewest blocks the test is made with: fewer leave too few degrees of freedom to tell a trend
// from noise.
inline constexpr int min_trend_blocks = 4;

// `series`: (strain, eta_r) samples; steady_from, block_strain and end_strain as in the case's `run`.
// None when the window has fewer than min_trend_blocks complete blocks.
std::optional<SteadyTrend> steady_trend(const std::vector<std::pair<double, double>>& series, double steady_from,
                                        double block_strain, double end_strain);

// The trend of every finished case among `outcomes` that has a series and a `run` with strain,
// steady_from and block_strain, by case_id.
std::map<std::string, SteadyTrend> steady_trends(const db::Database& database,
                                                 const std::vector<db::CaseOutcome>& outcomes);

// The two-sided 1 % critical value of Student's t for `dof` >= 1 degrees of freedom.
double student_t_critical_1_percent(int dof);

}  // namespace froth::sweep
