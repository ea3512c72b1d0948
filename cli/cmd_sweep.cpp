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
  auto backend = std::make_shared<std::string>("local");
  auto cpus_per_task = std::make_shared<int>(0);
  auto throttle = std::make_shared<int>(0);
  auto partition = std::make_shared<std::string>();
  auto account = std::make_shared<std::string>();
  auto time_limit = std::make_shared<std::string>();
  auto memory = std::make_shared<std::string>();
  auto template_file = std::make_shared<std::string>();
  auto max_memory = std::make_shared<std::uint64_t>(0);
  Command command;
  command.app = parent.add_subcommand(
      "sweep",
      "Run a campaign (docs/campaigns.md): validate and expand it, run every case not yet done in a pool\n"
      "of `froth run` workers (--backend local) or as Slurm array jobs (--backend slurm), record\n"
      "everything in the database. Run it again to resume (with Slurm: to reattach to the jobs it\n"
      "submitted, collect what finished and resubmit only what is missing or failed).\n"
      "One sweep per database at a time (it holds DB.lock); a case folder another sweep is computing is\n"
      "waited for, then its result is taken over.\n"
      "Exit status: 0 every case done (--detach: submitted); 1 some cases failed (froth status/table say\n"
      "which and why); 2 invalid input: the campaign or an option, named by its JSON path (nothing run,\n"
      "database untouched); 3 the sweep could not run: database in use by another sweep, not a froth\n"
      "database or unreadable, the work folder not writable (disk full; also found when a worker exits 3:\n"
      "the sweep then writes a probe, and stops rather than spend retries), Slurm's sbatch refused; no case is\n"
      "recorded as failed for it, fix and rerun; 130 interrupted (SIGINT/SIGTERM): running cases re-queued\n"
      "(Slurm tasks keep running), the same command resumes.\n"
      "Slurm example (README \"Running on a cluster\"): froth sweep campaigns/figure10-paper.json \\\n"
      "  --backend slurm --cpus-per-task 1 --time-limit 1-00:00:00 --partition compute --work-dir /scratch/$USER/f10");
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
  app->add_flag("--dry-run", options->dry_run,
                "print the expanded cases and what they cost, run nothing: per case its id, state, CPU time\n"
                "(~ estimated by the cost model for one thread; measured for done cases) and estimated memory; then\n"
                "the CPU to run, the largest case and memory, the wall time on --workers x --threads (ideal scaling\n"
                "over workers) and the done cases' measured cost against their estimate. With --backend slurm also\n"
                "a --time-limit (2 x the largest case, at least 10 min) and --mem per array task, the core-hours and\n"
                "the array scripts (docs/campaigns.md \"Cost before it runs\"). Reads the database only");
  app->add_flag("--retry-failed", options->retry_failed, "run cases recorded as failed again");
  app->add_option("--work-dir", *work_dir, "folder of the case folders (default: froth-work next to the db)");
  app->add_option("--backend", *backend, "where the workers run: local (this machine) or slurm (array jobs)")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  const std::string slurm_group = "Slurm (--backend slurm)";
  app->add_option("--cpus-per-task", *cpus_per_task,
                  "cores per array task, also each worker's --threads (default: --threads, else 1)")
      ->check(CLI::PositiveNumber)->group(slurm_group);
  app->add_option("--partition", *partition, "sbatch --partition")->group(slurm_group);
  app->add_option("--account", *account, "sbatch --account")->group(slurm_group);
  app->add_option("--time-limit", *time_limit, "sbatch --time per task, e.g. 12:00:00 (killed tasks are retried and "
                                               "resume from their checkpoint)")->group(slurm_group);
  app->add_option("--mem", *memory, "sbatch --mem per task, e.g. 4G")->group(slurm_group);
  app->add_option("--throttle", *throttle, "at most this many tasks of an array run at once (--array=0-K%M)")
      ->check(CLI::PositiveNumber)->group(slurm_group);
  app->add_option("--sbatch-line", options->slurm.sbatch_lines,
                  "extra line for every script, e.g. '--qos=long' (repeatable; '#SBATCH ' is added)")
      ->group(slurm_group);
  app->add_option("--sbatch-template", *template_file, "file whose lines (#SBATCH, module load, ...) go into every script")
      ->check(CLI::ExistingFile)->group(slurm_group);
  app->add_flag("--detach", options->slurm.detach,
                "submit, record the job ids and return; the same command later collects the results")
      ->group(slurm_group);
  app->add_option("--poll-seconds", options->slurm.poll_seconds, "first squeue interval (backs off to 60 s)")
      ->check(CLI::PositiveNumber)->group(slurm_group)->capture_default_str();
  app->add_option("--worker", *worker, "worker executable (testing): invoked as WORKER run CASE --out DIR --threads T")
      ->group("");  // advanced: hidden from --help
  command.run = [=] {
    // Read by every `froth run` worker (as its --max-memory), also through a batch system.
    if (*max_memory > 0) ::setenv("FROTH_MAX_MEMORY", std::to_string(*max_memory).c_str(), 1);
    options->backend = *backend == "slurm" ? sweep::BackendKind::slurm : sweep::BackendKind::local;
    options->slurm.cpus_per_task = *cpus_per_task > 0 ? *cpus_per_task : (*threads > 0 ? *threads : 1);
    if (*throttle > 0) options->slurm.throttle = *throttle;
    auto set = [](std::optional<std::string>& target, const std::string& value) {
      if (!value.empty()) target = value;
    };
    set(options->slurm.partition, *partition);
    set(options->slurm.account, *account);
    set(options->slurm.time_limit, *time_limit);
    set(options->slurm.memory, *memory);
    if (!template_file->empty()) options->slurm.template_file = *template_file;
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
