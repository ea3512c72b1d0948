#include "sweep/driver.hpp"

#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "db/store.hpp"
#include "engine/case/json_file.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/io/file_lock.hpp"
#include "engine/scenes/memory_estimate.hpp"
#include "sweep/backend.hpp"
#include "sweep/campaign.hpp"
#include "sweep/cost_report.hpp"
#include "sweep/curves.hpp"
#include "sweep/progress.hpp"
#include "sweep/result_check.hpp"

namespace froth::sweep {
namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t interrupted = 0;
extern "C" void on_interrupt(int) { interrupted = 1; }

// Restores the previous handlers when the sweep returns.
class InterruptGuard {
 public:
  InterruptGuard() {
    interrupted = 0;
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int_);
    sigaction(SIGTERM, &action, &previous_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
  }

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

std::string log_tail(const fs::path& log, std::size_t max_lines = 20, std::size_t max_bytes = 4000) {
  std::ifstream in(log, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(in.tellg());
  const std::size_t start = size > max_bytes ? size - max_bytes : 0;
  in.seekg(static_cast<std::streamoff>(start));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t cut = text.size();
  for (std::size_t lines = 0; cut > 0 && lines <= max_lines;)
    if (text[--cut] == '\n' && cut + 1 < text.size()) ++lines;
  return cut == 0 ? text : text.substr(cut + 1);
}

std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of("\n");
  if (end == std::string::npos) return "";
  const std::size_t start = text.rfind('\n', end);
  return text.substr(start == std::string::npos ? 0 : start + 1, end + 1 - (start == std::string::npos ? 0 : start + 1));
}

std::string value_text(const Json& value) { return value.is_string() ? value.get<std::string>() : value.dump(); }

std::string last_component(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

// The swept values of a case, short: `phi=0.2 epsilon=0.008 sigma=0.9`.
std::string key_parameters(const ExpandedCase& expanded, const Campaign& campaign) {
  std::string text;
  auto add = [&text](const std::string& word) { text += (text.empty() ? "" : " ") + word; };
  const auto& axes = campaign.sweeps[static_cast<std::size_t>(expanded.sweep_index)];
  for (std::size_t axis = 0; axis < expanded.choices.size(); ++axis) {
    const Json& value = axes[axis].values[static_cast<std::size_t>(expanded.choices[axis].value_index)];
    if (value.is_object() && !value.empty())
      for (const auto& [path, leaf] : flatten(value)) add(last_component(path) + "=" + value_text(leaf));
    else
      add(last_component(axes[axis].path) + "=" + value_text(value));
  }
  if (campaign.replicas > 1) add("replica=" + std::to_string(expanded.replica));
  return text.empty() ? "(base)" : text;
}

std::string exit_description(const JobEnd& end, const std::optional<double>& timeout) {
  if (!end.killed_by.empty()) return end.killed_by;
  if (end.timed_out) return "timeout after " + format_duration(timeout.value_or(0));
  if (end.exit_code) return "exit " + std::to_string(*end.exit_code);
  return "signal " + std::to_string(end.signal);
}

// Anything but "failed" is a finished simulation (the worker's exit code says the same).
bool succeeded(const Json& result) {
  return result.contains("status") && result["status"].is_string() && result["status"] != "failed";
}

std::string format_eta(const Json& result) {
  char text[96];
  const Json eta = result.value("eta_r", Json());
  const Json stderr_value = result.value("eta_r_stderr", Json());
  if (!eta.is_number()) return "eta_r=null";
  if (stderr_value.is_number())
    std::snprintf(text, sizeof text, "eta_r=%.4f ± %.2g", eta.get<double>(), stderr_value.get<double>());
  else
    std::snprintf(text, sizeof text, "eta_r=%.4f", eta.get<double>());
  return text;
}

// "jobs 41, 42" of the tasks, in order.
std::string job_list(const std::vector<db::SlurmTask>& tasks) {
  std::set<std::string> jobs;
  for (const db::SlurmTask& task : tasks) jobs.insert(task.slurm_job_id);
  std::string text = jobs.size() == 1 ? "job " : "jobs ";
  bool first = true;
  for (const std::string& job : jobs) text += (first ? "" : ", ") + job, first = false;
  return text;
}

fs::path this_executable() { return fs::read_symlink("/proc/self/exe"); }

fs::path work_dir_of(const SweepOptions& options) {
  return fs::absolute(options.work_dir.value_or(fs::absolute(options.db_path).parent_path() / "froth-work"));
}

class SweepRun {
 public:
  SweepRun(const SweepOptions& options, const Campaign& campaign, std::vector<ResolvedCase> cases,
           FileLock database_lock, std::ostream& out, std::ostream& err)
      : options_(options), campaign_(campaign), cases_(std::move(cases)), out_(out), err_(err),
        database_lock_(std::move(database_lock)), database_(options.db_path, db::OpenMode::read_write),
        host_(host_name()),
        tty_(&out == &std::cout && ::isatty(STDOUT_FILENO)) {
    work_dir_ = work_dir_of(options);
    for (std::size_t i = 0; i < cases_.size(); ++i) index_of_[cases_[i].case_id] = i;
  }

  int run() {
    campaign_id_ = db::record_campaign(database_, record(), memberships());
    std::deque<std::string> queue = initial_queue();
    if (options_.backend == BackendKind::slurm) return run_on_slurm(queue);
    if (const auto tasks = db::campaign_slurm_tasks(database_, campaign_id_); !tasks.empty())
      err_ << "froth sweep: " << tasks.size() << " cases are in Slurm jobs (" << job_list(tasks)
           << "); they are left to them: collect them with --backend slurm\n";
    const int cores = available_cores();
    shape_ = choose_worker_shape(options_.workers, options_.threads, cores, static_cast<int>(queue.size()));
    if (shape_.workers * shape_.threads > cores)
      err_ << "froth sweep: warning: " << shape_.workers << " workers x " << shape_.threads
           << " threads oversubscribe the " << cores << " cores\n";
    const fs::path worker = options_.worker.value_or(fs::read_symlink("/proc/self/exe"));
    auto backend = make_local_pool({worker, shape_.workers, options_.case_timeout_seconds});
    db::record_run_start(database_, campaign_id_, shape_.workers, shape_.threads, ::getpid(), host_);
    out_ << "froth sweep " << campaign_.name << ": " << cases_.size() << " cases, " << queue.size()
         << " to run on " << shape_.workers << " workers x " << shape_.threads << " threads\n";
    const int code = dispatch_all(*backend, queue);
    if (code != exit_ok) return code;  // interrupted, or the work folder cannot be written
    return finish();
  }

 private:
  db::CampaignRecord record() const {
    return {campaign_.name, campaign_.description, campaign_.definition, campaign_.fit_x};
  }

  std::vector<db::Membership> memberships() const {
    std::vector<db::Membership> members;
    for (const ResolvedCase& item : cases_)
      members.push_back({item.case_id, item.resolved, item.expanded.user_case, item.expanded.sweep_index,
                         item.expanded.replica});
    return members;
  }

  fs::path case_dir(const std::string& case_id) const { return work_dir_ / case_id; }

  int finish() {
    db::record_run_end(database_, campaign_id_);
    store_curves();
    const db::CampaignSummary summary = db::campaign_summaries(database_, campaign_.name).front();
    clear_status();
    out_ << "froth sweep " << campaign_.name << ": " << status_line(summary, db::unix_now(), std::nullopt) << "\n";
    return summary.failed > 0 ? exit_cases_failed : exit_ok;
  }

  // Cases not done: interrupted ones re-queued; results left by a worker the driver did not ingest
  // (killed in between) are ingested when the case is started, instead of recomputed.
  std::deque<std::string> initial_queue() {
    std::deque<std::string> queue;
    for (const db::CaseState& state : db::campaign_case_states(database_, campaign_id_)) {
      if (state.status == db::CaseStatus::done) continue;
      if (state.status == db::CaseStatus::failed && !options_.retry_failed) continue;
      if (state.status == db::CaseStatus::running && state.slurm_job_id) continue;  // its task decides
      if (state.status == db::CaseStatus::failed) db::reset_retries(database_, state.case_id);
      if (state.status != db::CaseStatus::queued) db::mark_queued(database_, state.case_id);
      queue.push_back(state.case_id);
    }
    return queue;
  }

  // Ingests a finished result.json already in the case folder (a driver killed before ingesting it,
  // or another database's sweep that computed the same case in the shared work folder).
  bool recover(const std::string& case_id) {
    const auto result = checked_result(case_id);
    if (!result || !succeeded(*result)) return false;
    db::ingest_result(database_, case_id, *result, result->value("wall_seconds", 0.0));
    print_finished(case_id, "done", format_eta(*result) + " (recovered from " +
                                        (case_dir(case_id) / "result.json").string() + ")");
    return true;
  }

  // DIR/result.json if it exists and passes result_problem(); a file that does not is quarantined
  // (renamed, with a message) so the case is computed again instead.
  std::optional<Json> checked_result(const std::string& case_id) {
    const fs::path file = case_dir(case_id) / "result.json";
    if (!fs::exists(file)) return std::nullopt;
    std::string problem;
    Json result;
    try {
      result = read_json_file(file.string());
      problem = result_problem(result, case_id, cases_[index_of_.at(case_id)].resolved);
    } catch (const std::exception& error) {
      problem = error.what();
    }
    if (problem.empty()) return result;
    rejected_[case_id] = problem;
    const fs::path moved = quarantine_result(case_dir(case_id));
    print_finished(case_id, "quarantined", "result.json rejected (" + problem + "), moved to " + moved.string() +
                                               "; the case is computed again");
    return std::nullopt;
  }

  enum class Start { started, recovered, busy };

  // The case folder's lock in a fresh folder, or none (said once per case) while another sweep holds it.
  std::optional<FileLock> lock_case_folder(const std::string& case_id) {
    fs::create_directories(case_dir(case_id));
    auto lock = FileLock::try_acquire(case_dir(case_id) / case_lock_name, "froth sweep " + options_.db_path.string());
    if (auto* held = std::get_if<FileLock>(&lock)) return std::move(*held);
    if (!told_waiting_[case_id])
      print_finished(case_id, "waiting",
                     "case folder in use by " + std::get<LockHolder>(lock).describe() + "; continuing when free");
    told_waiting_[case_id] = true;
    return std::nullopt;
  }

  // Takes the case folder's lock (refused while another sweep computes the same case there), then
  // ingests a result already there or starts a worker, which runs under the driver's lock.
  Start start(Backend& backend, const std::string& case_id) {
    const ResolvedCase& item = cases_[index_of_.at(case_id)];
    const fs::path dir = case_dir(case_id);
    auto lock = lock_case_folder(case_id);
    if (!lock) return Start::busy;
    FileLock& held = case_locks_.insert_or_assign(case_id, std::move(*lock)).first->second;
    if (recover(case_id)) {
      case_locks_.erase(case_id);
      return Start::recovered;
    }
    fs::remove(dir / "result.json");  // never mistake an earlier attempt's file for this one's
    // The user's case, not the resolved one: the engine rejects derived keys given as input, and
    // resolving it again yields the same case_id (checked against result.json).
    write_text_atomically((dir / "case.json").string(), item.expanded.user_case.dump(2) + "\n");
    {
      std::ofstream log(dir / "log", std::ios::app);
      log << "---- froth sweep: attempt " << attempts_[case_id] + 1 << " on " << host_ << "\n";
    }
    db::mark_running(database_, case_id, host_);
    ++attempts_[case_id];
    backend.start({case_id, dir / "case.json", dir, shape_.threads, held.holder().token});
    return Start::started;
  }

  int dispatch_all(Backend& backend, std::deque<std::string>& queue) {
    InterruptGuard guard;
    std::deque<std::string> waiting;  // case folders another sweep holds
    while (!queue.empty() || !waiting.empty() || backend.running() > 0) {
      while (!queue.empty() && backend.running() < backend.capacity() && !interrupted) {
        const std::string case_id = queue.front();
        queue.pop_front();
        try {
          if (start(backend, case_id) == Start::busy) waiting.push_back(case_id);
        } catch (const std::exception& error) {
          // The work folder cannot be written (disk full, read-only, ...): no case can run, and none
          // is to blame. Everything is re-queued for the same command run once the cause is fixed.
          if (db::case_state(database_, case_id)->status == db::CaseStatus::running) --attempts_[case_id];
          db::mark_queued(database_, case_id);
          return stop_cannot_run(backend, error.what());
        }
      }
      show_status();
      if (backend.running() == 0 && queue.empty() && !waiting.empty())
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
      for (const JobEnd& end : backend.wait(std::chrono::milliseconds(250))) {
        if (!conclude(end)) queue.push_back(end.case_id);
        case_locks_.erase(end.case_id);  // after ingesting: the next holder sees the final folder
      }
      if (work_folder_problem_) return stop_cannot_run(backend, *work_folder_problem_);
      queue.insert(queue.end(), waiting.begin(), waiting.end());
      waiting.clear();
      if (interrupted) {
        for (const std::string& case_id : backend.stop_all()) db::mark_queued(database_, case_id);
        case_locks_.clear();
        clear_status();
        err_ << "froth sweep: interrupted; running cases re-queued. Run the same command to resume.\n";
        return exit_interrupted;
      }
    }
    return 0;
  }

  // Records how a job ended; false when it is to be retried.
  bool conclude(const JobEnd& end) {
    const fs::path dir = case_dir(end.case_id);
    const std::string how = exit_description(end, options_.case_timeout_seconds);
    rejected_.erase(end.case_id);  // only this attempt's file counts
    const auto result = checked_result(end.case_id);
    const bool physics_outcome = end.exit_code && (*end.exit_code == 0 || *end.exit_code == 1) && result;
    if (physics_outcome && succeeded(*result) && *end.exit_code == 0) {
      db::ingest_result(database_, end.case_id, *result, end.wall_seconds);
      print_finished(end.case_id, "done", format_eta(*result) + " (" + format_duration(end.wall_seconds) + ")");
      return true;
    }
    if (physics_outcome && result->value("status", "") == "failed") {
      // The simulation itself failed: deterministic, so not retried.
      db::mark_failed(database_, end.case_id,
                      {result->value("reason", std::string("(no reason given)")), how, log_tail(dir / "log"),
                       *result, end.wall_seconds});
      print_finished(end.case_id, "failed", result->value("reason", std::string("(no reason given)")));
      return true;
    }
    if (end.exit_code == exit_invalid_input) {
      fail(end, how, "the worker rejected the case as invalid input");
      return true;
    }
    std::string what = end.exit_code && (*end.exit_code == 0 || *end.exit_code == 1)
                           ? how + " without a readable, valid result.json"
                           : how;
    if (const auto rejected = rejected_.find(end.case_id); rejected != rejected_.end() && !result)
      what = how + ", its result.json rejected: " + rejected->second;
    // Exit 3: the worker's environment (a write failed, not enough memory, the folder locked) - not the
    // case's fault, so retried like a crash and recorded, if it persists, with the worker's own words.
    if (end.exit_code == exit_cannot_run) what = "could not run (" + how + "): " + last_line(log_tail(dir / "log"));
    // Unless the work folder itself cannot be written (the disk is full): then every case would fail
    // the same way and spend its retries, so the sweep stops and this case is re-queued, blameless.
    if (end.exit_code == exit_cannot_run && !work_folder_problem_) {
      if (auto problem = work_folder_write_problem()) {
        work_folder_problem_ = "the worker " + what + "; and the work folder " + work_dir_.string() +
                               " cannot be written: " + *problem;
        --attempts_[end.case_id];
        db::mark_queued(database_, end.case_id);
        return false;
      }
    }
    // The retry budget is the database's: a resumed sweep does not get a fresh one.
    const db::CaseState state = *db::case_state(database_, end.case_id);
    if (state.retries < options_.retries) {
      db::mark_retry(database_, end.case_id, "attempt " + std::to_string(state.attempts) + ": " + what, how);
      print_finished(end.case_id, "retry", what);
      return false;
    }
    const std::string attempts = std::to_string(state.attempts);
    if (end.exit_code == exit_cannot_run)
      fail(end, how, "the worker " + what + " (on all " + attempts + " attempts)");
    else
      fail(end, how, "worker crashed (" + what + ") on all " + attempts + " attempts");
    return true;
  }

  // ---- The Slurm backend: submit array jobs, poll squeue, conclude tasks from their case folders.

  int run_on_slurm(std::deque<std::string>& queue) {
    const slurm::SlurmOptions& slurm_options = options_.slurm;
    slurm::require_slurm_commands();
    worker_ = fs::absolute(options_.worker.value_or(this_executable()));
    fs::create_directories(work_dir_ / "slurm");
    max_array_size_ = static_cast<std::size_t>(slurm::max_array_size());
    for (const db::SlurmTask& task : db::campaign_slurm_tasks(database_, campaign_id_))
      tracked_[slurm::task_key(task.slurm_job_id, task.slurm_array_index)] = task;
    // 0 workers: Slurm decides how many tasks run at once (froth status says "as Slurm array jobs").
    db::record_run_start(database_, campaign_id_, 0, slurm_options.cpus_per_task, ::getpid(), host_);
    out_ << "froth sweep " << campaign_.name << ": " << cases_.size() << " cases, " << queue.size()
         << " to submit to Slurm with " << slurm_options.cpus_per_task << " cpus per task";
    if (!tracked_.empty()) out_ << "; reattached to " << tracked_.size() << " tasks of " << job_list(tracked_tasks());
    out_ << "\n";
    submit_all(queue);
    if (slurm_options.detach) {
      out_ << "froth sweep " << campaign_.name << ": detached; " << tracked_.size()
           << " tasks in Slurm. `froth status` shows them; the same command collects the results.\n";
      return 0;
    }
    const int code = poll_slurm();
    if (code != 0) return code;
    return finish();
  }

  std::vector<db::SlurmTask> tracked_tasks() const {
    std::vector<db::SlurmTask> tasks;
    for (const auto& [key, task] : tracked_) tasks.push_back(task);
    return tasks;
  }

  // Until every task is concluded: squeue at a modest, backing-off rate; a task that left the queue
  // is concluded from its case folder (task-end.json, result.json) and, if it is retried, resubmitted.
  int poll_slurm() {
    InterruptGuard guard;
    const slurm::SlurmOptions& slurm_options = options_.slurm;
    double interval = slurm_options.poll_seconds;
    bool warned = false;
    while (!tracked_.empty() || !waiting_.empty()) {
      std::set<std::string> jobs;
      for (const auto& [key, task] : tracked_) jobs.insert(task.slurm_job_id);
      const auto queued = slurm::queued_tasks(jobs, campaign_.name);
      bool changed = false;
      if (!queued) {
        if (!warned) err_ << "froth sweep: warning: squeue did not answer; waiting (nothing is concluded meanwhile)\n";
        warned = true;
      } else {
        warned = false;
        std::deque<std::string> again;
        for (auto it = tracked_.begin(); it != tracked_.end();) {
          if (queued->count(it->first) != 0) {
            ++it;
            continue;
          }
          const Concluded concluded = conclude_task(it->second);
          if (concluded == Concluded::later) {
            ++it;
            continue;
          }
          changed = true;
          if (concluded == Concluded::retry) again.push_back(it->second.case_id);
          it = tracked_.erase(it);
        }
        if (work_folder_problem_) {
          // Nothing is resubmitted into a folder that cannot be written; running tasks go on.
          clear_status();
          err_ << "froth sweep: cannot run: " << *work_folder_problem_ << "\nNo case was recorded as failed; the "
               << tracked_.size() << " Slurm tasks still tracked keep running. Fix the cause and run the same command "
               << "again to collect them and resubmit the rest.\n";
          return exit_cannot_run;
        }
        again.insert(again.end(), waiting_.begin(), waiting_.end());
        waiting_.clear();
        submit_all(again);
      }
      show_status();
      interval = changed ? slurm_options.poll_seconds : std::min(interval * 1.5, slurm_options.poll_max_seconds);
      for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(interval);
           !interrupted && std::chrono::steady_clock::now() < until;)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (interrupted) {
        clear_status();
        err_ << "froth sweep: interrupted; the " << tracked_.size() << " Slurm tasks of " << job_list(tracked_tasks())
             << " keep running. Run the same command to reattach (or scancel them).\n";
        return 130;
      }
    }
    return 0;
  }

  static bool finished_result_in(const fs::path& dir) {
    try {
      return fs::exists(dir / "result.json") && succeeded(read_json_file((dir / "result.json").string()));
    } catch (const std::exception&) {
      return false;
    }
  }

  enum class Concluded { done, retry, later };

  // Under the case folder's lock (a task of another sweep may be computing there: then later).
  Concluded conclude_task(const db::SlurmTask& task) {
    auto lock = FileLock::try_acquire(case_dir(task.case_id) / case_lock_name, "froth sweep " + options_.db_path.string());
    if (std::holds_alternative<LockHolder>(lock)) return Concluded::later;
    return conclude_slurm_end(task) ? Concluded::done : Concluded::retry;
  }

  bool conclude_slurm_end(const db::SlurmTask& task) {
    const fs::path dir = case_dir(task.case_id);
    JobEnd end;
    end.case_id = task.case_id;
    const auto task_end = slurm::read_task_end(dir, task.slurm_job_id, task.slurm_array_index);
    if (task_end) {
      end.wall_seconds = std::max(0.0, task_end->ended_at - task_end->started_at);
      if (task_end->exit_code >= 0 && task_end->exit_code < 128) end.exit_code = task_end->exit_code;
      else end.signal = std::max(0, task_end->exit_code - 128);
      // Slurm's SIGTERM came as the worker finished: its result is complete (written atomically, and
      // an earlier attempt's was removed before submission), so it is not computed again.
      if (!end.exit_code && finished_result_in(dir)) end.exit_code = 0;
    }
    const fs::path output = slurm::task_output(work_dir_, campaign_.name, task.slurm_job_id, task.slurm_array_index);
    if (!end.exit_code) end.killed_by = slurm::killed_by(task.slurm_job_id, task.slurm_array_index, output);
    if (!task_end) end.killed_by += ", before the task could write " + std::string(slurm::task_end_file);
    return conclude(end);
  }

  void submit_all(std::deque<std::string>& cases) {
    while (!cases.empty()) {
      std::vector<std::string> batch;
      while (!cases.empty() && batch.size() < max_array_size_) {
        const std::string case_id = cases.front();
        cases.pop_front();
        const Start prepared = prepare_case_folder(case_id);
        if (prepared == Start::started) batch.push_back(case_id);
        if (prepared == Start::busy) waiting_.push_back(case_id);
      }
      submit_batch(batch);
    }
  }

  // Under the case folder's lock: a result already there is ingested; else the folder is made
  // ready for a task. The lock is released before submission: the task's `froth run` takes it on
  // its node (a lock file with a heartbeat, meaningful across hosts on a shared file system).
  Start prepare_case_folder(const std::string& case_id) {
    const ResolvedCase& item = cases_[index_of_.at(case_id)];
    const fs::path dir = case_dir(case_id);
    const auto lock = lock_case_folder(case_id);
    if (!lock) return Start::busy;
    if (recover(case_id)) return Start::recovered;
    fs::remove(dir / "result.json");  // never mistake an earlier attempt's files for this one's
    fs::remove(dir / slurm::task_end_file);
    write_text_atomically((dir / "case.json").string(), item.expanded.user_case.dump(2) + "\n");
    std::ofstream(dir / "log", std::ios::app) << "---- froth sweep: submitted to Slurm from " << host_ << "\n";
    return Start::started;
  }

  // The next free script name: <campaign>-<n>.sh, never overwriting one a queued job still reads.
  fs::path next_script() const {
    for (int n = 1;; ++n) {
      const fs::path script = work_dir_ / "slurm" / (campaign_.name + "-" + std::to_string(n) + ".sh");
      if (!fs::exists(script)) return script;
    }
  }

  void submit_batch(const std::vector<std::string>& case_ids) {
    if (case_ids.empty()) return;
    slurm::ArrayBatch batch{campaign_.name, next_script(), {}, {}};
    batch.manifest = fs::path(batch.script).replace_extension(".manifest");
    std::string manifest;
    for (const std::string& case_id : case_ids) {
      batch.case_dirs.push_back(case_dir(case_id));
      manifest += fs::absolute(case_dir(case_id)).string() + "\n";
    }
    write_text_atomically(batch.manifest.string(), manifest);
    write_text_atomically(batch.script.string(),
                          slurm::array_script(batch, options_.slurm, worker_, fs::absolute(work_dir_)));
    const std::string job = slurm::submit(batch.script, slurm::array_spec(case_ids.size(), options_.slurm.throttle));
    db::mark_submitted(database_, case_ids, job);
    for (std::size_t i = 0; i < case_ids.size(); ++i)
      tracked_[slurm::task_key(job, static_cast<int>(i))] = {case_ids[i], job, static_cast<int>(i)};
    clear_status();
    out_ << "[submitted] job " << job << ": " << case_ids.size() << " cases (" << batch.script.string() << ")\n";
    out_.flush();
  }

  // Writes, flushes and removes a probe of 1 MiB in the work folder: why it could not, or nothing.
  // Named by this process, as sweeps of other databases may share the folder.
  std::optional<std::string> work_folder_write_problem() const {
    const fs::path probe = work_dir_ / (".write-probe-" + std::to_string(::getpid()));
    std::optional<std::string> problem;
    {
      std::ofstream out(probe, std::ios::binary | std::ios::trunc);
      const std::string chunk(64 * 1024, '\0');
      for (int k = 0; out && k < 16; ++k) out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
      out.flush();
      if (!out) problem = std::string("writing ") + probe.filename().string() + " failed: " + std::strerror(errno);
    }
    std::error_code ignored;
    if (!fs::is_directory(probe, ignored)) fs::remove(probe, ignored);
    return problem;
  }

  // Stops every running case (re-queued) and says why; no case is recorded as failed.
  int stop_cannot_run(Backend& backend, const std::string& why) {
    for (const std::string& running_id : backend.stop_all()) db::mark_queued(database_, running_id);
    case_locks_.clear();
    clear_status();
    err_ << "froth sweep: cannot run: " << why
         << "\nNo case was recorded as failed; fix the cause and run the same command again.\n";
    return exit_cannot_run;
  }

  void fail(const JobEnd& end, const std::string& how, const std::string& error) {
    const std::string tail = log_tail(case_dir(end.case_id) / "log");
    db::mark_failed(database_, end.case_id, {error, how, tail, std::nullopt, end.wall_seconds});
    print_finished(end.case_id, "failed", error);
  }

  void print_finished(const std::string& case_id, const std::string& what, const std::string& detail) {
    clear_status();
    const ResolvedCase& item = cases_[index_of_.at(case_id)];
    ++finished_lines_;
    out_ << "[" << what << "] " << case_id << " " << key_parameters(item.expanded, campaign_) << ": " << detail
         << "\n";
    out_.flush();
  }

  void show_status() {
    if (!tty_) return;
    const auto summaries = db::campaign_summaries(database_, campaign_.name);
    if (summaries.empty()) return;
    out_ << "\r\033[2K" << status_line(summaries.front(), db::unix_now(), shape_.workers) << std::flush;
    status_shown_ = true;
  }

  void clear_status() {
    if (!status_shown_) return;
    out_ << "\r\033[2K" << std::flush;
    status_shown_ = false;
  }

  void store_curves() {
    if (!campaign_.fit_x) return;
    db::store_curves(database_, campaign_id_, build_curves(db::campaign_outcomes(database_, campaign_id_),
                                                           *campaign_.fit_x, campaign_.fit));
  }

  const SweepOptions& options_;
  const Campaign& campaign_;
  std::vector<ResolvedCase> cases_;
  std::ostream& out_;
  std::ostream& err_;
  FileLock database_lock_;  // before database_: held while the database is open
  db::Database database_;
  std::map<std::string, FileLock> case_locks_;  // the case folders this run is computing
  std::map<std::string, bool> told_waiting_;
  std::map<std::string, std::string> rejected_;  // why a case's last result.json was quarantined
  std::string host_;
  bool tty_;
  fs::path work_dir_;
  std::optional<std::string> work_folder_problem_;  // set when a worker's exit 3 was the disk's, not the case's
  std::map<std::string, std::size_t> index_of_;
  std::map<std::string, int> attempts_;  // in this run
  fs::path worker_;                       // Slurm: the froth the tasks run
  std::size_t max_array_size_ = 1001;
  std::map<std::string, db::SlurmTask> tracked_;  // by "JOB_INDEX": tasks not yet concluded
  std::deque<std::string> waiting_;               // case folders another sweep holds: submitted when free
  std::int64_t campaign_id_ = 0;
  WorkerShape shape_;
  bool status_shown_ = false;
  int finished_lines_ = 0;
};

// Whether a sweep started now would run the case (as initial_queue decides).
bool would_run(const std::optional<db::CaseState>& state, bool retry_failed) {
  if (!state) return true;
  switch (state->status) {
    case db::CaseStatus::done: return false;
    case db::CaseStatus::failed: return retry_failed;
    case db::CaseStatus::running: return !state->slurm_job_id;  // else its Slurm task decides
    case db::CaseStatus::queued: return true;
  }
  return true;
}

// The array scripts a sweep would submit now (the cases would_run: neither done nor in Slurm; failed
// ones with --retry-failed), and Slurm's `sbatch --test-only` verdict on each when Slurm answers.
void print_slurm_dry_run(const SweepOptions& options, const Campaign& campaign, const std::vector<ResolvedCase>& cases,
                         const std::optional<db::Database>& database, std::ostream& out) {
  const fs::path work_dir = work_dir_of(options);
  std::vector<fs::path> dirs;
  for (const ResolvedCase& item : cases) {
    if (!would_run(database ? db::case_state(*database, item.case_id) : std::nullopt, options.retry_failed)) continue;
    dirs.push_back(work_dir / item.case_id);
  }
  if (dirs.empty()) {
    out << "nothing to submit to Slurm\n";
    return;
  }
  bool reachable = true;
  std::size_t batch_size = 1001;
  try {
    slurm::require_slurm_commands();
    batch_size = static_cast<std::size_t>(slurm::max_array_size());
  } catch (const std::exception& error) {
    reachable = false;
    out << "(Slurm not reachable, no sbatch --test-only: " << error.what() << ")\n";
  }
  const fs::path worker = fs::absolute(options.worker.value_or(this_executable()));
  const fs::path scratch = fs::temp_directory_path() / ("froth-dry-run-" + std::to_string(::getpid()));
  for (std::size_t first = 0, n = 1; first < dirs.size(); first += batch_size, ++n) {
    slurm::ArrayBatch batch{campaign.name, work_dir / "slurm" / (campaign.name + "-" + std::to_string(n) + ".sh"), {}, {}};
    batch.manifest = fs::path(batch.script).replace_extension(".manifest");
    batch.case_dirs.assign(dirs.begin() + static_cast<std::ptrdiff_t>(first),
                           dirs.begin() + static_cast<std::ptrdiff_t>(std::min(dirs.size(), first + batch_size)));
    const std::string script = slurm::array_script(batch, options.slurm, worker, work_dir);
    const std::string array = slurm::array_spec(batch.case_dirs.size(), options.slurm.throttle);
    out << "---- " << batch.script.string() << " (sbatch --array=" << array << ", " << batch.case_dirs.size()
        << " cases)\n" << script;
    if (!reachable) continue;
    fs::create_directories(scratch);
    const fs::path trial = scratch / batch.script.filename();
    write_text_atomically(trial.string(), script);
    out << "---- sbatch --test-only: " << slurm::test_only(trial, array) << "\n";
  }
  fs::remove_all(scratch);
}

// The case's cost: measured when done, else estimated (its configuration read if the workers' cache
// has it or an earlier case to run builds it; its memory on the workers' `threads`).
CaseCostLine cost_line(const ResolvedCase& item, const std::optional<db::CaseState>& state,
                       const std::optional<db::Database>& database, bool to_run, const fs::path& cache_dir,
                       std::set<fs::path>& built_earlier, int threads) {
  CaseCostLine line{item.case_id, std::nullopt, std::nullopt, to_run};
  try {
    const Case c = case_from_resolved(item.resolved);
    line.estimate = estimate_case_cost(c, !to_run || configuration_cached(c, cache_dir, built_earlier), threads);
  } catch (const std::exception&) {
    // A resolved case this engine cannot read: shown as "?", not counted.
  }
  if (database && state && state->status == db::CaseStatus::done)
    line.measured_cpu_seconds = db::measured_cpu_seconds(*database, item.case_id);
  return line;
}

void print_dry_run(const SweepOptions& options, const Campaign& campaign, const std::vector<ResolvedCase>& cases,
                   std::ostream& out) {
  std::optional<db::Database> database;
  if (fs::exists(options.db_path)) database.emplace(options.db_path, db::OpenMode::read_only);
  const fs::path cache_dir = work_dir_of(options) / "configurations";
  std::set<fs::path> built_earlier;
  std::vector<std::optional<db::CaseState>> states;
  for (const ResolvedCase& item : cases)
    states.push_back(database ? db::case_state(*database, item.case_id) : std::nullopt);
  const auto to_run = static_cast<int>(std::count_if(
      states.begin(), states.end(), [&](const auto& state) { return would_run(state, options.retry_failed); }));
  // The workers' shape as the sweep would choose it: their threads decide each case's memory.
  std::optional<WorkerShape> local;
  if (options.backend != BackendKind::slurm)
    local = choose_worker_shape(options.workers, options.threads, available_cores(), to_run);
  const int threads = local ? local->threads : options.slurm.cpus_per_task;
  std::vector<CaseCostLine> costs;
  std::map<std::string, int> counts;
  out << "campaign " << campaign.name << ": " << cases.size() << " distinct cases\n";
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const ResolvedCase& item = cases[i];
    const auto& state = states[i];
    const std::string status = state ? db::to_string(state->status) : "new";
    ++counts[status];
    costs.push_back(
        cost_line(item, state, database, would_run(state, options.retry_failed), cache_dir, built_earlier, threads));
    const std::string memory = costs.back().estimate ? format_bytes(costs.back().estimate->memory_bytes) : "?";
    char cells[48];
    std::snprintf(cells, sizeof cells, "%9s %8s", cost_cell(costs.back()).c_str(), memory.c_str());
    out << item.case_id << "  " << status << std::string(8 - std::min<std::size_t>(7, status.size()), ' ') << cells
        << "  sweeps[" << item.expanded.sweep_index << "]  " << key_parameters(item.expanded, campaign) << "\n";
  }
  std::string summary;
  for (const auto& [status, count] : counts) summary += (summary.empty() ? "" : ", ") + std::to_string(count) + " " + status;
  out << summary << "\n";
  out << dry_run_cost_summary(costs, local);
  if (options.backend == BackendKind::slurm)
    out << slurm_cost_advice(costs, options.slurm.cpus_per_task, options.slurm.time_limit);
  if (database && database->schema_version() < db::current_schema_version())
    out << "(" << options.db_path.string() << " has schema version " << database->schema_version()
        << "; the next froth sweep on it migrates it to " << db::current_schema_version()
        << ", keeping every result. Read-only commands read it as it is.)\n";
  if (options.backend == BackendKind::slurm) print_slurm_dry_run(options, campaign, cases, database, out);
}

}  // namespace

fs::path database_lock_path(const fs::path& db_path) { return db_path.string() + ".lock"; }

namespace {

// One driver per database: a second one would compute every case again (and both would record them).
std::optional<FileLock> take_database_lock(const SweepOptions& options, std::ostream& err) {
  const fs::path lock_path = database_lock_path(options.db_path);
  if (lock_path.has_parent_path()) fs::create_directories(lock_path.parent_path());
  auto lock = FileLock::try_acquire(lock_path, "froth sweep " + options.campaign_file.string());
  if (auto* held = std::get_if<FileLock>(&lock)) return std::move(*held);
  const auto& holder = std::get<LockHolder>(lock);
  err << "froth sweep: the database " << options.db_path.string() << " is in use by another froth sweep: "
      << holder.describe() << ".\nWait for it to finish (froth status shows its progress) or stop it; a lock "
      << "left by a process that died is taken over automatically (lock file " << lock_path.string() << ").\n";
  return std::nullopt;
}

}  // namespace

int available_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
}

WorkerShape choose_worker_shape(std::optional<int> workers, std::optional<int> threads, int cores, int cases) {
  cores = std::max(1, cores);
  WorkerShape shape;
  if (workers && threads) {
    shape = {*workers, *threads};
  } else if (workers) {
    shape = {*workers, std::max(1, cores / *workers)};
  } else if (threads) {
    shape = {std::max(1, cores / *threads), *threads};
  } else {
    // Few cases: fewer workers with more threads each, so the cores are used either way.
    shape.workers = std::clamp(cases, 1, cores);
    shape.threads = std::max(1, cores / shape.workers);
  }
  return shape;
}

int run_sweep(const SweepOptions& options, const CaseResolver& resolver, std::ostream& out, std::ostream& err) {
  Campaign campaign;
  std::vector<ResolvedCase> cases;
  try {
    campaign = parse_campaign(read_json_file(options.campaign_file.string()));
    cases = expand_and_resolve(campaign, resolver);
  } catch (const CampaignError& error) {
    err << "froth sweep: invalid campaign " << options.campaign_file.string() << ":\n" << error.what() << "\n";
    return exit_invalid_input;
  } catch (const std::exception& error) {
    err << "froth sweep: cannot read campaign " << options.campaign_file.string() << ": " << error.what() << "\n";
    return exit_invalid_input;
  }
  if (options.retries < 0 || (options.workers && *options.workers < 1) || (options.threads && *options.threads < 1)) {
    err << "froth sweep: --workers and --threads must be >= 1, --retries >= 0\n";
    return exit_invalid_input;
  }
  if (options.dry_run) {
    try {
      print_dry_run(options, campaign, cases, out);
      return exit_ok;
    } catch (const std::exception& error) {
      err << "froth sweep: " << error.what() << "\n";
      return exit_cannot_run;
    }
  }
  try {
    std::optional<FileLock> lock = take_database_lock(options, err);
    if (!lock) return exit_cannot_run;
    return SweepRun(options, campaign, std::move(cases), std::move(*lock), out, err).run();
  } catch (const std::exception& error) {
    // Nothing about the cases: the database or the work folder cannot be used.
    err << "froth sweep: cannot run: " << error.what() << "\n";
    return exit_cannot_run;
  }
}

}  // namespace froth::sweep
