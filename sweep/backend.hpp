#pragma once
// Where the workers run. The driver hands out jobs and collects their ends; the local pool forks
// `froth run` processes; a Slurm array backend would implement the same interface (docs/campaigns.md).
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace froth::sweep {

struct Job {
  std::string case_id;
  std::filesystem::path case_file;  // case.json
  std::filesystem::path out_dir;    // result.json, trajectory.h5md, log
  int threads = 1;
  // The token of the case folder's lock, held by the driver: the worker receives it as
  // FROTH_LOCK_TOKEN and so runs under that lock instead of taking its own (engine/io/file_lock.hpp).
  std::string lock_token;
};

struct JobEnd {
  std::string case_id;
  std::optional<int> exit_code;  // none: killed by a signal or timed out
  int signal = 0;
  bool timed_out = false;
  double wall_seconds = 0;
  std::string killed_by;  // who ended it, when known: "time limit (Slurm TIMEOUT)"
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual int capacity() const = 0;  // jobs that may run at once
  virtual int running() const = 0;
  virtual void start(const Job& job) = 0;
  // Waits up to `timeout` for jobs to end; returns those that did (possibly none).
  virtual std::vector<JobEnd> wait(std::chrono::milliseconds timeout) = 0;
  // Stops every running job (SIGTERM, then SIGKILL after a grace period) and returns their ids.
  virtual std::vector<std::string> stop_all() = 0;
};

struct LocalPoolOptions {
  std::filesystem::path worker;            // executable invoked as `worker run CASE --out DIR --threads T`
  int workers = 1;
  std::optional<double> case_timeout_seconds;
};

// Fork/exec pool on this machine; each worker in its own process group with OMP_NUM_THREADS set, its
// stdout and stderr appended to DIR/log, and killed if the driver dies.
std::unique_ptr<Backend> make_local_pool(const LocalPoolOptions& options);

}  // namespace froth::sweep
