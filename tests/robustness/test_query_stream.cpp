// froth query prints rows as SQLite yields them: a million rows in every format under an address
// space limit far below what holding them would take.
#include <gtest/gtest.h>

#include "db/database.hpp"
#include "tests/robustness/robustness_fixtures.hpp"

using namespace froth::robustness;

TEST(QueryStream, AMillionRowsInEveryFormatWithBoundedMemory) {
  const Scratch scratch("query");
  const fs::path db = scratch.dir / "q.db";
  { const froth::db::Database create(db, froth::db::OpenMode::read_write); }
  const std::string rows = "1000000";
  const std::string sql = "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n LIMIT " + rows +
                          ") SELECT i, 'row number ' || i AS label, i * 0.5 AS half FROM n";
  // Holding 1e6 rows took a peak RSS of 542 MB (csv, table) and 846 MB (json) before streaming
  // (bad_alloc under this limit); streamed, 13 MB. 200 MB of address space covers the binary, its
  // libraries and OpenMP threads.
  for (const std::string format : {"csv", "json", "table"}) {
    const fs::path out = scratch.dir / ("out." + format);
    const CommandOutput run = run_command("ulimit -v 200000; " + std::string(FROTH_BINARY) + " query --db " + quoted(db) +
                                          " --format " + format + " \"" + sql + "\" > " + quoted(out) +
                                          "; echo \"status $?\"; tail -n 5 " + quoted(out));
    EXPECT_NE(run.text.find("status 0"), std::string::npos) << format << ": " << run.text;
    EXPECT_NE(run.text.find("row number 1000000"), std::string::npos) << format << ": " << run.text;
  }
}

TEST(QueryStream, ShortAnswersPrintAsBefore) {
  const Scratch scratch("query_short");
  const fs::path db = scratch.dir / "q.db";
  { const froth::db::Database create(db, froth::db::OpenMode::read_write); }
  const std::string sql = "\"SELECT 1 AS a, 'x,y' AS b, NULL AS c UNION ALL SELECT 22, 'z', 2.5\"";
  EXPECT_EQ(run_froth("query --db " + quoted(db) + " --format csv " + sql).text, "a,b,c\n1,\"x,y\",\n22,z,2.5\n");
  EXPECT_EQ(run_froth("query --db " + quoted(db) + " " + sql).text,
            "a    b    c\n---  ---  ----\n1    x,y  NULL\n22   z    2.5\n");
  EXPECT_EQ(run_froth("query --db " + quoted(db) + " --format json " + sql).text,
            "[\n  {\n    \"a\": 1,\n    \"b\": \"x,y\",\n    \"c\": null\n  },\n  {\n    \"a\": 22,\n    \"b\": \"z\",\n    \"c\": 2.5\n  }\n]\n");
  EXPECT_EQ(run_froth("query --db " + quoted(db) + " --format json \"SELECT 1 WHERE 0\"").text, "[]\n");
}
