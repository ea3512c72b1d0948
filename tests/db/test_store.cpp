#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <sqlite3.h>

#include "db/store.hpp"
#include "engine/interactions/direct_force.hpp"
#include "tests/common/scratch_dir.hpp"

namespace froth::db {
const std::vector<std::string>& migrations();  // db/schema.cpp
}

namespace fs = std::filesystem;
using namespace froth::db;

namespace {

// Under one folder per process, removed when the test binary exits.
fs::path fresh_db(const std::string& name) {
  static const froth::testing::ScratchDir root("froth_test_db_", "all");
  const fs::path path = root.dir / (name + ".db");
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path.string() + suffix);
  return path;
}

long count(const Database& database, const std::string& sql) {
  auto statement = database.prepare(sql);
  statement.step();
  return static_cast<long>(statement.integer(0));
}

Json result_with(double eta_r, int samples) {
  Json series = Json::array();
  for (int i = 0; i < samples; ++i) series.push_back({0.1 * i, eta_r + 0.01 * i});
  return {{"status", "ok"},      {"eta_r", eta_r}, {"eta_r_stderr", 0.01},
          {"eta_r_parts", {{"solvent", 1.0}, {"lj", 0.25}}},
          {"blocks", 4},         {"series", series}, {"engine_version", "froth test"},
          {"setup_seconds", 0.5}};
}

std::vector<Membership> two_cases() {
  return {{"aaaa", {{"seed", 1}}, {{"x", 1}}, 0, 0}, {"bbbb", {{"seed", 2}}, {{"x", 2}}, 0, 1}};
}

}  // namespace

TEST(Database, FreshDatabaseIsMigratedOnceToTheCurrentVersion) {
  const auto path = fresh_db("migrate");
  { const Database database(path, OpenMode::read_write); EXPECT_EQ(database.schema_version(), current_schema_version()); }
  const Database again(path, OpenMode::read_write);
  EXPECT_EQ(count(again, "SELECT count(*) FROM schema_version"), current_schema_version());
  EXPECT_EQ(count(again, "SELECT count(*) FROM sqlite_master WHERE name = 'results'"), 1);
}

TEST(Database, ReadOnlyOpenOfAMissingFileFailsWithoutCreatingIt) {
  const auto path = fresh_db("missing");
  EXPECT_THROW(Database(path, OpenMode::read_only), DbError);
  EXPECT_FALSE(fs::exists(path));
}

TEST(Store, SameCaseInTwoCampaignsIsOneRowLinkedTwice) {
  const Database database(fresh_db("two_campaigns"), OpenMode::read_write);
  const auto first = record_campaign(database, {"first", "", Json::object(), "x"}, two_cases());
  ingest_result(database, "aaaa", result_with(1.5, 3), 2.0);
  const auto second = record_campaign(database, {"second", "", Json::object(), "x"}, {two_cases()[0]});
  EXPECT_NE(first, second);
  EXPECT_EQ(count(database, "SELECT count(*) FROM cases"), 2);
  EXPECT_EQ(count(database, "SELECT count(*) FROM campaign_cases WHERE case_id = 'aaaa'"), 2);
  EXPECT_EQ(case_state(database, "aaaa")->status, CaseStatus::done);  // recording again keeps the result
  EXPECT_EQ(campaign_summaries(database, std::string("second")).front().done, 1);
}

TEST(Store, IngestingTwiceKeepsOneResultAndOneSeries) {
  const Database database(fresh_db("ingest"), OpenMode::read_write);
  record_campaign(database, {"c", "", Json::object(), std::nullopt}, two_cases());
  ingest_result(database, "aaaa", result_with(1.5, 5), 2.0);
  ingest_result(database, "aaaa", result_with(1.6, 5), 2.0);
  EXPECT_EQ(count(database, "SELECT count(*) FROM results"), 1);
  EXPECT_EQ(count(database, "SELECT count(*) FROM series WHERE case_id = 'aaaa'"), 5);
  auto row = database.prepare("SELECT eta_r, eta_r_lj, blocks, setup_seconds FROM results");
  ASSERT_TRUE(row.step());
  EXPECT_DOUBLE_EQ(row.real(0), 1.6);
  EXPECT_DOUBLE_EQ(row.real(1), 0.25);
  EXPECT_EQ(row.integer(2), 4);
  EXPECT_DOUBLE_EQ(row.real(3), 0.5);
}

TEST(Store, NaNIsStoredAsNullNeverAsANumber) {
  const Database database(fresh_db("nan"), OpenMode::read_write);
  record_campaign(database, {"c", "", Json::object(), std::nullopt}, two_cases());
  Json result = result_with(1.5, 2);
  result["eta_r_stderr"] = std::numeric_limits<double>::quiet_NaN();
  result["series"][1][1] = std::numeric_limits<double>::quiet_NaN();
  ingest_result(database, "aaaa", result, 1.0);
  EXPECT_EQ(count(database, "SELECT count(*) FROM results WHERE eta_r_stderr IS NULL"), 1);
  EXPECT_EQ(count(database, "SELECT count(*) FROM series WHERE eta_r IS NULL"), 1);
  EXPECT_EQ(count(database, "SELECT count(*) FROM results WHERE eta_r_elastic IS NULL"), 1);  // absent part
}

TEST(Store, FailureKeepsReasonExitStatusAndLogTail) {
  const Database database(fresh_db("failure"), OpenMode::read_write);
  record_campaign(database, {"c", "", Json::object(), std::nullopt}, two_cases());
  mark_running(database, "bbbb", "host");
  mark_failed(database, "bbbb", {"overlap below 0.5 d", "exit 1", "last words", std::nullopt, 3.0});
  auto row = database.prepare("SELECT status, attempts, error, exit_status, log_tail FROM cases WHERE case_id = 'bbbb'");
  ASSERT_TRUE(row.step());
  EXPECT_EQ(row.text(0), "failed");
  EXPECT_EQ(row.integer(1), 1);
  EXPECT_EQ(row.text(2), "overlap below 0.5 d");
  EXPECT_EQ(row.text(3), "exit 1");
  EXPECT_EQ(row.text(4), "last words");
}

TEST(Store, CurvesRoundTrip) {
  const Database database(fresh_db("curves"), OpenMode::read_write);
  const auto id = record_campaign(database, {"c", "", Json::object(), "x"}, two_cases());
  Curve curve;
  curve.index = 0;
  curve.label = "bubble epsilon=0.008";
  curve.group_keys = {{"particles.kind", "bubble"}};
  curve.points = {{0.1, 1.2, 0.01, 1, 0, 1, 0, std::nullopt}, {0.2, std::nullopt, std::nullopt, 0, 1, 1, 0, std::nullopt}};
  curve.fit = QuadraticFit{2.5, 3.0, 0.01, true, 2};
  store_curves(database, id, {curve});
  store_curves(database, id, {curve});  // replaces, never duplicates
  const auto stored = stored_curves(database, id);
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].label, curve.label);
  ASSERT_EQ(stored[0].points.size(), 2u);
  EXPECT_FALSE(stored[0].points[1].eta_r.has_value());
  EXPECT_EQ(stored[0].points[1].replicas_failed, 1);
  ASSERT_TRUE(stored[0].fit.has_value());
  EXPECT_DOUBLE_EQ(stored[0].fit->c2, 3.0);
  EXPECT_TRUE(stored[0].fit->weighted);
}

TEST(Query, ReadOnlyQueryRefusesWritesAndRunsReads) {
  const auto path = fresh_db("query");
  { const Database database(path, OpenMode::read_write); record_campaign(database, {"c", "", Json::object(), std::nullopt}, two_cases()); }
  const Database read_only(path, OpenMode::read_only);
  EXPECT_THROW(run_read_only_query(read_only, "DELETE FROM cases"), WriteRefused);
  EXPECT_THROW(run_read_only_query(read_only, "UPDATE cases SET status = 'done'"), WriteRefused);
  EXPECT_THROW(run_read_only_query(read_only, "SELECT 1; DELETE FROM cases"), DbError);
  const Database writable(path, OpenMode::read_write);
  EXPECT_THROW(run_read_only_query(writable, "DROP TABLE results"), WriteRefused);  // even on a writable handle
  const QueryResult result = run_read_only_query(read_only, "SELECT case_id, error FROM cases ORDER BY case_id");
  ASSERT_EQ(result.rows.size(), 2u);
  EXPECT_EQ(result.columns, (std::vector<std::string>{"case_id", "error"}));
  EXPECT_EQ(result.rows[0][0].text, "aaaa");
  EXPECT_FALSE(result.rows[0][1].text.has_value());
}

TEST(Store, SlurmTasksAndRetriesAreKeptUntilTheCaseIsQueuedAgain) {
  const Database database(fresh_db("slurm"), OpenMode::read_write);
  const auto campaign = record_campaign(database, {"c", "", Json::object(), std::nullopt}, two_cases());
  mark_submitted(database, {"bbbb", "aaaa"}, "4242");
  const auto tasks = campaign_slurm_tasks(database, campaign);
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[0].case_id, "bbbb");  // manifest order: the task index is the position submitted
  EXPECT_EQ(tasks[0].slurm_array_index, 0);
  EXPECT_EQ(tasks[1].case_id, "aaaa");
  EXPECT_EQ(tasks[1].slurm_array_index, 1);
  EXPECT_EQ(case_state(database, "aaaa")->slurm_job_id, std::optional<std::string>("4242"));
  EXPECT_EQ(case_state(database, "aaaa")->status, CaseStatus::running);

  mark_retry(database, "aaaa", "attempt 1: cancelled", "cancelled (Slurm CANCELLED)");
  mark_submitted(database, {"aaaa"}, "4243");
  mark_retry(database, "aaaa", "attempt 2: time limit", "time limit (Slurm TIMEOUT)");
  const auto state = *case_state(database, "aaaa");
  EXPECT_EQ(state.retries, 2);
  EXPECT_EQ(state.attempts, 2);
  EXPECT_EQ(state.status, CaseStatus::queued);
  EXPECT_FALSE(state.slurm_job_id);
  EXPECT_FALSE(state.slurm_array_index);
  mark_queued(database, "bbbb");  // interrupted: no retry used
  EXPECT_EQ(case_state(database, "bbbb")->retries, 0);
  EXPECT_FALSE(case_state(database, "bbbb")->slurm_job_id);
  EXPECT_TRUE(campaign_slurm_tasks(database, campaign).empty());
  reset_retries(database, "aaaa");
  EXPECT_EQ(case_state(database, "aaaa")->retries, 0);
}

namespace {

// A database as froth wrote it before migration 2 existed: campaign 1 with case `old1`.
void write_schema_one(const fs::path& path, const std::string& status, int attempts) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  const std::string v1 = froth::db::migrations().at(0) +
                         "CREATE TABLE schema_version (version INTEGER PRIMARY KEY, applied_at REAL NOT NULL);"
                         "INSERT INTO schema_version VALUES (1, 0);"
                         "INSERT INTO campaigns (campaign_id, name, definition, created_at) VALUES (1, 'old', '{}', 0);"
                         "INSERT INTO cases (case_id, resolved, status, attempts) VALUES ('old1', '{}', '" + status +
                         "', " + std::to_string(attempts) + ");"
                         "INSERT INTO campaign_cases VALUES (1, 'old1', 0, 0, 0, '{}');";
  EXPECT_EQ(sqlite3_exec(raw, v1.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(raw);
  sqlite3_close(raw);
}

// Case `old1` as written, the columns of migration 2 at their defaults (no retries, no Slurm task).
void expect_old_case(const Database& database, CaseStatus status, int attempts) {
  const auto state = case_state(database, "old1");
  ASSERT_TRUE(state);
  EXPECT_EQ(state->status, status);
  EXPECT_EQ(state->attempts, attempts);
  EXPECT_EQ(state->retries, 0);
  EXPECT_FALSE(state->slurm_job_id);
}

}  // namespace

TEST(Database, AVersionOneDatabaseIsMigratedToTwoKeepingItsCases) {
  const auto path = fresh_db("version1");
  write_schema_one(path, "done", 3);
  const Database database(path, OpenMode::read_write);
  EXPECT_EQ(database.schema_version(), 2);
  expect_old_case(database, CaseStatus::done, 3);
}

TEST(Database, ReadOnlyReadsASchemaOneDatabaseAsItIsWithoutMigrating) {
  const auto path = fresh_db("readonly_version1");
  write_schema_one(path, "running", 2);
  {
    const Database database(path, OpenMode::read_only);
    EXPECT_EQ(database.schema_version(), 1);
    expect_old_case(database, CaseStatus::running, 2);  // read from the columns schema 1 has
    EXPECT_EQ(campaign_case_states(database, 1).size(), 1u);
    EXPECT_TRUE(campaign_slurm_tasks(database, 1).empty());
    EXPECT_EQ(campaign_summaries(database).at(0).running, 1);
  }
  EXPECT_EQ(Database(path, OpenMode::read_only).schema_version(), 1);  // still: reading never migrates
}

TEST(Database, ReadOnlyRefusesANewerSchemaNamingBothVersions) {
  const auto path = fresh_db("readonly_newer");
  { const Database database(path, OpenMode::read_write); }
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
    EXPECT_EQ(sqlite3_exec(raw, "INSERT INTO schema_version VALUES (99, 0)", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  }
  try {
    const Database database(path, OpenMode::read_only);
    FAIL() << "a database of schema 99 was opened";
  } catch (const DbError& error) {
    EXPECT_NE(std::string(error.what()).find("has schema version 99, newer than this froth reads (" +
                                             std::to_string(current_schema_version()) + ")"),
              std::string::npos)
        << error.what();
  }
}

// The results table keeps one eta_r column per direct force law of schema version 1 (docs/adding-a-
// law.md: a new law's part lives in the stored result JSON unless a migration adds a column). Each
// such column must name a registered law, so a renamed law cannot leave its column silently empty.
TEST(Store, EveryPerLawColumnNamesARegisteredLaw) {
  const Database database(fresh_db("law_columns"), OpenMode::read_write);
  auto columns = database.prepare("SELECT name FROM pragma_table_info('results') WHERE name LIKE 'eta_r_%'");
  std::vector<std::string> law_columns;
  while (columns.step()) {
    const std::string name = columns.text(0);
    if (name != "eta_r_stderr" && name != "eta_r_solvent" && name != "eta_r_stresslet" && name != "eta_r_lubrication")
      law_columns.push_back(name.substr(std::string("eta_r_").size()));
  }
  EXPECT_EQ(law_columns, (std::vector<std::string>{"lj", "elastic", "repulsion"}));
  for (const std::string& law : law_columns) {
    const auto& laws = froth::direct_law_schemas();
    EXPECT_TRUE(std::any_of(laws.begin(), laws.end(), [&](const froth::DirectLawSchema& s) { return s.name == law; }))
        << "eta_r_" << law << " names no registered law";
  }
}
