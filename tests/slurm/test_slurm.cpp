// `froth sweep --backend slurm` against a real Slurm: scripts/slurm-local.sh starts munged, slurmctld
// and slurmd (2 CPUs) in a private folder of the build tree for this test program, and stops them at
// the end. If the cluster cannot start, every test fails with the script's reason (no silent skip).
// Cases are tiny real `froth run`s (N = 100, strain <= 1); where a task must live long enough to be
// cancelled or time-limited, a wrapper worker sleeps before handing over to froth.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <thread>

#include "db/store.hpp"
#include "tests/common/run_froth.hpp"
#include "tests/common/scratch_dir.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using froth::testing::run_command;
using froth::testing::run_froth;
using froth::testing::spawn_froth;
using Output = froth::testing::CommandOutput;

namespace {

const fs::path cluster_dir = FROTH_SLURM_TEST_DIR;
const std::string cluster_script = std::string(FROTH_SOURCE_DIR) + "/scripts/slurm-local.sh";

std::string cluster_command(const std::string& action) {
  // Its own ports, from the folder: two build trees testing at once do not meet.
  const int port = 20000 + static_cast<int>(std::hash<std::string>{}(cluster_dir.string()) % 10000) * 2;
  // Arrays of at most 4 tasks: the 6-case campaign below is split into two jobs, as a big campaign
  // is on a cluster.
  return "FROTH_SLURM_PORT=" + std::to_string(port) + " FROTH_SLURM_MAX_ARRAY_SIZE=4 " + cluster_script + " " +
         action + " " + cluster_dir.string();
}

class SlurmCluster : public ::testing::Environment {
 public:
  void SetUp() override {
    // A cluster an interrupted run left behind (its jobs would hold the CPUs) is stopped first.
    const Output stale = run_command(cluster_command("down"));
    ASSERT_EQ(stale.code, 0) << stale.text;
    const Output up = run_command(cluster_command("up"));
    ASSERT_EQ(up.code, 0) << "the local Slurm cluster did not start (" << cluster_command("up") << "):\n" << up.text;
    ::setenv("SLURM_CONF", (cluster_dir / "etc" / "slurm.conf").c_str(), 1);
  }
  void TearDown() override {
    const Output down = run_command(cluster_command("down"));
    EXPECT_EQ(down.code, 0) << down.text;
  }
};

const auto* const cluster = ::testing::AddGlobalTestEnvironment(new SlurmCluster);

struct Scratch : froth::testing::ScratchDir {
  explicit Scratch(const std::string& name) : ScratchDir("froth_test_slurm_", name) {}
  // The test's jobs are cancelled before the base removes their folders.
  ~Scratch() { run_command("scancel --name=froth-" + name_ + " 2>/dev/null"); }
  // The campaign name, unique per test program: its jobs are told apart by name.
  std::string campaign_name(const std::string& base) {
    name_ = base + "-" + std::to_string(::getpid());
    return name_;
  }
  std::string name_ = "none";
};

std::string campaign(const std::string& name, const std::string& phis, double strain, bool with_failing_case = false) {
  std::string sweeps = R"([{"particles.phi": [)" + phis + "]}";
  // 20 bubbles make a box too small for the interaction reach: the case fails, deterministically.
  if (with_failing_case) sweeps += R"(, {"particles.count": [20], "particles.phi": [0.1]})";
  return R"({"name": ")" + name + R"(", "base": {"scene": "shear", "particles": {"kind": "bubble", "count": 100},
  "run": {"strain": )" + std::to_string(strain) + R"(}}, "sweeps": )" + sweeps + "]}";
}

// A worker that sleeps (the first attempt only, or always) before running the real froth.
std::string sleeping_worker(double seconds, bool first_attempt_only) {
  return std::string("#!/bin/bash\nout=$4\n") +
         (first_attempt_only ? "if [ ! -f \"$out/slept\" ]; then touch \"$out/slept\"; sleep " + std::to_string(seconds) + "; fi\n"
                             : "touch \"$out/slept\"; sleep " + std::to_string(seconds) + "\n") +
         "exec " + FROTH_BINARY + " \"$@\"\n";
}

// The exit code of a spawned froth, or -1 if it is still running after `limit`.
int wait_for_exit(pid_t pid, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(100ms);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  return -1;
}

bool wait_until(const std::function<bool()>& condition, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

long count(const fs::path& db, const std::string& sql) {
  const froth::db::Database database(db, froth::db::OpenMode::read_only);
  auto statement = database.prepare(sql);
  statement.step();
  return static_cast<long>(statement.integer(0));
}

std::string text(const fs::path& db, const std::string& sql) {
  try {
    const froth::db::Database database(db, froth::db::OpenMode::read_only);
    auto statement = database.prepare(sql);
    return statement.step() ? statement.optional_text(0).value_or("") : "";
  } catch (const froth::db::DbError&) {
    return "";  // the driver may still be creating it
  }
}

struct CaseRow {
  std::string status;
  std::optional<double> eta_r;
  long attempts = 0;
};

std::map<std::string, CaseRow> case_rows(const fs::path& db) {
  const froth::db::Database database(db, froth::db::OpenMode::read_only);
  auto select = database.prepare(
      "SELECT c.case_id, c.status, r.eta_r, c.attempts FROM cases c LEFT JOIN results r USING (case_id)");
  std::map<std::string, CaseRow> rows;
  while (select.step())
    rows[select.text(0)] = {select.text(1), select.optional_real(2), static_cast<long>(select.integer(3))};
  return rows;
}

long occurrences(const std::string& haystack, const std::string& needle) {
  long n = 0;
  for (std::size_t at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + 1)) ++n;
  return n;
}

std::string slurm_arguments(const Scratch& scratch, const fs::path& campaign_file, const std::string& db = "slurm.db") {
  return campaign_file.string() + " --db " + (scratch.dir / db).string() + " --work-dir " +
         (scratch.dir / "work").string() + " --backend slurm --cpus-per-task 1 --poll-seconds 0.5";
}

}  // namespace

TEST(Slurm, CampaignGivesTheLocalBackendsDatabaseAndAFailingCaseIsNotRetried) {
  Scratch scratch("equal");
  const auto file = scratch.write("c.json", campaign(scratch.campaign_name("equal"), "0.2, 0.3, 0.4", 0.5, true));
  const Output local = run_froth("sweep " + file.string() + " --db " + (scratch.dir / "local.db").string() +
                                 " --work-dir " + (scratch.dir / "local-work").string() + " --workers 2 --threads 1");
  ASSERT_EQ(local.code, 1) << local.text;  // the failing case
  const Output slurm = run_froth("sweep " + slurm_arguments(scratch, file) + " --retries 2");
  ASSERT_EQ(slurm.code, 1) << slurm.text;

  const auto expected = case_rows(scratch.dir / "local.db");
  const auto got = case_rows(scratch.dir / "slurm.db");
  ASSERT_EQ(expected.size(), 4u);
  ASSERT_EQ(got.size(), expected.size()) << slurm.text;
  for (const auto& [case_id, row] : expected) {
    ASSERT_EQ(got.count(case_id), 1u) << case_id << " missing from the Slurm database";
    EXPECT_EQ(got.at(case_id).status, row.status) << case_id;
    EXPECT_EQ(got.at(case_id).eta_r.has_value(), row.eta_r.has_value()) << case_id;
    if (row.eta_r) {
      EXPECT_EQ(*got.at(case_id).eta_r, *row.eta_r) << case_id << ": not bit for bit";
    }
    EXPECT_EQ(got.at(case_id).attempts, 1) << case_id << " ran more than once";
  }
  const fs::path db = scratch.dir / "slurm.db";
  EXPECT_EQ(count(db, "SELECT count(*) FROM cases WHERE status = 'failed' AND retries = 0 AND error LIKE '%box edge%'"), 1)
      << slurm.text;
  // One array job; each case its own task.
  EXPECT_EQ(count(db, "SELECT count(DISTINCT slurm_job_id) FROM cases"), 1);
  EXPECT_EQ(count(db, "SELECT count(DISTINCT slurm_array_index) FROM cases"), 4);
  EXPECT_EQ(occurrences(slurm.text, "[submitted]"), 1) << slurm.text;
}

TEST(Slurm, ScancelledTaskIsRetriedAndTheRetryIsCounted) {
  Scratch scratch("scancel");
  const auto worker = scratch.write("worker.sh", sleeping_worker(60, true), true);
  const auto file = scratch.write("c.json", campaign(scratch.campaign_name("scancel"), "0.3", 0.5));
  const fs::path db = scratch.dir / "slurm.db";
  std::vector<std::string> arguments = {"sweep", file.string(), "--db", db.string(), "--work-dir",
                                        (scratch.dir / "work").string(), "--backend", "slurm", "--poll-seconds", "0.5",
                                        "--retries", "1", "--worker", worker.string()};
  const pid_t driver = spawn_froth(arguments, scratch.dir / "driver.log");
  std::string task;
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string job = text(db, "SELECT slurm_job_id FROM cases WHERE slurm_job_id IS NOT NULL");
        bool slept = false;
        if (fs::exists(scratch.dir / "work"))
          for (const auto& entry : fs::directory_iterator(scratch.dir / "work"))
            slept = slept || fs::exists(entry.path() / "slept");
        task = job + "_0";
        return !job.empty() && slept;
      },
      30s))
      << read_text(scratch.dir / "driver.log");
  const Output cancel = run_command("scancel " + task);
  ASSERT_EQ(cancel.code, 0) << cancel.text;
  EXPECT_EQ(wait_for_exit(driver, 60s), 0) << read_text(scratch.dir / "driver.log");
  const std::string log = read_text(scratch.dir / "driver.log");
  EXPECT_NE(log.find("[retry]"), std::string::npos) << log;
  EXPECT_NE(log.find("cancelled (Slurm CANCELLED"), std::string::npos) << log;
  EXPECT_EQ(count(db, "SELECT count(*) FROM cases WHERE status = 'done' AND attempts = 2 AND retries = 1"), 1) << log;
  EXPECT_EQ(count(db, "SELECT count(*) FROM results WHERE eta_r IS NOT NULL"), 1);
}

TEST(Slurm, TimeLimitKillIsDetectedAsSuch) {
  Scratch scratch("timelimit");
  const auto worker = scratch.write("worker.sh", sleeping_worker(300, false), true);
  const auto file = scratch.write("c.json", campaign(scratch.campaign_name("timelimit"), "0.3", 0.5));
  const fs::path db = scratch.dir / "slurm.db";
  const pid_t driver = spawn_froth({"sweep", file.string(), "--db", db.string(), "--work-dir",
                                    (scratch.dir / "work").string(), "--backend", "slurm", "--poll-seconds", "0.5",
                                    "--retries", "0", "--time-limit", "1", "--worker", worker.string()},
                                   scratch.dir / "driver.log");
  std::string job;
  ASSERT_TRUE(wait_until(
      [&] {
        job = text(db, "SELECT slurm_job_id FROM cases WHERE slurm_job_id IS NOT NULL");
        return !job.empty() && run_command("squeue -h -r -j " + job + " -o %T").text.find("RUNNING") != std::string::npos;
      },
      30s))
      << read_text(scratch.dir / "driver.log");
  // Slurm counts time limits in minutes; moving the task's end to now lets Slurm's own enforcement
  // (its periodic check) kill it within seconds instead of a minute.
  const Output shorten = run_command("scontrol update JobId=" + job + "_0 EndTime=now");
  ASSERT_EQ(shorten.code, 0) << shorten.text;
  EXPECT_EQ(wait_for_exit(driver, 90s), 1) << read_text(scratch.dir / "driver.log");
  const std::string log = read_text(scratch.dir / "driver.log");
  EXPECT_EQ(count(db, "SELECT count(*) FROM cases WHERE status = 'failed' AND exit_status = 'time limit (Slurm TIMEOUT)'"), 1)
      << log;
  EXPECT_NE(log.find("time limit (Slurm TIMEOUT)"), std::string::npos) << log;
}

TEST(Slurm, KilledDriverRerunReattachesAndNothingRunsTwiceOrIsLost) {
  Scratch scratch("reattach");
  const auto file = scratch.write("c.json", campaign(scratch.campaign_name("reattach"), "0.1, 0.15, 0.2, 0.25, 0.3, 0.35", 1.0));
  const fs::path db = scratch.dir / "slurm.db";
  // One task at a time: some are still pending while one runs.
  const pid_t driver = spawn_froth({"sweep", file.string(), "--db", db.string(), "--work-dir",
                                    (scratch.dir / "work").string(), "--backend", "slurm", "--poll-seconds", "0.5",
                                    "--throttle", "1"},
                                   scratch.dir / "first.log");
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string job = text(db, "SELECT slurm_job_id FROM cases WHERE slurm_job_id IS NOT NULL");
        if (job.empty()) return false;
        const std::string states = run_command("squeue -h -r -j " + job + " -o %T").text;
        return states.find("RUNNING") != std::string::npos && states.find("PENDING") != std::string::npos;
      },
      30s))
      << read_text(scratch.dir / "first.log");
  ::kill(driver, SIGKILL);
  ::waitpid(driver, nullptr, 0);
  ASSERT_LT(count(db, "SELECT count(*) FROM cases WHERE status = 'done'"), 6) << "finished before the kill";

  const Output again = run_froth("sweep " + slurm_arguments(scratch, file));
  EXPECT_EQ(again.code, 0) << again.text;
  EXPECT_NE(again.text.find("reattached to"), std::string::npos) << again.text;
  EXPECT_EQ(occurrences(again.text, "[submitted]"), 0) << "a case was submitted twice:\n" << again.text;
  EXPECT_EQ(count(db, "SELECT count(*) FROM cases WHERE status = 'done' AND attempts = 1"), 6) << again.text;
  EXPECT_EQ(count(db, "SELECT count(*) FROM results"), 6);
  // MaxArraySize 4: a job of 4 tasks and one of 2.
  EXPECT_EQ(count(db, "SELECT count(DISTINCT slurm_job_id) FROM cases"), 2);
  EXPECT_EQ(count(db, "SELECT max(slurm_array_index) FROM cases"), 3);
  for (const auto& entry : fs::directory_iterator(scratch.dir / "work")) {
    if (!fs::exists(entry.path() / "case.json")) continue;
    EXPECT_EQ(occurrences(read_text(entry.path() / "log"), "---- froth slurm task"), 1) << entry.path();
  }
}

TEST(Slurm, DetachReturnsStatusShowsTheJobsAndTheSameCommandCollects) {
  Scratch scratch("detach");
  const auto file = scratch.write("c.json", campaign(scratch.campaign_name("detach"), "0.2, 0.3", 0.5));
  const Output detached = run_froth("sweep " + slurm_arguments(scratch, file) + " --detach");
  ASSERT_EQ(detached.code, 0) << detached.text;
  EXPECT_NE(detached.text.find("detached"), std::string::npos) << detached.text;
  const fs::path db = scratch.dir / "slurm.db";
  const std::string job = text(db, "SELECT slurm_job_id FROM cases WHERE slurm_job_id IS NOT NULL");
  const Output status = run_froth("status --db " + db.string());
  EXPECT_EQ(status.code, 0) << status.text;
  EXPECT_NE(status.text.find("Slurm: "), std::string::npos) << status.text;
  EXPECT_NE(status.text.find("in job " + job), std::string::npos) << status.text;

  const Output collected = run_froth("sweep " + slurm_arguments(scratch, file));
  EXPECT_EQ(collected.code, 0) << collected.text;
  EXPECT_EQ(occurrences(collected.text, "[submitted]"), 0) << collected.text;
  EXPECT_EQ(count(db, "SELECT count(*) FROM cases WHERE status = 'done' AND attempts = 1"), 2) << collected.text;
}

TEST(Slurm, DryRunPrintsTheScriptAndSlurmsVerdict) {
  Scratch scratch("dry");
  const auto file = scratch.write("c.json", campaign(scratch.campaign_name("dry"), "0.2, 0.3", 0.5));
  const Output dry = run_froth("sweep " + slurm_arguments(scratch, file) + " --dry-run --throttle 1 --sbatch-line=--comment=froth");
  EXPECT_EQ(dry.code, 0) << dry.text;
  EXPECT_NE(dry.text.find("#SBATCH --array=0-1%1"), std::string::npos) << dry.text;
  EXPECT_NE(dry.text.find("#SBATCH --comment=froth"), std::string::npos) << dry.text;
  EXPECT_NE(dry.text.find("sbatch --test-only: sbatch: Job"), std::string::npos) << dry.text;
  EXPECT_FALSE(fs::exists(scratch.dir / "slurm.db")) << "a dry run wrote the database";
  EXPECT_EQ(run_command("squeue -h --name=froth-" + scratch.name_).text, "") << "a dry run submitted";
}

TEST(Slurm, SecondDriverOnTheDatabaseIsRefused) {
  Scratch scratch("two");
  const auto worker = scratch.write("worker.sh", sleeping_worker(30, false), true);
  const auto file = scratch.write("c.json", campaign(scratch.campaign_name("two"), "0.3", 0.5));
  const fs::path db = scratch.dir / "slurm.db";
  const pid_t first = spawn_froth({"sweep", file.string(), "--db", db.string(), "--work-dir",
                                   (scratch.dir / "work").string(), "--backend", "slurm", "--poll-seconds", "0.5",
                                   "--worker", worker.string()},
                                  scratch.dir / "first.log");
  ASSERT_TRUE(wait_until([&] { return !text(db, "SELECT slurm_job_id FROM cases WHERE slurm_job_id IS NOT NULL").empty(); },
                         30s))
      << read_text(scratch.dir / "first.log");
  const Output second = run_froth("sweep " + slurm_arguments(scratch, file) + " --worker " + worker.string());
  EXPECT_EQ(second.code, 3) << second.text;
  EXPECT_NE(second.text.find("in use by another froth sweep"), std::string::npos) << second.text;
  ::kill(first, SIGKILL);
  ::waitpid(first, nullptr, 0);
}
