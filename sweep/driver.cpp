#include "sweep/driver.hpp"

#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "db/store.hpp"
#include "engine/case/json_file.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/io/file_lock.hpp"
#include "sweep/backend.hpp"
#include "sweep/campaign.hpp"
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

class SweepRun {
 public:
  SweepRun(const SweepOptions& options, const Campaign& campaign, std::vector<ResolvedCase> cases,
           FileLock database_lock, std::ostream& out, std::ostream& err)
      : options_(options), campaign_(campaign), cases_(std::move(cases)), out_(out), err_(err),
        database_lock_(std::move(database_lock)), database_(options.db_path, db::OpenMode::read_write),
        host_(host_name()),
        tty_(&out == &std::cout && ::isatty(STDOUT_FILENO)) {
    work_dir_ = options.work_dir.value_or(fs::absolute(options.db_path).parent_path() / "froth-work");
    for (std::size_t i = 0; i < cases_.size(); ++i) index_of_[cases_[i].case_id] = i;
  }

  int run() {
    campaign_id_ = db::record_campaign(database_, record(), memberships());
    std::deque<std::string> queue = initial_queue();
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
    db::record_run_end(database_, campaign_id_);
    store_curves();
    const db::CampaignSummary summary = db::campaign_summaries(database_, campaign_.name).front();
    clear_status();
    out_ << "froth sweep " << campaign_.name << ": " << status_line(summary, db::unix_now(), shape_.workers) << "\n";
    return summary.failed > 0 ? exit_cases_failed : exit_ok;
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

  // Cases not done: interrupted ones re-queued; results left by a worker the driver did not ingest
  // (killed in between) are ingested when the case is started, instead of recomputed.
  std::deque<std::string> initial_queue() {
    std::deque<std::string> queue;
    for (const db::CaseState& state : db::campaign_case_states(database_, campaign_id_)) {
      if (state.status == db::CaseStatus::done) continue;
      if (state.status == db::CaseStatus::failed && !options_.retry_failed) continue;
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

  // Takes the case folder's lock (refused while another sweep computes the same case there), then
  // ingests a result already there or starts a worker, which runs under the driver's lock.
  Start start(Backend& backend, const std::string& case_id) {
    const ResolvedCase& item = cases_[index_of_.at(case_id)];
    const fs::path dir = case_dir(case_id);
    fs::create_directories(dir);
    auto lock = FileLock::try_acquire(dir / case_lock_name, "froth sweep " + options_.db_path.string());
    if (const auto* holder = std::get_if<LockHolder>(&lock)) {
      if (!told_waiting_[case_id])
        print_finished(case_id, "waiting", "case folder in use by " + holder->describe() + "; continuing when free");
      told_waiting_[case_id] = true;
      return Start::busy;
    }
    FileLock& held = case_locks_.insert_or_assign(case_id, std::get<FileLock>(std::move(lock))).first->second;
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
          for (const std::string& running_id : backend.stop_all()) db::mark_queued(database_, running_id);
          case_locks_.clear();
          clear_status();
          err_ << "froth sweep: cannot run: " << error.what()
               << "\nNo case was recorded as failed; fix the cause and run the same command again.\n";
          return exit_cannot_run;
        }
      }
      show_status();
      if (backend.running() == 0 && queue.empty() && !waiting.empty())
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
      for (const JobEnd& end : backend.wait(std::chrono::milliseconds(250))) {
        if (!conclude(end)) queue.push_back(end.case_id);
        case_locks_.erase(end.case_id);  // after ingesting: the next holder sees the final folder
      }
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
    if (attempts_[end.case_id] <= options_.retries) {
      db::mark_queued(database_, end.case_id, "attempt " + std::to_string(attempts_[end.case_id]) + ": " + what, how);
      print_finished(end.case_id, "retry", what);
      return false;
    }
    const std::string attempts = std::to_string(attempts_[end.case_id]);
    if (end.exit_code == exit_cannot_run)
      fail(end, how, "the worker " + what + " (on all " + attempts + " attempts)");
    else
      fail(end, how, "worker crashed (" + what + ") on all " + attempts + " attempts");
    return true;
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
  std::map<std::string, std::size_t> index_of_;
  std::map<std::string, int> attempts_;  // in this run
  std::int64_t campaign_id_ = 0;
  WorkerShape shape_;
  bool status_shown_ = false;
  int finished_lines_ = 0;
};

void print_dry_run(const SweepOptions& options, const Campaign& campaign, const std::vector<ResolvedCase>& cases,
                   std::ostream& out) {
  std::optional<db::Database> database;
  if (fs::exists(options.db_path)) database.emplace(options.db_path, db::OpenMode::read_only);
  std::map<std::string, int> counts;
  out << "campaign " << campaign.name << ": " << cases.size() << " distinct cases\n";
  for (const ResolvedCase& item : cases) {
    std::string status = "new";
    if (database)
      if (const auto state = db::case_state(*database, item.case_id)) status = db::to_string(state->status);
    ++counts[status];
    out << item.case_id << "  " << status << std::string(8 - std::min<std::size_t>(7, status.size()), ' ')
        << "sweeps[" << item.expanded.sweep_index << "]  " << key_parameters(item.expanded, campaign) << "\n";
  }
  std::string summary;
  for (const auto& [status, count] : counts) summary += (summary.empty() ? "" : ", ") + std::to_string(count) + " " + status;
  out << summary << "\n";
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
