// A tiny extremes campaign through `froth sweep` (the real worker) into a temporary database: the
// case that must fail is recorded as failed with its precise reason, and no stored number is NaN or
// infinite.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "db/database.hpp"
#include "tests/extremes/extremes_fixtures.hpp"
#include "tests/common/run_froth.hpp"

namespace fs = std::filesystem;
using namespace froth;
using namespace froth::extremes;

namespace {

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("froth_test_extremes_" + std::to_string(::getpid()));
  Scratch() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

using Output = froth::testing::CommandOutput;
using froth::testing::run_froth;

// Bubbles and spheres that run, and inertial spheres at dt 0.004: 2.6x their stability limit
// m / a_sq(h_min) = 1.5e-3 at a = 0.6, mu = 2 (test_extreme_cases.cpp), so they must fail.
Json tiny_campaign() {
  Json base = small_case("sphere", 0.4, 100, {{"run", {{"strain", 0.1}, {"block_strain", 0.02}}}});
  base["particles"].erase("kind");
  return {{"name", "extremes-tiny"},
          {"base", base},
          {"sweeps", Json::array({Json{{"particles.kind", {"bubble", "sphere"}}},
                                  Json{{"particles.kind", {"sphere"}}, {"run.integrator", {"inertial"}}, {"run.dt", {0.004}}}})}};
}

long count_rows(const db::Database& database, const std::string& sql) {
  auto statement = database.prepare(sql);
  statement.step();
  return static_cast<long>(statement.integer(0));
}

// A REAL that is +-inf (SQLite stores those; NaN it turns into NULL, so NULL is checked separately).
std::string infinite(const std::string& column) { return "abs(coalesce(" + column + ", 0)) > 1.7e308"; }

}  // namespace

TEST(ExtremeSweep, FailedCaseHasAPreciseReasonAndNoStoredNumberIsNonFinite) {
  const Scratch scratch;
  const fs::path campaign = scratch.dir / "extremes-tiny.json";
  std::ofstream(campaign) << tiny_campaign().dump(2);
  const fs::path db_path = scratch.dir / "t.db";
  const Output sweep = run_froth("sweep " + campaign.string() + " --db " + db_path.string() + " --work-dir " +
                                 (scratch.dir / "work").string() + " --workers 1 --threads 1");
  EXPECT_EQ(sweep.code, 1) << sweep.text;  // 1: some case failed

  const db::Database database(db_path, db::OpenMode::read_only);
  EXPECT_EQ(count_rows(database, "SELECT count(*) FROM cases WHERE status = 'done'"), 2);
  EXPECT_EQ(count_rows(database, "SELECT count(*) FROM results"), 2);

  auto failed = database.prepare(
      "SELECT error, json_extract(resolved, '$.run.integrator') FROM cases WHERE status = 'failed'");
  ASSERT_TRUE(failed.step()) << sweep.text;
  const std::string reason = failed.text(0);
  EXPECT_EQ(failed.text(1), "inertial");
  EXPECT_FALSE(reason.empty());
  EXPECT_TRUE(is_precise_reason(reason)) << reason;
  EXPECT_FALSE(failed.step()) << "exactly one failed case";
  EXPECT_EQ(count_rows(database, "SELECT count(*) FROM results r JOIN cases c USING (case_id) WHERE c.status = 'failed'"), 0);

  // Every stored result number: eta_r present and finite, no column infinite.
  EXPECT_EQ(count_rows(database, "SELECT count(*) FROM results WHERE eta_r IS NULL OR " + infinite("eta_r")), 0);
  std::string any_infinite = "0";
  for (const char* column : {"eta_r_stderr", "eta_r_solvent", "eta_r_stresslet", "eta_r_lubrication", "eta_r_lj",
                             "eta_r_elastic", "eta_r_repulsion", "min_gap", "solver_iterations_mean",
                             "solver_final_residual", "q6_mean", "crystalline_fraction", "g_eta_mean"})
    any_infinite += " OR " + infinite(column);
  EXPECT_EQ(count_rows(database, "SELECT count(*) FROM results WHERE " + any_infinite), 0);
  EXPECT_EQ(count_rows(database, "SELECT count(*) FROM series WHERE eta_r IS NULL OR " + infinite("eta_r")), 0);
  EXPECT_GT(count_rows(database, "SELECT count(*) FROM series"), 0);
  // Nor in the stored JSON (result.json of done and failed cases).
  EXPECT_EQ(count_rows(database, "SELECT count(*) FROM results WHERE result GLOB '*NaN*' OR result GLOB '*Infinity*'"), 0);
  EXPECT_EQ(count_rows(database, "SELECT count(*) FROM cases WHERE failed_result GLOB '*NaN*' OR failed_result GLOB '*Infinity*'"),
            0);

  // The same through the CLI a user would run.
  const Output query = run_froth("query --db " + db_path.string() + " --format csv \"SELECT status, error FROM cases WHERE status = 'failed'\"");
  EXPECT_EQ(query.code, 0) << query.text;
  EXPECT_NE(query.text.find(reason), std::string::npos) << query.text;
}
