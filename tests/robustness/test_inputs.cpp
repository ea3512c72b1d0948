// Every malformed input of issue 14 exits 2 naming the JSON path (or option) and the accepted range;
// a case too large for the memory exits 3 naming both numbers; nothing crashes.
#include <gtest/gtest.h>

#include "tests/robustness/robustness_fixtures.hpp"

using namespace froth::robustness;

namespace {

struct Expected {
  int code;
  std::vector<std::string> texts;
};

void expect_run(const Scratch& scratch, const std::string& name, const std::string& case_text, const Expected& expected,
                const std::string& out = "", const std::string& more = "") {
  const auto file = scratch.write(name + ".json", case_text);
  const std::string out_dir = out.empty() ? (scratch.dir / (name + "-out")).string() : out;
  const CommandOutput run = run_froth("run " + quoted(file) + " --out " + quoted(fs::path(out_dir)) + " -q " + more);
  EXPECT_EQ(run.code, expected.code) << name << ": " << run.text;
  for (const std::string& text : expected.texts) EXPECT_NE(run.text.find(text), std::string::npos) << name << ": " << run.text;
}

std::string with_run(const std::string& run_json) {
  return R"({"scene": "shear", "particles": {"kind": "bubble", "phi": 0.3, "count": 100}, "run": )" + run_json + "}";
}

}  // namespace

TEST(Inputs, NumbersOutOfDoubleRangeAndDeepNestingAreInvalidInputWithThePath) {
  const Scratch scratch("json");
  expect_run(scratch, "huge", with_run(R"({"strain": 1e999})"), {2, {"run.strain", "number overflow", "finite"}});
  expect_run(scratch, "deep", std::string(100000, '[') + std::string(100000, ']'), {2, {"nested deeper than 64 levels"}});
  expect_run(scratch, "deep_in_key",
             R"({"particles": {"positions": )" + std::string(100000, '[') + std::string(100000, ']') + "}}",
             {2, {"particles.positions", "nested deeper than"}});
  expect_run(scratch, "syntax", R"({"run": {"strain": 1,}})", {2, {"run", "not valid JSON"}});
}

TEST(Inputs, OutMustBeAWritableDirectory) {
  const Scratch scratch("out");
  const auto file = scratch.write("a_file", "x");
  const std::string good = froth::robustness::small_shear_case();
  expect_run(scratch, "file", good, {2, {"--out", "Not a directory"}}, file.string());
  expect_run(scratch, "devnull", good, {2, {"--out", "/dev/null"}}, "/dev/null");
  expect_run(scratch, "proc", good, {2, {"--out", "cannot create the directory"}}, "/proc/froth_robustness_out");
  EXPECT_EQ(read_text(file), "x") << "the file named by --out is untouched";
}

TEST(Inputs, CountsIterationsAndStepCountsOutOfRange) {
  const Scratch scratch("ranges");
  expect_run(scratch, "count0", R"({"scene": "shear", "particles": {"kind": "bubble", "phi": 0.3, "count": 0}})",
             {2, {"particles.count", "[1, 2147483647]", "got 0"}});
  expect_run(scratch, "iterations0",
             R"({"scene": "shear", "particles": {"kind": "bubble", "phi": 0.3, "count": 100}, "solver": {"max_iterations": 0}})",
             {2, {"solver.max_iterations", "[1, 2147483647]"}});
  expect_run(scratch, "steps", with_run(R"({"dt": 1e-300, "strain": 1e-280, "steady_from": 1e-282, "block_strain": 1e-281})"),
             {2, {"run.dt", "at most 1e+12 steps", "got 1e+20"}});
}

TEST(Inputs, CaseLargerThanTheMemoryIsRefusedNamingBothNumbers) {
  const Scratch scratch("memory");
  expect_run(scratch, "billion", R"({"scene": "shear", "particles": {"kind": "bubble", "phi": 0.3, "count": 1000000000}})",
             {3, {"not enough memory", "needs about", "1000000000 particles", "more than the available"}});
  // 20 MiB fixed + 100 bubbles (engine/scenes/memory_estimate.cpp), one thread.
  expect_run(scratch, "limit", froth::robustness::small_shear_case(),
             {3, {"needs about 21 MB", "100 particles, 1 thread", "limit of 10 MB"}}, "", "--max-memory 10M -t 1");
  expect_run(scratch, "fits", froth::robustness::small_shear_case(), {0, {}}, "", "--max-memory 1G");
}

TEST(Inputs, CampaignChecksBeforeAnythingRuns) {
  const Scratch scratch("campaign");
  auto expect_sweep = [&](const std::string& name, const std::string& text, const std::string& more,
                          const std::vector<std::string>& expected) {
    const auto file = scratch.write(name + ".json", text);
    const fs::path db = scratch.dir / (name + ".db");
    const CommandOutput run = run_froth("sweep " + quoted(file) + " --db " + quoted(db) + " --dry-run " + more);
    EXPECT_EQ(run.code, 2) << name << ": " << run.text;
    for (const std::string& t : expected) EXPECT_NE(run.text.find(t), std::string::npos) << name << ": " << run.text;
    EXPECT_FALSE(fs::exists(db)) << name;
  };
  const std::string base = R"("base": {"scene": "shear", "particles": {"kind": "bubble", "count": 100}}, "sweeps": [{"particles.phi": [0.1, 0.2]}])";
  for (const std::string name : {"../up", "a/b", " space", ".hidden", "-dash", "tab\\tname", ""})
    expect_sweep("name", R"({"name": ")" + name + R"(", )" + base + "}", "", {"name:"});
  expect_sweep("fit", R"({"name": "f", )" + base + R"(, "fit": {"x": "particles.nothing"}})", "",
               {"fit.x", "particles.nothing", "names no number of any case"});
  expect_sweep("replicas", R"({"name": "r", )" + base + R"(, "replicas": 1000000000})", "",
               {"replicas", "[1, 100000]"});
  std::string many = "0.01";
  for (int i = 2; i <= 400; ++i) many += ", " + std::to_string(0.0001 * i);
  expect_sweep("product",
               R"({"name": "p", "base": {"scene": "shear", "particles": {"kind": "bubble", "count": 100}},
                   "sweeps": [{"particles.phi": [)" + many + R"(], "seed": [)" + many + R"(]}]})",
               "", {"sweeps", "more than 100000 cases"});
  expect_sweep("timeout", R"({"name": "t", )" + base + "}", "--case-timeout nan", {"--case-timeout", "finite"});
  expect_sweep("huge", R"({"name": "h", "base": {"run": {"strain": 1e999}}})", "", {"base.run.strain", "number overflow"});
}

TEST(Inputs, GoodCampaignNamesAreAccepted) {
  const Scratch scratch("names");
  for (const std::string name : {"figure10-quick", "ordering-phi0.5", "A_1"}) {
    const auto file = scratch.write("c.json", R"({"name": ")" + name +
                                                  R"(", "base": {"scene": "shear", "particles": {"kind": "bubble", "phi": 0.3, "count": 100}}})");
    const CommandOutput run = run_froth("sweep " + quoted(file) + " --db " + quoted(scratch.dir / "n.db") + " --dry-run");
    EXPECT_EQ(run.code, 0) << name << ": " << run.text;
  }
}
