// The cost before and after a campaign through the froth binary: `froth sweep --dry-run` per case and
// in total, `froth status` estimate against measured, both on a database of the older schema 1 too
// (read as it is, never migrated by them). Fake workers stand in for `froth run`.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include <sqlite3.h>

#include "db/store.hpp"
#include "tests/common/run_froth.hpp"
#include "tests/common/scratch_dir.hpp"

namespace fs = std::filesystem;

namespace {

struct Scratch : froth::testing::ScratchDir {
  explicit Scratch(const std::string& name) : ScratchDir("froth_test_cost_", name) {}
  fs::path db() const { return dir / "t.db"; }
};

// Writes a result as `froth run` would, with a measured cost of 1.5 CPU seconds.
constexpr const char* fake_worker = R"(#!/bin/bash
out=$4
echo '{"status": "ok", "eta_r": 1.5, "eta_r_stderr": 0.01, "cpu_seconds": 1.5, "setup_seconds": 0.1,
  "configuration": {"source": "built"}, "series": [[0.5, 1.5], [1.0, 1.5]]}' > "$out/result.json.tmp"
mv "$out/result.json.tmp" "$out/result.json"
)";

std::string campaign(const std::string& phis) {
  return R"({"name": "costly", "base": {"scene": "shear", "particles": {"kind": "bubble", "count": 20},
  "run": {"strain": 1}}, "sweeps": [{"particles.phi": [)" + phis + R"(]}]})";
}

using froth::testing::CommandOutput;
using froth::testing::run_froth;

std::string arguments(const Scratch& scratch, const fs::path& campaign_file, const fs::path& worker) {
  return campaign_file.string() + " --db " + scratch.db().string() + " --worker " + worker.string();
}

// Takes the database back to schema 1: what a froth from before the Slurm backend left.
void downgrade_to_schema_one(const fs::path& db) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
  const char* sql = "PRAGMA journal_mode = DELETE; DROP INDEX cases_by_slurm_job; ALTER TABLE cases DROP COLUMN retries;"
                    "ALTER TABLE cases DROP COLUMN slurm_job_id; ALTER TABLE cases DROP COLUMN slurm_array_index;"
                    "DELETE FROM schema_version WHERE version = 2;";
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(raw, sql, nullptr, nullptr, &error), SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(raw);
}

int schema_version(const fs::path& db) {
  sqlite3* raw = nullptr;
  if (sqlite3_open_v2(db.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) return -1;
  sqlite3_stmt* statement = nullptr;
  int version = -1;
  if (sqlite3_prepare_v2(raw, "SELECT max(version) FROM schema_version", -1, &statement, nullptr) == SQLITE_OK &&
      sqlite3_step(statement) == SQLITE_ROW)
    version = sqlite3_column_int(statement, 0);
  sqlite3_finalize(statement);
  sqlite3_close(raw);
  return version;
}

bool has_line(const std::string& text, const std::string& pattern) {
  return std::regex_search(text, std::regex("(^|\n)" + pattern + "(\n|$)"));
}

}  // namespace

TEST(CostCommands, DryRunEstimatesEveryCaseThenShowsWhatTheDoneOnesMeasured) {
  const Scratch scratch("dry");
  const auto worker = scratch.write("worker.sh", fake_worker, true);
  const auto two = scratch.write("two.json", campaign("0.1, 0.2"));
  const CommandOutput before = run_froth("sweep " + arguments(scratch, two, worker) + " --dry-run --workers 2 --threads 1");
  ASSERT_EQ(before.code, 0) << before.text;
  // Per case: id, status, ~estimated CPU, estimated memory, sweep, parameters.
  // 20 bubbles on one thread: the estimate's fixed 20 MiB and 20 x ~1 kB (engine/scenes/memory_estimate.cpp).
  EXPECT_TRUE(has_line(before.text, "[0-9a-f]{16}  new     +~[0-9.]+s +21 MB  sweeps\\[0\\]  phi=0\\.1")) << before.text;
  EXPECT_TRUE(has_line(before.text, "2 new")) << before.text;
  EXPECT_TRUE(has_line(before.text, "  to run: 2 cases, ~[0-9.]+s CPU; largest ~[0-9.]+s \\([0-9a-f]{16}\\); memory up "
                                    "to ~21 MB per worker")) << before.text;
  EXPECT_NE(before.text.find("wall time on 2 workers x 1 thread: ~"), std::string::npos) << before.text;
  EXPECT_NE(before.text.find("assuming ideal scaling over workers"), std::string::npos) << before.text;
  EXPECT_FALSE(fs::exists(scratch.db())) << "a dry run created the database";

  ASSERT_EQ(run_froth("sweep " + arguments(scratch, two, worker)).code, 0);
  const auto three = scratch.write("three.json", campaign("0.1, 0.2, 0.3"));
  const CommandOutput after =
      run_froth("sweep " + arguments(scratch, three, worker) + " --dry-run --workers 1 --threads 1");
  ASSERT_EQ(after.code, 0) << after.text;
  // Done cases show their measured cost (no ~), the new one its estimate.
  EXPECT_TRUE(has_line(after.text, "[0-9a-f]{16}  done  +1\\.5s +21 MB  sweeps\\[0\\]  phi=0\\.2")) << after.text;
  EXPECT_TRUE(has_line(after.text, "[0-9a-f]{16}  new  +~[0-9.]+s +21 MB  sweeps\\[0\\]  phi=0\\.3")) << after.text;
  EXPECT_TRUE(has_line(after.text, "  to run: 1 case, ~[0-9.]+s CPU.*")) << after.text;
  EXPECT_TRUE(has_line(after.text, "  done: 2 cases took 3\\.0s CPU \\(estimated ~[0-9.]+s, x[0-9.]+\\)")) << after.text;
}

TEST(CostCommands, SlurmDryRunSuggestsATimeLimitAndMemoryPerTask) {
  const Scratch scratch("slurm");
  const auto worker = scratch.write("worker.sh", fake_worker, true);
  const auto file = scratch.write("c.json", campaign("0.1, 0.2"));
  const CommandOutput dry = run_froth("sweep " + arguments(scratch, file, worker) + " --dry-run --backend slurm "
                                      "--cpus-per-task 2 --work-dir " + (scratch.dir / "work").string());
  ASSERT_EQ(dry.code, 0) << dry.text;
  // Tiny cases: the 10-minute floor; 20 MiB + 1 MiB for the second thread + 20 x ~1 kB -> 22M (MiB,
  // rounded up).
  EXPECT_TRUE(has_line(dry.text, "  Slurm: suggested per array task --time-limit 0:10:00 \\(2 x the largest case's ~[0-9.]+s, "
                                 "at least 10m00s\\) and --mem 22M \\(the memory estimate on 2 threads, margin "
                                 "included\\); "
                                 "allocation ~0\\.00 core-hours \\(2 tasks x 2 cores\\)")) << dry.text;
  EXPECT_EQ(dry.text.find("wall time on"), std::string::npos) << "Slurm, not the driver, decides what runs at once";
}

namespace {

// The memory column of the dry run's only case line, in MB.
double dry_run_memory_mb(const std::string& text) {
  std::smatch match;
  if (!std::regex_search(text, match, std::regex("[0-9a-f]{16}  new +~[0-9.a-z]+ +([0-9]+) MB"))) return -1;
  return std::stod(match[1].str());
}

// sbatch --mem suggested by the Slurm dry run, in MiB.
double slurm_mem_mib(const std::string& text) {
  std::smatch match;
  if (!std::regex_search(text, match, std::regex("--mem ([0-9]+)M"))) return -1;
  return std::stod(match[1].str());
}

}  // namespace

TEST(CostCommands, DryRunMemoryIsOnTheWorkersThreads) {
  const Scratch scratch("threads");
  const auto worker = scratch.write("worker.sh", fake_worker, true);
  const auto file = scratch.write("c.json", R"({"name": "big", "base": {"scene": "shear",
  "particles": {"kind": "sphere", "count": 16000, "phi": 0.5}, "run": {"strain": 1}}, "sweeps": [{"seed": [1]}]})");
  const auto dry = [&](const std::string& more) {
    return run_froth("sweep " + arguments(scratch, file, worker) + " --dry-run " + more);
  };
  const CommandOutput one = dry("--workers 1 --threads 1"), two = dry("--workers 1 --threads 2");
  // Measured 57 MiB on one thread, 119 MiB on two (bench/memory_estimate.py); each estimate covers its own.
  EXPECT_GT(dry_run_memory_mb(one.text), 57 * 1.048576) << one.text;
  EXPECT_GT(dry_run_memory_mb(two.text), 119 * 1.048576) << two.text;
  EXPECT_GT(dry_run_memory_mb(two.text), 2 * dry_run_memory_mb(one.text)) << one.text << two.text;
  const std::string per_worker = std::to_string(static_cast<int>(dry_run_memory_mb(two.text))) + " MB per worker";
  EXPECT_NE(two.text.find("memory up to ~" + per_worker), std::string::npos) << two.text;
  const std::string slurm = "--backend slurm --work-dir " + (scratch.dir / "work").string() + " --cpus-per-task ";
  const CommandOutput slurm_one = dry(slurm + "1"), slurm_two = dry(slurm + "2");
  EXPECT_GT(slurm_mem_mib(slurm_one.text), 57) << slurm_one.text;
  EXPECT_GT(slurm_mem_mib(slurm_two.text), 2 * slurm_mem_mib(slurm_one.text)) << slurm_two.text;
  EXPECT_NE(slurm_two.text.find("(the memory estimate on 2 threads, margin included)"), std::string::npos)
      << slurm_two.text;
}

TEST(CostCommands, StatusSetsTheEstimateAgainstTheMeasuredCost) {
  const Scratch scratch("status");
  const auto worker = scratch.write("worker.sh", fake_worker, true);
  const auto file = scratch.write("c.json", campaign("0.1, 0.2, 0.3"));
  ASSERT_EQ(run_froth("sweep " + arguments(scratch, file, worker)).code, 0);
  const CommandOutput status = run_froth("status --db " + scratch.db().string());
  ASSERT_EQ(status.code, 0) << status.text;
  EXPECT_TRUE(has_line(status.text, "  cost: 3 done cases took 4\\.5s CPU \\(the stepping loops' cpu_seconds\\); "
                                    "estimated ~[0-9.]+s before they ran \\(x[0-9.]+\\)")) << status.text;
  EXPECT_TRUE(has_line(status.text, "  estimate / measured per case: median [0-9.]+, from [0-9.]+ to [0-9.]+; worst "
                                    "[0-9.]+ \\([0-9a-f]{16}: ~[0-9.]+s estimated, 1\\.5s measured\\)")) << status.text;
}

TEST(CostCommands, ReadOnlyCommandsReadASchemaOneDatabaseWithoutMigratingIt) {
  const Scratch scratch("schema1");
  const auto worker = scratch.write("worker.sh", fake_worker, true);
  const auto file = scratch.write("c.json", campaign("0.1, 0.2"));
  ASSERT_EQ(run_froth("sweep " + arguments(scratch, file, worker)).code, 0);
  downgrade_to_schema_one(scratch.db());
  ASSERT_EQ(schema_version(scratch.db()), 1);

  const CommandOutput status = run_froth("status --db " + scratch.db().string());
  EXPECT_EQ(status.code, 0) << status.text;
  EXPECT_NE(status.text.find("2 done, 0 failed, 0 running, 0 queued of 2"), std::string::npos) << status.text;
  EXPECT_NE(status.text.find("cost: 2 done cases took 3.0s CPU"), std::string::npos) << status.text;
  const CommandOutput dry = run_froth("sweep " + arguments(scratch, file, worker) + " --dry-run");
  EXPECT_EQ(dry.code, 0) << dry.text;
  EXPECT_TRUE(has_line(dry.text, "2 done")) << dry.text;
  EXPECT_NE(dry.text.find("has schema version 1; the next froth sweep on it migrates it to 2, keeping every result"),
            std::string::npos) << dry.text;
  EXPECT_EQ(schema_version(scratch.db()), 1) << "a read-only command migrated the database";

  // The next sweep migrates it and finds both cases done.
  const CommandOutput sweep = run_froth("sweep " + arguments(scratch, file, worker));
  EXPECT_EQ(sweep.code, 0) << sweep.text;
  EXPECT_EQ(schema_version(scratch.db()), 2);
  EXPECT_NE(sweep.text.find("2 cases, 0 to run"), std::string::npos) << sweep.text;
}
