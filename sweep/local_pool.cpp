#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

#include "sweep/backend.hpp"

namespace froth::sweep {
namespace {

using Clock = std::chrono::steady_clock;

struct RunningJob {
  std::string case_id;
  Clock::time_point started;
  bool timed_out = false;
};

class LocalPool final : public Backend {
 public:
  explicit LocalPool(LocalPoolOptions options) : options_(std::move(options)) {}
  ~LocalPool() override { stop_all(); }

  int capacity() const override { return options_.workers; }
  int running() const override { return static_cast<int>(jobs_.size()); }

  void start(const Job& job) override {
    // Everything the child needs is prepared before fork: it only calls async-signal-safe functions.
    const std::string worker = options_.worker.string();
    // Cases that differ only in (epsilon, sigma, E, ...) share one initial configuration per (phi, size,
    // seed), as the paper did: workers cache them in the work directory.
    const std::string config_cache = (job.out_dir.parent_path() / "configurations").string();
    std::vector<std::string> args = {worker, "run", job.case_file.string(), "--out", job.out_dir.string(),
                                     "--threads", std::to_string(job.threads), "--config-cache", config_cache};
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    const std::string threads = std::to_string(job.threads);
    const std::string lock_token = job.lock_token;
    const std::string log = (job.out_dir / "log").string();
    const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) throw std::runtime_error("cannot open " + log + ": " + std::strerror(errno));
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(log_fd);
      throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
    }
    if (pid == 0) {
      ::setpgid(0, 0);
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // a killed driver leaves no orphans computing
      if (::getppid() != parent) ::_exit(127);
      ::dup2(log_fd, STDOUT_FILENO);
      ::dup2(log_fd, STDERR_FILENO);
      const int null_fd = ::open("/dev/null", O_RDONLY);
      if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
      ::setenv("OMP_NUM_THREADS", threads.c_str(), 1);
      if (lock_token.empty())
        ::unsetenv("FROTH_LOCK_TOKEN");
      else
        ::setenv("FROTH_LOCK_TOKEN", lock_token.c_str(), 1);
      ::execv(worker.c_str(), argv.data());
      const char message[] = "froth sweep: cannot execute the worker\n";
      [[maybe_unused]] const auto ignored = ::write(STDERR_FILENO, message, sizeof message - 1);
      ::_exit(127);
    }
    ::close(log_fd);
    ::setpgid(pid, pid);  // also from the parent: no race with an early kill
    jobs_[pid] = {job.case_id, Clock::now(), false};
  }

  std::vector<JobEnd> wait(std::chrono::milliseconds timeout) override {
    const auto deadline = Clock::now() + timeout;
    std::vector<JobEnd> ended;
    while (true) {
      enforce_timeouts();
      for (auto it = jobs_.begin(); it != jobs_.end();) {
        int status = 0;
        const pid_t done = ::waitpid(it->first, &status, WNOHANG);
        if (done == it->first) {
          ended.push_back(describe(it->second, status));
          ::kill(-it->first, SIGKILL);  // anything the worker left behind in its group
          it = jobs_.erase(it);
        } else {
          ++it;
        }
      }
      if (!ended.empty() || jobs_.empty() || Clock::now() >= deadline) return ended;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  std::vector<std::string> stop_all() override {
    std::vector<std::string> stopped;
    for (const auto& [pid, job] : jobs_) ::kill(-pid, SIGTERM);
    const auto grace = Clock::now() + std::chrono::seconds(5);
    while (!jobs_.empty()) {
      for (auto it = jobs_.begin(); it != jobs_.end();) {
        int status = 0;
        if (::waitpid(it->first, &status, WNOHANG) == it->first) {
          ::kill(-it->first, SIGKILL);
          stopped.push_back(it->second.case_id);
          it = jobs_.erase(it);
        } else {
          if (Clock::now() >= grace) ::kill(-it->first, SIGKILL);
          ++it;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return stopped;
  }

 private:
  void enforce_timeouts() {
    if (!options_.case_timeout_seconds) return;
    for (auto& [pid, job] : jobs_)
      if (!job.timed_out &&
          std::chrono::duration<double>(Clock::now() - job.started).count() > *options_.case_timeout_seconds) {
        job.timed_out = true;
        ::kill(-pid, SIGKILL);
      }
  }

  static JobEnd describe(const RunningJob& job, int status) {
    JobEnd end;
    end.case_id = job.case_id;
    end.timed_out = job.timed_out;
    end.wall_seconds = std::chrono::duration<double>(Clock::now() - job.started).count();
    if (WIFEXITED(status) && !job.timed_out) end.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) end.signal = WTERMSIG(status);
    return end;
  }

  LocalPoolOptions options_;
  std::map<pid_t, RunningJob> jobs_;
};

}  // namespace

std::unique_ptr<Backend> make_local_pool(const LocalPoolOptions& options) {
  if (options.workers < 1) throw std::invalid_argument("the local pool needs at least one worker");
  return std::make_unique<LocalPool>(options);
}

}  // namespace froth::sweep
