// The driver end to end through the froth binary, with fake workers (shell scripts) in place of
// `froth run`: retries, physics failures, resume after SIGKILL, status while running, read-only query.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "db/store.hpp"
#include "tests/common/run_froth.hpp"
#include "tests/common/scratch_dir.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

struct Scratch : froth::testing::ScratchDir {
  explicit Scratch(const std::string& name) : ScratchDir("froth_test_sweep_", name) {}
  fs::path db() const { return dir / "t.db"; }
};

// The fake worker: reads phi from case.json, writes result.json (atomically) with eta_r = 1 + 2.5 phi.
// BEHAVIOUR picks what goes wrong: crash_once (signal on the first attempt, marker file), physics
// failure at phi 0.2, persistent crash at phi 0.3.
std::string fake_worker(const std::string& behaviour, double sleep_seconds = 0.0) {
  return R"(#!/bin/bash
case_file=$2; out=$4
phi=$(grep -o '"phi": *[0-9.e-]*' "$case_file" | head -1 | sed 's/.*: *//')
sleep )" + std::to_string(sleep_seconds) + R"(
behaviour=)" + behaviour + R"(
if [ "$behaviour" = crash_once ] && [ ! -f "$out/crashed_once" ]; then touch "$out/crashed_once"; kill -9 $$; fi
if [ "$behaviour" = mixed ] && [ "$phi" = 0.2 ]; then
  echo '{"status": "failed", "reason": "overlap below max_overlap_distance"}' > "$out/result.json"; exit 1; fi
if [ "$behaviour" = mixed ] && [ "$phi" = 0.3 ]; then echo "boom: segfault imitation" >&2; exit 139; fi
# disk_full at phi 0.2: the work folder becomes unwritable for the sweep (its probe's name taken by a
# folder, the worker's parent being the sweep) and the worker exits 3 as froth run does on ENOSPC.
if [ "$behaviour" = disk_full ] && [ "$phi" = 0.2 ] && [ ! -f "$out/../disk_cleared" ]; then
  mkdir -p "$out/../.write-probe-$PPID"; echo "cannot write trajectory.h5: No space left on device" >&2; exit 3; fi
eta=$(awk "BEGIN{print 1 + 2.5*$phi}")
echo "{\"status\": \"ok\", \"eta_r\": $eta, \"eta_r_stderr\": 0.01, \"series\": [[0.5, $eta], [1.0, $eta], [1.5, $eta]]}" > "$out/result.json.tmp"
mv "$out/result.json.tmp" "$out/result.json"
)";
}

std::string campaign(const std::string& name, const std::string& phis) {
  return R"({"name": ")" + name + R"(", "base": {"scene": "shear", "particles": {"kind": "bubble", "count": 20},
  "run": {"strain": 1}}, "sweeps": [{"particles.phi": [)" + phis + R"(]}], "fit": {"x": "particles.phi"}})";
}

using Output = froth::testing::CommandOutput;
using froth::testing::run_froth;
using froth::testing::spawn_froth;

long count(const fs::path& db, const std::string& sql) {
  const froth::db::Database database(db, froth::db::OpenMode::read_only);
  auto statement = database.prepare(sql);
  statement.step();
  return static_cast<long>(statement.integer(0));
}

// While the driver may still be creating the database.
long count_when_ready(const fs::path& db, const std::string& sql) {
  try {
    return fs::exists(db) ? count(db, sql) : 0;
  } catch (const froth::db::DbError&) {
    return 0;
  }
}

std::string sweep_arguments(const Scratch& scratch, const fs::path& campaign_file, const fs::path& worker) {
  return campaign_file.string() + " --db " + scratch.db().string() + " --worker " + worker.string();
}

}  // namespace

TEST(Driver, CrashedWorkerIsRetriedAndSucceeds) {
  const Scratch scratch("retry");
  const auto worker = scratch.write("worker.sh", fake_worker("crash_once"), true);
  const auto file = scratch.write("c.json", campaign("retry", "0.1, 0.2"));
  const Output run = run_froth("sweep " + sweep_arguments(scratch, file, worker) + " --workers 2 --threads 1");
  EXPECT_EQ(run.code, 0) << run.text;
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM cases WHERE status = 'done' AND attempts = 2"), 2);
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM results"), 2);
  EXPECT_NE(run.text.find("[retry]"), std::string::npos) << run.text;
}

TEST(Driver, PhysicsFailureIsNotRetriedCrashesAreThenFailedAndTheCampaignGoesOn) {
  const Scratch scratch("mixed");
  const auto worker = scratch.write("worker.sh", fake_worker("mixed"), true);
  const auto file = scratch.write("c.json", campaign("mixed", "0.1, 0.2, 0.3, 0.4"));
  const Output run = run_froth("sweep " + sweep_arguments(scratch, file, worker) + " --retries 1 --workers 2");
  EXPECT_EQ(run.code, 1) << run.text;  // some failed
  const auto db = scratch.db();
  EXPECT_EQ(count(db, "SELECT count(*) FROM cases WHERE status = 'done'"), 2);
  EXPECT_EQ(count(db, "SELECT count(*) FROM cases WHERE status = 'failed' AND attempts = 1 AND "
                      "error = 'overlap below max_overlap_distance' AND exit_status = 'exit 1'"), 1);
  EXPECT_EQ(count(db, "SELECT count(*) FROM cases WHERE status = 'failed' AND attempts = 2 AND "
                      "exit_status = 'exit 139' AND log_tail LIKE '%boom: segfault imitation%'"), 1);
  const Output table = run_froth("table mixed --format csv --db " + db.string());
  EXPECT_EQ(table.code, 0) << table.text;
  EXPECT_NE(table.text.find("0.2,failed"), std::string::npos) << table.text;
  EXPECT_NE(table.text.find("0.3,failed"), std::string::npos) << table.text;
  EXPECT_NE(table.text.find("0.1,1.2500 ± 0.01"), std::string::npos) << table.text;
  EXPECT_NE(table.text.find("\nc1,"), std::string::npos) << table.text;
}

// A worker's exit 3 whose cause is the disk stops the sweep at once: the case is re-queued without
// spending a retry and nobody is recorded as failed; the same command finishes once the disk is free.
TEST(Driver, FullDiskStopsTheSweepWithoutSpendingRetries) {
  Scratch scratch("disk_full");
  const auto worker = scratch.write("worker.sh", fake_worker("disk_full"), true);
  const auto file = scratch.write("c.json", campaign("full", "0.1, 0.2, 0.3, 0.4"));
  const Output run = run_froth("sweep " + sweep_arguments(scratch, file, worker) + " --workers 1 --retries 2");
  EXPECT_EQ(run.code, 3) << run.text;
  EXPECT_NE(run.text.find("cannot be written"), std::string::npos) << run.text;
  EXPECT_NE(run.text.find("No space left on device"), std::string::npos) << run.text;
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM cases WHERE status = 'failed'"), 0);
  EXPECT_EQ(count(scratch.db(), "SELECT coalesce(sum(retries), 0) FROM cases"), 0);
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM cases WHERE status = 'done'"), 1) << "phi 0.1 ran first";
  // The user frees the disk (the probe's path again writable) and runs the same command.
  const fs::path work = scratch.dir / "froth-work";
  for (const auto& entry : fs::directory_iterator(work))
    if (entry.path().filename().string().rfind(".write-probe-", 0) == 0) fs::remove_all(entry.path());
  std::ofstream(work / "disk_cleared").put('\n');
  const Output again = run_froth("sweep " + sweep_arguments(scratch, file, worker) + " --workers 1 --retries 2");
  EXPECT_EQ(again.code, 0) << again.text;
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM cases WHERE status = 'done'"), 4);
}

// A worker's exit 3 while the work folder can be written (a lock, memory) is retried as before.
TEST(Driver, ExitThreeWithAWritableFolderIsRetried) {
  Scratch scratch("exit3_retried");
  const auto worker = scratch.write("worker.sh", R"(#!/bin/bash
out=$4
if [ ! -f "$out/once" ]; then touch "$out/once"; echo "not enough memory" >&2; exit 3; fi
echo '{"status": "ok", "eta_r": 1.5, "eta_r_stderr": 0.01, "series": [[0.5, 1.5], [1.0, 1.5]]}' > "$out/result.json.tmp"
mv "$out/result.json.tmp" "$out/result.json"
)", true);
  const auto file = scratch.write("c.json", campaign("exit3", "0.1"));
  const Output run = run_froth("sweep " + sweep_arguments(scratch, file, worker) + " --workers 1");
  EXPECT_EQ(run.code, 0) << run.text;
  EXPECT_NE(run.text.find("[retry]"), std::string::npos) << run.text;
  EXPECT_EQ(count(scratch.db(), "SELECT sum(retries) FROM cases"), 1);
}

TEST(Driver, ResumeAfterSigkillLosesAndDuplicatesNothing) {
  const Scratch scratch("resume");
  const auto worker = scratch.write("worker.sh", fake_worker("ok", 0.3), true);
  const auto file = scratch.write("c.json", campaign("resume", "0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4"));
  const pid_t driver = spawn_froth({"sweep", file.string(), "--db", scratch.db().string(), "--worker", worker.string(),
                                    "--workers", "2", "--threads", "1"},
                                   scratch.dir / "first.log");
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
    if (count_when_ready(scratch.db(), "SELECT count(*) FROM results") >= 2) break;
  }
  ::kill(driver, SIGKILL);
  ::waitpid(driver, nullptr, 0);
  const long done_before = count(scratch.db(), "SELECT count(*) FROM results");
  ASSERT_GE(done_before, 2);
  ASSERT_LT(done_before, 8) << "the driver finished before it was killed: slow the fake worker";
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM cases WHERE status = 'done'"), done_before);

  const Output again = run_froth("sweep " + sweep_arguments(scratch, file, worker) + " --workers 2");
  EXPECT_EQ(again.code, 0) << again.text;
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM results"), 8);
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM series"), 8 * 3);
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM campaign_cases"), 8);
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM cases WHERE status = 'done'"), 8);
  // Finished cases were not run again: only the (at most 2) interrupted ones ran twice.
  EXPECT_LE(count(scratch.db(), "SELECT count(*) FROM cases WHERE attempts > 1"), 2);
  EXPECT_LE(count(scratch.db(), "SELECT sum(attempts) FROM cases"), 8 + 2);
  const Output dry = run_froth("sweep " + sweep_arguments(scratch, file, worker) + " --dry-run");
  EXPECT_EQ(dry.code, 0);
  EXPECT_NE(dry.text.find("8 done"), std::string::npos) << dry.text;
}

TEST(Driver, StatusShowsACampaignRunByAnotherProcess) {
  const Scratch scratch("status");
  const auto worker = scratch.write("worker.sh", fake_worker("ok", 0.4), true);
  const auto file = scratch.write("c.json", campaign("watched", "0.1, 0.2, 0.3, 0.4"));
  const pid_t driver = spawn_froth({"sweep", file.string(), "--db", scratch.db().string(), "--worker", worker.string(),
                                    "--workers", "1", "--threads", "1"},
                                   scratch.dir / "sweep.log");
  bool saw_running = false, saw_in_progress = false;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!saw_running && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
    if (!fs::exists(scratch.db())) continue;
    const Output status = run_froth("status watched --db " + scratch.db().string());
    saw_running = status.code == 0 && status.text.find("1 running") != std::string::npos;
    saw_in_progress = saw_in_progress || status.text.find("last run: in progress") != std::string::npos;
  }
  int exit_status = 0;
  ::waitpid(driver, &exit_status, 0);
  EXPECT_TRUE(saw_running);
  EXPECT_TRUE(saw_in_progress);
  EXPECT_TRUE(WIFEXITED(exit_status) && WEXITSTATUS(exit_status) == 0);
  const Output final_status = run_froth("status --db " + scratch.db().string());
  EXPECT_NE(final_status.text.find("4 done, 0 failed, 0 running, 0 queued of 4"), std::string::npos) << final_status.text;
}

TEST(Driver, InvalidCampaignExitsTwoAndLeavesNoDatabase) {
  const Scratch scratch("invalid");
  const auto worker = scratch.write("worker.sh", fake_worker("ok"), true);
  const auto file = scratch.write("c.json", R"({"name": "bad", "base": {"scene": "shear",
    "particles": {"kind": "bubble", "count": 20, "phi": 0.1}, "run": {"strain": 1}},
    "sweeps": [{"model.lj": [{"epsilon": 0.01, "sigma": 0.9}, {"epsilon": -1, "sigma": 0.9}]}]})");
  const Output run = run_froth("sweep " + sweep_arguments(scratch, file, worker));
  EXPECT_EQ(run.code, 2) << run.text;
  EXPECT_NE(run.text.find("sweeps[0][\"model.lj\"][1].epsilon: "), std::string::npos) << run.text;
  EXPECT_FALSE(fs::exists(scratch.db()));
}

TEST(Driver, QueryIsReadOnly) {
  const Scratch scratch("query");
  const auto worker = scratch.write("worker.sh", fake_worker("ok"), true);
  const auto file = scratch.write("c.json", campaign("q", "0.1, 0.2"));
  ASSERT_EQ(run_froth("sweep " + sweep_arguments(scratch, file, worker)).code, 0);
  const Output refused = run_froth("query --db " + scratch.db().string() + " \"DELETE FROM results\"");
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.text.find("read-only"), std::string::npos) << refused.text;
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM results"), 2);
  const Output csv = run_froth("query --format csv --db " + scratch.db().string() +
                           " \"SELECT count(*) AS n, NULL AS missing FROM results\"");
  EXPECT_EQ(csv.code, 0);
  EXPECT_EQ(csv.text, "n,missing\n2,\n");
  const Output json = run_froth("query --format json --db " + scratch.db().string() +
                            " \"SELECT count(*) AS n, NULL AS missing FROM results\"");
  EXPECT_EQ(froth::db::Json::parse(json.text), froth::db::Json::parse(R"([{"n": 2, "missing": null}])"));
}

TEST(Driver, TimedOutCaseIsACrashAndSigtermRequeuesRunningCases) {
  const Scratch scratch("timeout");
  const auto worker = scratch.write("worker.sh", fake_worker("ok", 3.0), true);
  const auto file = scratch.write("c.json", campaign("slow", "0.1"));
  const Output run = run_froth("sweep " + sweep_arguments(scratch, file, worker) + " --case-timeout 0.3 --retries 1");
  EXPECT_EQ(run.code, 1) << run.text;
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM cases WHERE status = 'failed' AND attempts = 2 AND "
                                "exit_status LIKE 'timeout%'"), 1);

  const auto file2 = scratch.write("c2.json", campaign("stopped", "0.2, 0.3"));
  const pid_t driver = spawn_froth({"sweep", file2.string(), "--db", scratch.db().string(), "--worker", worker.string(),
                                    "--workers", "2", "--threads", "1"},
                                   scratch.dir / "stopped.log");
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (count_when_ready(scratch.db(), "SELECT count(*) FROM cases WHERE status = 'running'") < 2 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(50ms);
  ::kill(driver, SIGTERM);
  int status = 0;
  ::waitpid(driver, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130);
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM cases WHERE status = 'running'"), 0);
  EXPECT_EQ(count(scratch.db(), "SELECT count(*) FROM cases WHERE status = 'queued'"), 2);
  const Output status_text = run_froth("status stopped --db " + scratch.db().string());
  EXPECT_NE(status_text.text.find("interrupted"), std::string::npos) << status_text.text;
}
