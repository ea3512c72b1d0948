#include "sweep/slurm.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

namespace froth::sweep::slurm {
namespace fs = std::filesystem;

namespace {

struct ProgramOutput {
  int code = -1;      // exit status; -1: could not be run or killed by a signal
  std::string text;   // stdout and stderr together
};

// Runs a program (found on PATH) without a shell, so no argument is ever reinterpreted.
ProgramOutput run_program(const std::vector<std::string>& arguments) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) throw SlurmError(std::string("pipe failed: ") + std::strerror(errno));
  std::vector<std::string> args = arguments;
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    throw SlurmError(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::dup2(pipe_fds[1], STDOUT_FILENO);
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::execvp(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  ProgramOutput output;
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    output.text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  output.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return output;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

std::string joined(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : " ") + word;
  return text;
}

ProgramOutput run_checked(const std::vector<std::string>& arguments) {
  ProgramOutput output = run_program(arguments);
  if (output.code == 127 && output.text.empty())
    throw SlurmError("cannot run " + arguments[0] + ": not found on PATH");
  if (output.code != 0)
    throw SlurmError("`" + joined(arguments) + "` failed (exit " + std::to_string(output.code) +
                     "): " + trimmed(output.text));
  return output;
}

// Single quotes for bash: the paths come from the user's file system.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string sbatch_line(const std::string& line) {
  return line.rfind("#SBATCH", 0) == 0 ? line : "#SBATCH " + line;
}

// JobState of the task while the controller still remembers it.
std::optional<std::string> controller_state(const std::string& job_id, int array_index) {
  const ProgramOutput output = run_program({"scontrol", "show", "job", "-o", task_key(job_id, array_index)});
  if (output.code != 0) return std::nullopt;
  std::smatch match;
  static const std::regex state(R"(JobState=([A-Z_]+))");
  if (!std::regex_search(output.text, match, state)) return std::nullopt;
  return match[1].str();
}

std::optional<std::string> describe_state(const std::string& state) {
  if (state == "TIMEOUT") return "time limit (Slurm TIMEOUT)";
  if (state == "CANCELLED") return "cancelled (Slurm CANCELLED: scancel or an administrator)";
  if (state == "NODE_FAIL") return "node failure (Slurm NODE_FAIL)";
  if (state == "OUT_OF_MEMORY") return "out of memory (Slurm OUT_OF_MEMORY)";
  if (state == "PREEMPTED") return "preempted (Slurm PREEMPTED)";
  if (state == "BOOT_FAIL") return "node boot failure (Slurm BOOT_FAIL)";
  if (state == "DEADLINE") return "deadline (Slurm DEADLINE)";
  return std::nullopt;
}

// slurmstepd's own words in the task's output, for tasks the controller has forgotten.
std::optional<std::string> output_reason(const fs::path& output_file) {
  const std::string text = read_text(output_file);
  if (text.find("DUE TO TIME LIMIT") != std::string::npos) return "time limit (Slurm TIMEOUT)";
  if (text.find("DUE TO NODE FAILURE") != std::string::npos) return "node failure (Slurm NODE_FAIL)";
  if (text.find("DUE TO PREEMPTION") != std::string::npos) return "preempted (Slurm PREEMPTED)";
  if (text.find("oom-kill") != std::string::npos || text.find("Out Of Memory") != std::string::npos)
    return "out of memory (Slurm OUT_OF_MEMORY)";
  if (text.find("CANCELLED AT") != std::string::npos)
    return "cancelled (Slurm CANCELLED: scancel or an administrator)";
  return std::nullopt;
}

}  // namespace

std::string job_name(const std::string& campaign) { return "froth-" + campaign; }

std::string array_spec(std::size_t tasks, std::optional<int> throttle) {
  std::ostringstream spec;  // not string + to_string: GCC 12 warns falsely (-Wrestrict) on that
  spec << "0-" << (tasks == 0 ? 0 : tasks - 1);
  if (throttle) spec << "%" << *throttle;
  return spec.str();
}

std::string task_key(const std::string& job_id, int array_index) {
  return job_id + "_" + std::to_string(array_index);
}

fs::path task_output(const fs::path& work_dir, const std::string& campaign, const std::string& job_id,
                     int array_index) {
  return work_dir / "slurm" / (job_name(campaign) + "-" + task_key(job_id, array_index) + ".out");
}

std::string array_script(const ArrayBatch& batch, const SlurmOptions& options, const fs::path& worker,
                         const fs::path& work_dir) {
  std::ostringstream s;
  const std::string threads = std::to_string(options.cpus_per_task);
  s << "#!/bin/bash\n"
    << "#SBATCH --job-name=" << job_name(batch.campaign) << "\n"
    << "#SBATCH --array=" << array_spec(batch.case_dirs.size(), options.throttle) << "\n"
    << "#SBATCH --cpus-per-task=" << threads << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --output=" << (work_dir / "slurm" / (job_name(batch.campaign) + "-%A_%a.out")).string() << "\n"
    << "#SBATCH --chdir=" << work_dir.string() << "\n";
  if (options.partition) s << "#SBATCH --partition=" << *options.partition << "\n";
  if (options.account) s << "#SBATCH --account=" << *options.account << "\n";
  if (options.time_limit) s << "#SBATCH --time=" << *options.time_limit << "\n";
  if (options.memory) s << "#SBATCH --mem=" << *options.memory << "\n";
  for (const std::string& line : options.sbatch_lines) s << sbatch_line(line) << "\n";
  if (options.template_file) {
    std::ifstream in(*options.template_file);
    if (!in) throw SlurmError("cannot read the sbatch template " + options.template_file->string());
    s << "# from " << options.template_file->string() << ":\n" << in.rdbuf();
    s << "\n";
  }
  s << R"sh(
# Written by `froth sweep --backend slurm`. Task i runs `froth run` on the case folder named on line
# i + 1 of the manifest, then writes task-end.json there (exit status, times): the driver reads how
# the task ended from that file, not from Slurm's accounting. Slurm's SIGTERM (time limit, scancel)
# lets froth write its checkpoint, so a retried task resumes.
set -u
manifest=)sh" << quoted(batch.manifest.string()) << R"sh(
dir=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" "$manifest")
if [ -z "$dir" ] || [ ! -d "$dir" ]; then
  echo "froth: task $SLURM_ARRAY_TASK_ID: no case folder on line $((SLURM_ARRAY_TASK_ID + 1)) of $manifest" >&2
  exit 2
fi
rm -f "$dir/task-end.json"
started=$(date +%s.%N)
echo "---- froth slurm task ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID} on $(hostname) at $(date -u +%FT%TZ)" >>"$dir/log"
terminated=false
trap 'terminated=true' TERM
export OMP_NUM_THREADS=)sh" << threads << R"sh(
)sh" << quoted(worker.string()) << R"sh( run "$dir/case.json" --out "$dir" --threads )sh" << threads
    << R"sh( --config-cache )sh" << quoted((work_dir / "configurations").string()) << R"sh( >>"$dir/log" 2>&1 &
worker=$!
# A wait interrupted by the TERM trap returns early: wait again while the worker lives. (A last
# `wait` after it ended returns -1 under slurmstepd, so the status is the loop's.)
while :; do
  wait "$worker"
  code=$?
  kill -0 "$worker" 2>/dev/null || break
done
printf '{"exit_code": %d, "terminated": %s, "slurm_job_id": "%s", "slurm_array_index": %d, "host": "%s", "started_at": %s, "ended_at": %s}\n' \
  "$code" "$terminated" "$SLURM_ARRAY_JOB_ID" "$SLURM_ARRAY_TASK_ID" "$(hostname)" "$started" "$(date +%s.%N)" \
  >"$dir/task-end.json.tmp"
mv -f "$dir/task-end.json.tmp" "$dir/task-end.json"
exit "$code"
)sh";
  return s.str();
}

void require_slurm_commands() {
  for (const char* command : {"sbatch", "squeue", "scontrol"}) {
    const ProgramOutput output = run_program({command, "--version"});
    if (output.code == 127 && output.text.empty())
      throw SlurmError(std::string(command) +
                       " not found: run froth sweep --backend slurm on a Slurm login node (the Debian "
                       "package slurm-client provides the commands)");
    if (output.code != 0)
      throw SlurmError(std::string(command) + " --version failed (is SLURM_CONF right?): " + trimmed(output.text));
  }
}

int max_array_size() {
  const ProgramOutput output = run_checked({"scontrol", "show", "config"});
  std::smatch match;
  static const std::regex line(R"(MaxArraySize\s*=\s*(\d+))");
  if (std::regex_search(output.text, match, line)) return std::max(1, std::stoi(match[1].str()));
  return 1001;
}

std::string submit(const fs::path& script, const std::string& array) {
  const ProgramOutput output = run_checked({"sbatch", "--parsable", "--array=" + array, script.string()});
  std::istringstream lines(output.text);
  static const std::regex job_line(R"(^(\d+)(;.*)?$)");
  std::smatch match;
  for (std::string line; std::getline(lines, line);)
    if (std::regex_match(line, match, job_line)) return match[1].str();
  throw SlurmError("sbatch gave no job id for " + script.string() + ": " + trimmed(output.text));
}

std::string test_only(const fs::path& script, const std::string& array) {
  const ProgramOutput output = run_program({"sbatch", "--test-only", "--array=" + array, script.string()});
  return trimmed(output.text);
}

std::optional<std::map<std::string, std::string>> queued_tasks(const std::set<std::string>& job_ids,
                                                               const std::string& campaign) {
  // By job name, not by -j: squeue refuses a list of job ids when one has left the controller.
  const ProgramOutput output = run_program({"squeue", "--noheader", "--array", "--me", "--name=" + job_name(campaign),
                                            "--format=%i|%T"});
  if (output.code != 0) return std::nullopt;
  std::map<std::string, std::string> tasks;
  std::istringstream lines(output.text);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t bar = line.find('|');
    const std::size_t underscore = line.find('_');
    if (bar == std::string::npos || underscore == std::string::npos || underscore > bar) continue;
    if (job_ids.count(line.substr(0, underscore)) == 0) continue;
    tasks[line.substr(0, bar)] = line.substr(bar + 1);
  }
  return tasks;
}

std::optional<TaskEnd> read_task_end(const fs::path& case_dir, const std::string& job_id, int array_index) {
  try {
    std::ifstream in(case_dir / task_end_file);
    if (!in) return std::nullopt;
    const nlohmann::json end = nlohmann::json::parse(in);
    if (end.value("slurm_job_id", "") != job_id || end.value("slurm_array_index", -1) != array_index)
      return std::nullopt;  // an earlier attempt's
    return TaskEnd{end.at("exit_code").get<int>(), end.value("terminated", false), end.value("host", ""),
                   end.value("started_at", 0.0), end.value("ended_at", 0.0)};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string killed_by(const std::string& job_id, int array_index, const fs::path& output_file) {
  if (const auto state = controller_state(job_id, array_index))
    if (const auto described = describe_state(*state)) return *described;
  if (const auto reason = output_reason(output_file)) return *reason;
  return "ended by Slurm for a reason it no longer reports (see " + output_file.string() + ")";
}

std::string status_report(const std::vector<TaskRef>& tasks, const std::string& campaign) {
  if (tasks.empty()) return "";
  std::set<std::string> jobs;
  for (const TaskRef& task : tasks) jobs.insert(task.job_id);
  std::string job_text;
  for (const std::string& job : jobs) job_text += (job_text.empty() ? "" : ", ") + job;
  job_text = (jobs.size() == 1 ? "job " : "jobs ") + job_text;
  std::ostringstream out;
  const auto queued = queued_tasks(jobs, campaign);
  if (!queued) {
    out << "  Slurm: " << tasks.size() << " tasks submitted in " << job_text << " (squeue not reachable from here)\n";
    return out.str();
  }
  int pending = 0, running = 0, ended = 0;
  for (const TaskRef& task : tasks) {
    const auto found = queued->find(task_key(task.job_id, task.array_index));
    if (found == queued->end()) ++ended;
    else if (found->second == "PENDING") ++pending;
    else ++running;  // RUNNING, COMPLETING, CONFIGURING, SUSPENDED
  }
  out << "  Slurm: " << pending << " pending, " << running << " running, " << ended << " ended";
  if (ended > 0) out << " (not yet collected: run the same froth sweep command)";
  out << " in " << job_text << "\n";
  return out.str();
}

}  // namespace froth::sweep::slurm
