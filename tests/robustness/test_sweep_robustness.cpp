// `froth sweep` end to end with fake workers: two drivers, a foreign database, a full work disk,
// rejected result files, workers that cannot run, and the exit codes that tell these apart.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <sstream>
#include <thread>

#include "db/store.hpp"
#include "tests/robustness/robustness_fixtures.hpp"

using namespace froth::robustness;

namespace {

long count(const fs::path& db, const std::string& sql) {
  const froth::db::Database database(db, froth::db::OpenMode::read_only);
  auto statement = database.prepare(sql);
  statement.step();
  return static_cast<long>(statement.integer(0));
}

std::string sweep(const fs::path& campaign_file, const fs::path& db, const fs::path& worker, const std::string& more = "") {
  return "sweep " + quoted(campaign_file) + " --db " + quoted(db) + " --worker " + quoted(worker) + " --threads 1 " + more;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> result;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) result.push_back(line);
  return result;
}

}  // namespace

TEST(SweepRobustness, SecondDriverOnOneDatabaseIsRefusedNamingTheHolder) {
  const Scratch scratch("one_db");
  const fs::path runs = scratch.dir / "runs.log";
  const auto worker = scratch.write("worker.sh", fake_worker(runs, "ok", 1.0), true);
  const auto file = scratch.write("c.json", campaign("one", "0.1, 0.2"));
  const fs::path db = scratch.dir / "a.db";
  CommandOutput first;
  std::thread background([&] { first = run_froth(sweep(file, db, worker, "--workers 1")); });
  while (!fs::exists(db.string() + ".lock")) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const CommandOutput second = run_froth(sweep(file, db, worker, "--workers 1 --work-dir " + quoted(scratch.dir / "w2")));
  background.join();
  EXPECT_EQ(second.code, 3) << second.text;
  EXPECT_NE(second.text.find("in use by another froth sweep"), std::string::npos) << second.text;
  EXPECT_NE(second.text.find("pid "), std::string::npos) << second.text;
  EXPECT_EQ(first.code, 0) << first.text;
  EXPECT_EQ(lines(read_text(runs)).size(), 2u) << "each case computed once";
  EXPECT_FALSE(fs::exists(db.string() + ".lock")) << "released at the end";
}

TEST(SweepRobustness, DriversOfTwoDatabasesShareTheWorkFolderWithoutClashing) {
  const Scratch scratch("two_db");
  const fs::path runs = scratch.dir / "runs.log";
  const auto worker = scratch.write("worker.sh", fake_worker(runs, "ok", 0.4), true);
  const auto file = scratch.write("c.json", campaign("two", "0.1, 0.15, 0.2, 0.25"));
  CommandOutput a, b;
  std::thread first([&] { a = run_froth(sweep(file, scratch.dir / "a.db", worker, "--workers 2")); });
  std::thread second([&] { b = run_froth(sweep(file, scratch.dir / "b.db", worker, "--workers 2")); });
  first.join();
  second.join();
  ASSERT_EQ(a.code, 0) << a.text;
  ASSERT_EQ(b.code, 0) << b.text;
  for (const char* db : {"a.db", "b.db"}) {
    EXPECT_EQ(count(scratch.dir / db, "SELECT count(*) FROM cases WHERE status = 'done'"), 4) << db;
    EXPECT_EQ(count(scratch.dir / db, "SELECT count(*) FROM results WHERE eta_r IS NOT NULL"), 4) << db;
  }
  // No case folder was computed by two workers at once: each computation ended before the next began
  // in the same folder, and the second database ingested the first one's result (at most 8 runs).
  EXPECT_FALSE(fs::exists(runs.string() + ".clashes")) << read_text(runs.string() + ".clashes");
  auto computed = lines(read_text(runs));
  EXPECT_LE(computed.size(), 8u);
  std::sort(computed.begin(), computed.end());
  EXPECT_EQ(std::unique(computed.begin(), computed.end()) - computed.begin(), 4);
}

TEST(SweepRobustness, ForeignSqliteFileIsRefusedAndLeftAlone) {
  const Scratch scratch("foreign");
  const auto worker = scratch.write("worker.sh", fake_worker(scratch.dir / "runs.log", "ok", 0), true);
  const auto file = scratch.write("c.json", campaign("foreign", "0.1"));
  const fs::path db = scratch.dir / "other.db";
  ASSERT_EQ(run_command("sqlite3 " + quoted(db) + " 'CREATE TABLE notes (x); INSERT INTO notes VALUES (1);'").code, 0)
      << "the sqlite3 command-line tool is needed by this test (apt-get install sqlite3)";
  const CommandOutput run = run_froth(sweep(file, db, worker));
  EXPECT_EQ(run.code, 3) << run.text;
  EXPECT_NE(run.text.find("not a froth database"), std::string::npos) << run.text;
  EXPECT_EQ(run_command("sqlite3 " + quoted(db) + " .tables").text, "notes\n");
}

TEST(SweepRobustness, CorruptOrForeignResultIsQuarantinedAndTheCaseRecomputed) {
  const Scratch scratch("quarantine");
  for (const std::string behaviour : {"bad_eta_once", "wrong_case_once"}) {
    const fs::path runs = scratch.dir / (behaviour + ".log");
    const auto worker = scratch.write(behaviour + ".sh", fake_worker(runs, behaviour, 0), true);
    const auto file = scratch.write(behaviour + ".json", campaign("q-" + behaviour, "0.2"));
    const fs::path db = scratch.dir / (behaviour + ".db");
    const CommandOutput run = run_froth(sweep(file, db, worker, "--work-dir " + quoted(scratch.dir / behaviour)));
    EXPECT_EQ(run.code, 0) << run.text;
    EXPECT_NE(run.text.find("[quarantined]"), std::string::npos) << run.text;
    EXPECT_EQ(count(db, "SELECT count(*) FROM results WHERE eta_r = 1.5"), 1) << behaviour << "\n" << run.text;
    EXPECT_EQ(lines(read_text(runs)).size(), 2u) << "computed again after the rejected file";
    bool kept = false;
    for (const auto& entry : fs::recursive_directory_iterator(scratch.dir / behaviour))
      kept |= entry.path().filename().string().rfind("result.json.rejected-", 0) == 0;
    EXPECT_TRUE(kept) << "the rejected file is kept for inspection";
  }
}

TEST(SweepRobustness, ResultLeftInTheFolderIsCheckedBeforeItIsRecovered) {
  const Scratch scratch("recover");
  const fs::path runs = scratch.dir / "runs.log";
  const auto worker = scratch.write("worker.sh", fake_worker(runs, "ok", 0), true);
  const auto file = scratch.write("c.json", campaign("recover", "0.2"));
  const fs::path db = scratch.dir / "r.db";
  ASSERT_EQ(run_froth(sweep(file, db, worker, "--dry-run")).code, 0);
  const CommandOutput dry = run_froth(sweep(file, db, worker, "--dry-run"));
  const std::string case_id = dry.text.substr(dry.text.find('\n') + 1, 16);
  // Another case's result, its case_id edited to this one's, with a string where a number belongs.
  scratch.write("froth-work/" + case_id + "/result.json",
                R"({"status": "ok", "case_id": ")" + case_id + R"(", "eta_r": "abc"})");
  const CommandOutput run = run_froth(sweep(file, db, worker));
  EXPECT_EQ(run.code, 0) << run.text;
  EXPECT_NE(run.text.find("eta_r is \"abc\", not a number"), std::string::npos) << run.text;
  EXPECT_EQ(count(db, "SELECT count(*) FROM results WHERE eta_r = 1.5"), 1) << run.text;
}

TEST(SweepRobustness, FullWorkDiskStopsTheSweepWithExitThreeAndFailsNoCase) {
  Scratch scratch("full_disk");
  const std::string disk = scratch.mount_tmpfs("disk", "64k");
  ASSERT_FALSE(disk.empty()) << "this test mounts a 64 kB tmpfs as the work folder and needs root (CAP_SYS_ADMIN)";
  // Fill it to the last byte.
  run_command("dd if=/dev/zero of=" + disk + "/filler bs=4k 2>/dev/null");
  const auto worker = scratch.write("worker.sh", fake_worker(scratch.dir / "runs.log", "ok", 0), true);
  const auto file = scratch.write("c.json", campaign("full", "0.1, 0.2"));
  const fs::path db = scratch.dir / "f.db";
  const CommandOutput run = run_froth(sweep(file, db, worker, "--work-dir " + disk));
  EXPECT_EQ(run.code, 3) << run.text;
  EXPECT_NE(run.text.find("No space left on device"), std::string::npos) << run.text;
  EXPECT_EQ(count(db, "SELECT count(*) FROM cases WHERE status = 'failed'"), 0) << run.text;
  fs::remove(fs::path(disk) / "filler");
  const CommandOutput again = run_froth(sweep(file, db, worker, "--work-dir " + disk));
  EXPECT_EQ(again.code, 0) << again.text;
  EXPECT_EQ(count(db, "SELECT count(*) FROM cases WHERE status = 'done'"), 2);
}

TEST(SweepRobustness, WorkerThatCannotRunIsRetriedAndNeverCalledInvalidInput) {
  const Scratch scratch("cannot_run");
  const fs::path runs = scratch.dir / "runs.log";
  const auto worker = scratch.write("worker.sh", fake_worker(runs, "cannot_run", 0), true);
  const auto file = scratch.write("c.json", campaign("cannot", "0.1"));
  const fs::path db = scratch.dir / "c.db";
  const CommandOutput run = run_froth(sweep(file, db, worker, "--retries 1"));
  EXPECT_EQ(run.code, 1) << run.text;
  EXPECT_EQ(lines(read_text(runs)).size(), 2u) << "retried";
  const froth::db::Database database(db, froth::db::OpenMode::read_only);
  auto error = database.prepare("SELECT error FROM cases");
  ASSERT_TRUE(error.step());
  EXPECT_NE(error.text(0).find("could not run"), std::string::npos) << error.text(0);
  EXPECT_NE(error.text(0).find("No space left on device"), std::string::npos) << error.text(0);
  EXPECT_EQ(error.text(0).find("invalid input"), std::string::npos) << error.text(0);
}

TEST(SweepRobustness, HelpDocumentsTheExitCodes) {
  const CommandOutput help = run_froth("sweep --help");
  for (const char* text : {"1 some cases failed", "2 invalid input", "3 the sweep could not run", "130 interrupted"})
    EXPECT_NE(help.text.find(text), std::string::npos) << text << "\n" << help.text;
}
