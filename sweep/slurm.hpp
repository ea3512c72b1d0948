#pragma once
// The Slurm side of `froth sweep --backend slurm` (README "Running on a cluster"): array job scripts,
// sbatch, squeue, and why a task ended. The driver stays the only database writer: a task runs
// `froth run` on its case folder (found through the batch's manifest) and leaves there, next to
// result.json, the sentinel task-end.json with its exit status and times. Slurm's accounting (sacct)
// is not needed: clusters without slurmdbd are common.
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace froth::sweep::slurm {

struct SlurmOptions {
  std::optional<std::string> partition;
  std::optional<std::string> account;
  std::optional<std::string> time_limit;  // sbatch --time, e.g. "2:00:00" or "1-12:00:00"
  std::optional<std::string> memory;      // sbatch --mem, e.g. "4G"
  int cpus_per_task = 1;                  // also the worker's --threads
  std::optional<int> throttle;            // %M: at most this many tasks of an array run at once
  std::vector<std::string> sbatch_lines;  // site specifics, "#SBATCH " added when missing
  std::optional<std::filesystem::path> template_file;  // lines copied into every script
  bool detach = false;                    // submit, record, return
  double poll_seconds = 5;                // first squeue interval; backs off while nothing changes
  double poll_max_seconds = 60;
};

// One array job: task i computes the case folder on line i + 1 of the manifest.
struct ArrayBatch {
  std::string campaign;
  std::filesystem::path script;
  std::filesystem::path manifest;
  std::vector<std::filesystem::path> case_dirs;
};

inline constexpr const char* task_end_file = "task-end.json";

// "froth-<campaign>": what squeue and the scripts call the campaign's jobs.
std::string job_name(const std::string& campaign);
// "0-K" or "0-K%M".
std::string array_spec(std::size_t tasks, std::optional<int> throttle);
// Where Slurm writes a task's own output (its "CANCELLED ... DUE TO TIME LIMIT" line among others).
std::filesystem::path task_output(const std::filesystem::path& work_dir, const std::string& campaign,
                                  const std::string& job_id, int array_index);

// The batch script (site lines, the wrapper that writes task-end.json). Throws if the template file
// cannot be read.
std::string array_script(const ArrayBatch& batch, const SlurmOptions& options, const std::filesystem::path& worker,
                         const std::filesystem::path& work_dir);

// Slurm's commands, as run on the login node. Each throws SlurmError with the command's own words
// when it cannot run or fails.
class SlurmError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Refuses early, with what to install or where to run, when sbatch or squeue are missing.
void require_slurm_commands();
// MaxArraySize from `scontrol show config` (task indices 0 .. MaxArraySize-1); 1001 if not reported.
int max_array_size();
// `sbatch --parsable --array=SPEC script`: the job id.
std::string submit(const std::filesystem::path& script, const std::string& array);
// `sbatch --test-only`: Slurm's verdict on a script, without submitting it.
std::string test_only(const std::filesystem::path& script, const std::string& array);

// Array tasks still in the queue ("JOB_INDEX" -> PENDING, RUNNING, COMPLETING, ...) among `job_ids`,
// or none when squeue did not answer (then nothing may be concluded).
std::optional<std::map<std::string, std::string>> queued_tasks(const std::set<std::string>& job_ids,
                                                               const std::string& campaign);
std::string task_key(const std::string& job_id, int array_index);

// What the task's wrapper recorded, if task-end.json is there and names this task.
struct TaskEnd {
  int exit_code = 0;
  bool terminated = false;  // the wrapper received SIGTERM (Slurm's kill, scancel, time limit)
  std::string host;
  double started_at = 0, ended_at = 0;
};
std::optional<TaskEnd> read_task_end(const std::filesystem::path& case_dir, const std::string& job_id,
                                     int array_index);

// Why Slurm ended a task that did not finish by itself: "time limit (Slurm TIMEOUT)",
// "cancelled (Slurm CANCELLED)", "out of memory", "node failure", ... from `scontrol show job`
// while the controller remembers the task (MinJobAge), else from the task's output file.
std::string killed_by(const std::string& job_id, int array_index, const std::filesystem::path& output_file);

// For `froth status`: the campaign's submitted tasks by what squeue says of them now, with job ids:
// "  Slurm: 12 pending, 2 running, 1 ended (not yet collected: run the sweep again) in jobs 41, 42".
struct TaskRef {
  std::string job_id;
  int array_index = 0;
};
std::string status_report(const std::vector<TaskRef>& tasks, const std::string& campaign);

}  // namespace froth::sweep::slurm
