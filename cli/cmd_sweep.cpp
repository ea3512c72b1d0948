#include <cstdlib>
#include <cmath>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "sweep/driver.hpp"

namespace froth::cli {

// CLI::PositiveNumber lets "nan" and "inf" through (they compare false with 0).
CLI::Validator positive_finite() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        double value = 0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || value <= 0)
          return "must be a finite number > 0 (got " + text + ")";
        return "";
      },
      "POSITIVE FINITE");
}

Command add_sweep_command(CLI::App& parent) {
  auto options = std::make_shared<sweep::SweepOptions>();
  auto workers = std::make_shared<int>(0);
  auto threads = std::make_shared<int>(0);
  auto timeout = std::make_shared<double>(0);
  auto worker = std::make_shared<std::string>();
  auto work_dir = std::make_shared<std::string>();
  auto max_memory = std::make_shared<std::uint64_t>(0);
  Command command;
  command.app = parent.add_subcommand(
      "sweep",
      "Run a campaign (docs/campaigns.md): validate and expand it, run every case not yet done in a pool\n"
      "of `froth run` workers, record everything in the database. Run it again to resume.\n"
      "One sweep per database at a time (it holds DB.lock); a case folder another sweep is computing is\n"
      "waited for, then its result is taken over.\n"
      "Exit status: 0 every case done; 1 some cases failed (froth status/table say which and why);\n"
      "2 invalid input: the campaign or an option, named by its JSON path (nothing run, database untouched);\n"
      "3 the sweep could not run: database in use by another sweep, not a froth database or unreadable,\n"
      "the work folder not writable (disk full); no case is recorded as failed for it, fix and rerun;\n"
      "130 interrupted (SIGINT/SIGTERM): running cases re-queued, the same command resumes.");
  auto* app = command.app;
  app->add_option("campaign", options->campaign_file, "campaign JSON file")->required()->check(CLI::ExistingFile);
  app->add_option("--db", options->db_path, "results database (created if missing)")->capture_default_str();
  app->add_option("--workers", *workers, "worker processes (default: fill the cores with --threads)")
      ->check(CLI::PositiveNumber);
  app->add_option("--threads", *threads, "OpenMP threads per worker (default: cores / workers)")
      ->check(CLI::PositiveNumber);
  app->add_option("--retries", options->retries, "extra attempts for a crashed worker")->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_option("--case-timeout", *timeout, "seconds before a case is killed (counts as a crash)")
      ->check(positive_finite());
  app->add_option("--max-memory", *max_memory,
                  "per worker: a case whose memory estimate exceeds it is not started (e.g. 8G; default: the "
                  "memory available when it starts)")
      ->transform(CLI::AsSizeValue(false));
  app->add_flag("--dry-run", options->dry_run, "print the expanded cases (ids, parameters, done or not) and exit");
  app->add_flag("--retry-failed", options->retry_failed, "run cases recorded as failed again");
  app->add_option("--work-dir", *work_dir, "folder of the case folders (default: froth-work next to the db)");
  app->add_option("--worker", *worker, "worker executable (testing): invoked as WORKER run CASE --out DIR --threads T")
      ->group("");  // advanced: hidden from --help
  command.run = [options, workers, threads, timeout, worker, work_dir, max_memory] {
    // Read by every `froth run` worker (as its --max-memory), also through a batch system.
    if (*max_memory > 0) ::setenv("FROTH_MAX_MEMORY", std::to_string(*max_memory).c_str(), 1);
    if (*workers > 0) options->workers = *workers;
    if (*threads > 0) options->threads = *threads;
    if (*timeout > 0) options->case_timeout_seconds = *timeout;
    if (!worker->empty()) options->worker = *worker;
    if (!work_dir->empty()) options->work_dir = *work_dir;
    return sweep::run_sweep(*options, sweep::engine_resolver(), std::cout, std::cerr);
  };
  return command;
}

}  // namespace froth::cli
