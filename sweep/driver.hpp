#pragma once
// `froth sweep`: validate and expand a campaign, record it, run what is not done on a backend,
// ingest every result in its own transaction, then store the curves and fits.
#include <filesystem>
#include <iosfwd>
#include <optional>

#include "engine/exit_codes.hpp"
#include "sweep/resolver.hpp"
#include "sweep/slurm.hpp"

namespace froth::sweep {

enum class BackendKind { local, slurm };

inline constexpr int exit_cases_failed = exit_failed;

// The lock file beside a database, held by the driver for its run (engine/io/file_lock.hpp).
std::filesystem::path database_lock_path(const std::filesystem::path& db_path);
// The lock file in each case folder, held by whoever computes the case.
inline constexpr const char* case_lock_name = "froth.lock";

struct SweepOptions {
  std::filesystem::path campaign_file;
  std::filesystem::path db_path = "froth.db";
  std::optional<int> workers;
  std::optional<int> threads;
  int retries = 2;                          // extra attempts after a crash
  std::optional<double> case_timeout_seconds;
  bool dry_run = false;
  bool retry_failed = false;                // re-queue cases recorded as failed
  std::optional<std::filesystem::path> worker;    // default: this executable
  std::optional<std::filesystem::path> work_dir;  // default: froth-work next to the database
  BackendKind backend = BackendKind::local;
  slurm::SlurmOptions slurm;                      // with backend slurm
};

struct WorkerShape {
  int workers = 1;
  int threads = 1;
};
// Fills the machine without oversubscribing (workers * threads <= cores) for `cases` to run.
WorkerShape choose_worker_shape(std::optional<int> workers, std::optional<int> threads, int cores, int cases);

// The process exit code (engine/exit_codes.hpp): 0 all cases done (with --detach: submitted); 1 some
// cases failed; 2 invalid input (database untouched); 3 the sweep could not run (database in use by
// another sweep, not a froth database, a write failed, sbatch refused); 130 interrupted (the same
// command resumes; Slurm tasks keep running and the same command reattaches to them).
int run_sweep(const SweepOptions& options, const CaseResolver& resolver, std::ostream& out, std::ostream& err);

// Cores this process may use.
int available_cores();

}  // namespace froth::sweep
