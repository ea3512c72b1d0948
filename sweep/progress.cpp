#include "sweep/progress.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace froth::sweep {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char text[32];
  if (seconds < 10) {
    std::snprintf(text, sizeof text, "%.1fs", seconds);
    return text;
  }
  const long total = std::lround(seconds);
  if (total >= 3600)
    std::snprintf(text, sizeof text, "%ldh%02ldm", total / 3600, (total % 3600) / 60);
  else if (total >= 60)
    std::snprintf(text, sizeof text, "%ldm%02lds", total / 60, total % 60);
  else
    std::snprintf(text, sizeof text, "%lds", total);
  return text;
}

namespace {

// Remaining work from the mean cost of finished cases, spread over the workers.
std::optional<double> eta_seconds(const db::CampaignSummary& summary, std::optional<int> workers) {
  if (!summary.mean_wall_seconds || summary.queued + summary.running == 0) return std::nullopt;
  const double cost = *summary.mean_wall_seconds;
  const double remaining = cost * summary.queued + std::max(0.0, cost * summary.running - summary.running_seconds);
  return remaining / std::max(1, workers.value_or(summary.run_workers.value_or(1)));
}

// Whether an unfinished run's driver still lives (known only on its own host).
std::string run_state(const db::CampaignSummary& summary) {
  if (summary.run_finished_at) return "finished";
  char host[256] = {};
  if (summary.run_pid && summary.run_host && ::gethostname(host, sizeof host - 1) == 0 && *summary.run_host == host)
    return ::kill(static_cast<pid_t>(*summary.run_pid), 0) == 0 || errno == EPERM
               ? "in progress"
               : "interrupted (run the same froth sweep to resume)";
  return "in progress or interrupted";
}

}  // namespace

std::string status_line(const db::CampaignSummary& summary, double now, std::optional<int> workers) {
  std::ostringstream line;
  line << summary.done << " done, " << summary.failed << " failed, " << summary.running << " running, "
       << summary.queued << " queued of " << summary.total;
  if (summary.run_started_at) {
    const double end = summary.run_finished_at.value_or(now);
    line << " | elapsed " << format_duration(end - *summary.run_started_at);
  }
  if (const auto eta = eta_seconds(summary, workers)) line << " | ETA " << format_duration(*eta);
  return line.str();
}

std::string status_report(const db::CampaignSummary& summary, double now) {
  std::ostringstream report;
  report << summary.name;
  if (!summary.description.empty()) report << ": " << summary.description;
  report << "\n  " << status_line(summary, now, std::nullopt) << "\n";
  if (summary.run_started_at) {
    report << "  last run: " << run_state(summary);
    // The Slurm backend records 0 workers: Slurm, not the driver, decides how many tasks run.
    if (summary.run_workers == 0) report << ", as Slurm array jobs, driver";
    else if (summary.run_workers) report << ", " << *summary.run_workers << " workers";
    if (summary.run_host) report << " on " << *summary.run_host;
    if (summary.run_pid) report << " (pid " << *summary.run_pid << ")";
    report << "\n";
  } else {
    report << "  never run\n";
  }
  if (summary.mean_wall_seconds)
    report << "  mean case wall time " << format_duration(*summary.mean_wall_seconds) << "\n";
  return report.str();
}

}  // namespace froth::sweep
