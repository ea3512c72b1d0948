#pragma once
// A campaign's cost in words: per case and in total before a sweep (`froth sweep --dry-run`), and
// the estimates against what the finished cases measured (`froth status`). The numbers come from
// sweep/cost_model.hpp and from the results; these functions only add them up and format them.
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "db/store.hpp"
#include "engine/case/case.hpp"
#include "sweep/cost_model.hpp"
#include "sweep/driver.hpp"

namespace froth::sweep {

// One case of a campaign as the dry run sees it.
struct CaseCostLine {
  std::string case_id;
  std::optional<CaseCost> estimate;            // none: its resolved case could not be read
  std::optional<double> measured_cpu_seconds;  // done: its result's cpu_seconds
  bool to_run = false;                         // a sweep started now would run it
};

// Whether the case's starting configuration will be read rather than built: it is in `cache_dir`
// (the workers' --config-cache) or an earlier case to run builds it (`built_earlier` collects those).
bool configuration_cached(const Case& c, const std::filesystem::path& cache_dir,
                          std::set<std::filesystem::path>& built_earlier);

// "~1m14s" for an estimate, "1m10s" for a measurement: the CPU column of a dry-run line.
std::string cost_cell(const CaseCostLine& line);

// Wall time of `seconds` (cases in queue order) handed to `workers` as each frees up: ideal scaling
// over workers (no slow-down from sharing the machine), each case as long as its CPU time.
double campaign_wall_seconds(const std::vector<double>& seconds, int workers);

// The dry run's closing lines: CPU to run, the largest case and memory, the done cases' measured
// cost against their estimate, and the wall time on the local workers (none: Slurm decides).
std::string dry_run_cost_summary(const std::vector<CaseCostLine>& lines, const std::optional<WorkerShape>& local);

// With --backend slurm: the suggested `--time-limit` and `--mem` per array task (and a warning when
// the given --time-limit is shorter), the allocation in core-hours.
std::string slurm_cost_advice(const std::vector<CaseCostLine>& lines, int cpus_per_task,
                              const std::optional<std::string>& time_limit);
inline constexpr double slurm_time_safety_factor = 2.0;
inline constexpr double slurm_minimum_time_seconds = 600;

// Slurm's time formats: "MM", "MM:SS", "HH:MM:SS", "D-HH", "D-HH:MM", "D-HH:MM:SS"; none if not one.
std::optional<double> parse_slurm_time(const std::string& text);
// "D-HH:MM:SS" (no day part below a day), whole minutes rounded up.
std::string format_slurm_time(double seconds);

// For `froth status`: the done cases' estimates (made from their resolved cases) against their
// measured cpu_seconds, the worst case's ratio, and the estimate for the cases queued or running.
// Empty when there is nothing to say.
std::string status_cost_report(const std::vector<db::CaseOutcome>& outcomes);

}  // namespace froth::sweep
