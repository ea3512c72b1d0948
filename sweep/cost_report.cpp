#include "sweep/cost_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <queue>
#include <sstream>

#include "engine/scenes/initial_positions.hpp"
#include "engine/scenes/memory_estimate.hpp"
#include "sweep/progress.hpp"

namespace froth::sweep {

namespace {

std::string ratio_text(double ratio) {
  char text[16];
  std::snprintf(text, sizeof text, "x%.2f", ratio);
  return text;
}

std::string two_digits(double value) {
  char text[16];
  std::snprintf(text, sizeof text, "%.2f", value);
  return text;
}

std::string plural(std::size_t count, const std::string& word) {
  return std::to_string(count) + " " + word + (count == 1 ? "" : "s");
}

struct ToRun {
  std::vector<double> seconds;  // in queue order
  double total = 0;
  std::size_t builds = 0, guesses = 0, unknown = 0;
  const CaseCostLine* largest = nullptr;
  std::int64_t memory = 0;
};

ToRun cases_to_run(const std::vector<CaseCostLine>& lines) {
  ToRun run;
  for (const CaseCostLine& line : lines) {
    if (!line.to_run) continue;
    if (!line.estimate) {
      ++run.unknown;
      continue;
    }
    const CaseCost& cost = *line.estimate;
    run.seconds.push_back(cost.total_seconds());
    run.total += cost.total_seconds();
    run.memory = std::max(run.memory, cost.memory_bytes);
    if (!cost.length_known) ++run.guesses;
    if (!run.largest || cost.total_seconds() > run.largest->estimate->total_seconds()) run.largest = &line;
  }
  return run;
}

}  // namespace

bool configuration_cached(const Case& c, const std::filesystem::path& cache_dir,
                          std::set<std::filesystem::path>& built_earlier) {
  std::optional<std::filesystem::path> file;
  try {
    file = configuration_cache_file(c, cache_dir.string());
  } catch (const std::exception&) {
    return false;  // the engine will say what is wrong when it runs; no cache file to find
  }
  if (!file) return true;  // positions given or placed by the scene: nothing to build
  if (std::filesystem::exists(*file)) return true;
  return !built_earlier.insert(*file).second;
}

std::string cost_cell(const CaseCostLine& line) {
  if (line.measured_cpu_seconds) return format_duration(*line.measured_cpu_seconds);
  if (!line.estimate) return "?";
  std::string cell = "~";  // appended, not "~" + string: GCC 12 warns falsely (-Wrestrict) on that
  cell += format_duration(line.estimate->total_seconds());
  if (!line.estimate->length_known) cell += "?";
  return cell;
}

double campaign_wall_seconds(const std::vector<double>& seconds, int workers) {
  // Each case goes to the worker that frees up first, as the driver hands them out.
  std::priority_queue<double, std::vector<double>, std::greater<>> free_at;
  for (int i = 0; i < std::max(1, workers); ++i) free_at.push(0);
  double end = 0;
  for (const double duration : seconds) {
    const double start = free_at.top();
    free_at.pop();
    free_at.push(start + duration);
    end = std::max(end, start + duration);
  }
  return end;
}

std::string dry_run_cost_summary(const std::vector<CaseCostLine>& lines, const std::optional<WorkerShape>& local) {
  std::ostringstream text;
  text << "cost (CPU seconds of one thread; ~ estimated by the cost model, docs/campaigns.md \"Cost before it "
          "runs\"; else measured):\n";
  const ToRun run = cases_to_run(lines);
  if (run.seconds.empty() && run.unknown == 0) {
    text << "  to run: nothing\n";
  } else {
    text << "  to run: " << plural(run.seconds.size() + run.unknown, "case") << ", ~" << format_duration(run.total)
         << " CPU";
    if (run.largest)
      text << "; largest ~" << format_duration(run.largest->estimate->total_seconds()) << " (" << run.largest->case_id
           << "); memory up to ~" << format_bytes(run.memory) << " per worker";
    text << "\n";
    if (local)
      text << "  wall time on " << plural(static_cast<std::size_t>(local->workers), "worker") << " x "
           << plural(static_cast<std::size_t>(local->threads), "thread") << ": ~"
           << format_duration(campaign_wall_seconds(run.seconds, local->workers))
           << ", assuming ideal scaling over workers (each on a core of its own) and no speed-up from threads "
              "(bench/README.md)\n";
    if (run.guesses > 0)
      text << "  " << plural(run.guesses, "case") << " marked ? decide their own length (scene squeeze, push without "
           << "a duration): a typical length is assumed\n";
    if (run.unknown > 0) text << "  " << plural(run.unknown, "case") << " could not be estimated (not counted)\n";
  }
  std::size_t done = 0;
  double measured = 0, estimated = 0;
  for (const CaseCostLine& line : lines)
    if (line.measured_cpu_seconds && line.estimate) {
      ++done;
      measured += *line.measured_cpu_seconds;
      estimated += line.estimate->cpu_seconds;
    }
  if (done > 0 && measured > 0)
    text << "  done: " << plural(done, "case") << " took " << format_duration(measured) << " CPU (estimated ~"
         << format_duration(estimated) << ", " << ratio_text(estimated / measured) << ")\n";
  return text.str();
}

std::optional<double> parse_slurm_time(const std::string& text) {
  if (text.empty()) return std::nullopt;
  double days = 0;
  std::string clock = text;
  if (const std::size_t dash = text.find('-'); dash != std::string::npos) {
    try {
      std::size_t used = 0;
      days = std::stod(text.substr(0, dash), &used);
      if (used != dash) return std::nullopt;
    } catch (const std::exception&) {
      return std::nullopt;
    }
    clock = text.substr(dash + 1);
  }
  std::vector<double> parts;
  std::stringstream stream(clock);
  for (std::string part; std::getline(stream, part, ':');) {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    parts.push_back(std::stod(part));
  }
  if (parts.empty() || parts.size() > 3) return std::nullopt;
  const bool with_days = text.find('-') != std::string::npos;
  double seconds = 0;
  if (with_days) {  // D-HH, D-HH:MM, D-HH:MM:SS
    const double units[] = {3600, 60, 1};
    for (std::size_t i = 0; i < parts.size(); ++i) seconds += parts[i] * units[i];
  } else if (parts.size() == 1) {  // MM
    seconds = parts[0] * 60;
  } else if (parts.size() == 2) {  // MM:SS
    seconds = parts[0] * 60 + parts[1];
  } else {  // HH:MM:SS
    seconds = parts[0] * 3600 + parts[1] * 60 + parts[2];
  }
  return days * 86400 + seconds;
}

std::string format_slurm_time(double seconds) {
  const long minutes = static_cast<long>(std::ceil(std::max(0.0, seconds) / 60 - 1e-9));
  const long days = minutes / 1440, hours = (minutes % 1440) / 60, rest = minutes % 60;
  char text[32];
  if (days > 0)
    std::snprintf(text, sizeof text, "%ld-%02ld:%02ld:00", days, hours, rest);
  else
    std::snprintf(text, sizeof text, "%ld:%02ld:00", hours, rest);
  return text;
}

std::string slurm_cost_advice(const std::vector<CaseCostLine>& lines, int cpus_per_task,
                              const std::optional<std::string>& time_limit) {
  const ToRun run = cases_to_run(lines);
  if (!run.largest) return "";
  const double largest = run.largest->estimate->total_seconds();
  const double suggested = std::max(slurm_minimum_time_seconds, slurm_time_safety_factor * largest);
  std::ostringstream text;
  text << "  Slurm: suggested per array task --time-limit " << format_slurm_time(suggested) << " ("
       << slurm_time_safety_factor << " x the largest case's ~" << format_duration(largest)
       << ", at least " << format_duration(slurm_minimum_time_seconds) << ") and --mem "
       << (run.memory + (1 << 20) - 1) / (1 << 20) << "M (the memory estimate on "
       << plural(static_cast<std::size_t>(std::max(1, cpus_per_task)), "thread") << ", margin included); allocation ~"
       << two_digits(run.total * std::max(1, cpus_per_task) / 3600) << " core-hours ("
       << plural(run.seconds.size(), "task") << " x " << plural(static_cast<std::size_t>(std::max(1, cpus_per_task)), "core")
       << ")\n";
  if (time_limit) {
    const auto limit = parse_slurm_time(*time_limit);
    if (!limit)
      text << "  warning: --time-limit " << *time_limit << " is not a Slurm time (MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, "
           << "D-HH:MM:SS)\n";
    else if (*limit < largest)
      text << "  warning: --time-limit " << *time_limit << " is shorter than the largest case's estimate ~"
           << format_duration(largest) << ": such tasks hit the limit and resume from their checkpoint, "
           << "several times\n";
  }
  return text.str();
}

std::string status_cost_report(const std::vector<db::CaseOutcome>& outcomes) {
  struct Compared {
    double ratio;
    const db::CaseOutcome* outcome;
  };
  std::vector<Compared> compared;
  double measured = 0, estimated = 0, remaining = 0;
  std::size_t not_done = 0;
  for (const db::CaseOutcome& outcome : outcomes) {
    const bool done = outcome.status == db::CaseStatus::done;
    if (outcome.status == db::CaseStatus::failed) continue;  // runs again only with --retry-failed
    if (done && (!outcome.cpu_seconds || *outcome.cpu_seconds <= 0)) continue;
    std::optional<CaseCost> cost;
    try {
      // Compared: the stepping loop (cpu_seconds), which the configuration does not enter; for the
      // cases still to run it is taken as cached (status does not know the work folder). The memory,
      // which depends on the workers' threads, is not reported here: any thread count will do.
      cost = estimate_case_cost(case_from_resolved(outcome.resolved), true, 1);
    } catch (const std::exception&) {
      continue;  // a resolved case this engine cannot read: no estimate
    }
    if (!done) {
      ++not_done;
      remaining += cost->total_seconds();
      continue;
    }
    measured += *outcome.cpu_seconds;
    estimated += cost->cpu_seconds;
    compared.push_back({cost->cpu_seconds / *outcome.cpu_seconds, &outcome});
  }
  std::ostringstream text;
  if (!compared.empty()) {
    std::sort(compared.begin(), compared.end(), [](const Compared& a, const Compared& b) { return a.ratio < b.ratio; });
    const std::size_t n = compared.size();
    const double median =
        n % 2 == 1 ? compared[n / 2].ratio : 0.5 * (compared[n / 2 - 1].ratio + compared[n / 2].ratio);
    const Compared& low = compared.front();
    const Compared& high = compared.back();
    const Compared& worst = std::abs(std::log(low.ratio)) >= std::abs(std::log(high.ratio)) ? low : high;
    text << "  cost: " << plural(n, "done case") << " took " << format_duration(measured)
         << " CPU (the stepping loops' cpu_seconds); estimated ~" << format_duration(estimated) << " before they ran ("
         << ratio_text(estimated / measured) << ")\n"
         << "  estimate / measured per case: median " << two_digits(median) << ", from " << two_digits(low.ratio)
         << " to " << two_digits(high.ratio) << "; worst " << two_digits(worst.ratio) << " (" << worst.outcome->case_id
         << ": ~" << format_duration(worst.ratio * *worst.outcome->cpu_seconds) << " estimated, "
         << format_duration(*worst.outcome->cpu_seconds) << " measured)\n";
  }
  if (not_done > 0)
    text << "  queued or running: " << plural(not_done, "case") << ", ~" << format_duration(remaining) << " CPU estimated\n";
  return text.str();
}

}  // namespace froth::sweep
