// Issue 4: a run killed with SIGKILL after a checkpoint and resumed gives, bit for bit, the result and
// trajectory of the run that was never interrupted; SIGTERM writes a checkpoint and exits; a directory
// holding another case is refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <utility>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

const char* case_text = R"({ "scene": "shear", "seed": 2,
  "particles": { "kind": "bubble", "phi": 0.3, "count": 120, "radius": 0.7 },
  "flow": { "viscosity": 1.6 },
  "run": { "strain": 0.3, "sample_every": 5, "block_strain": 0.05 },
  "output": { "trajectory_every": 20, "checkpoint_every": 100 } })";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("froth-restart-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Json read_json(const fs::path& path) {
  std::ifstream in(path);
  return Json::parse(in);
}

std::string froth() { return FROTH_BINARY; }

// Starts froth in the background, waits for its first checkpoint, then sends `signal`.
int run_until_checkpoint_then(const fs::path& case_file, const fs::path& out, const std::string& signal) {
  const std::string script = froth() + " run " + case_file.string() + " --out " + out.string() + " -q & pid=$!; " +
                             "while [ ! -f " + (out / "checkpoint.h5").string() +
                             " ] && kill -0 $pid 2>/dev/null; do sleep 0.005; done; kill -" + signal +
                             " $pid; wait $pid; exit $?";
  return shell("bash -c '" + script + "'");
}

// Runs CASE_FILE to the end into DIR/continuous, and into DIR/resumed killed (SIGKILL) at its first
// checkpoint and run again from it; returns both results (the resumed one having resumed at step 100).
std::pair<Json, Json> continuous_and_killed_then_resumed(const fs::path& case_file, const fs::path& dir) {
  EXPECT_EQ(shell(froth() + " run " + case_file.string() + " --out " + (dir / "continuous").string() + " -q"), 0);
  EXPECT_EQ(run_until_checkpoint_then(case_file, dir / "resumed", "KILL"), 128 + 9);
  EXPECT_TRUE(fs::exists(dir / "resumed" / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(dir / "resumed" / "result.json"));
  EXPECT_EQ(shell(froth() + " run " + case_file.string() + " --out " + (dir / "resumed").string() + " -q"), 0);
  const Json continuous = read_json(dir / "continuous" / "result.json");
  const Json resumed = read_json(dir / "resumed" / "result.json");
  EXPECT_EQ(resumed["resumed_from_step"], 100);
  return {continuous, resumed};
}

}  // namespace

TEST(Restart, KilledAndResumedRunEqualsTheContinuousRunBitForBit) {
  const fs::path dir = scratch("kill");
  const fs::path case_file = dir / "case.json";
  std::ofstream(case_file) << case_text;
  const auto [a, b] = continuous_and_killed_then_resumed(case_file, dir);
  ASSERT_FALSE(::testing::Test::HasFailure());
  EXPECT_EQ(a["eta_r"].get<double>(), b["eta_r"].get<double>());
  EXPECT_EQ(a["series"], b["series"]);
  EXPECT_EQ(a["overlaps"], b["overlaps"]);
  // Same frames, same steps, same positions (the writer dropped nothing twice and lost nothing).
  const std::string compare = "/usr/bin/python3 -c \"import h5py, numpy, sys; "
                              "a = h5py.File(sys.argv[1]); b = h5py.File(sys.argv[2]); "
                              "k = 'particles/all/position/'; "
                              "sys.exit(0 if numpy.array_equal(a[k+'value'][:], b[k+'value'][:]) and "
                              "numpy.array_equal(a[k+'step'][:], b[k+'step'][:]) and len(a[k+'step']) == 15 else 1)\" ";
  EXPECT_EQ(shell(compare + (dir / "continuous" / "trajectory.h5md").string() + " " +
                  (dir / "resumed" / "trajectory.h5md").string()),
            0);
  EXPECT_FALSE(fs::exists(dir / "resumed" / "checkpoint.h5"));  // superseded by the result
  fs::remove_all(dir);
}

// A warm-start predictor with history (solver.predictor latest, midpoint: the step's second solve
// starts the next step's first) resumes bit for bit too: the history travels in the checkpoint.
TEST(Restart, PredictorHistoryResumesBitForBit) {
  const fs::path dir = scratch("predictor");
  const fs::path case_file = dir / "case.json";
  std::ofstream(case_file) << R"({ "scene": "shear", "seed": 2,
    "particles": { "kind": "bubble", "phi": 0.3, "count": 120, "radius": 0.7 },
    "run": { "strain": 0.2, "integrator": "midpoint", "sample_every": 5, "block_strain": 0.05 },
    "solver": { "preconditioner": "ssor", "predictor": "latest" },
    "output": { "checkpoint_every": 100 } })";
  const auto [a, b] = continuous_and_killed_then_resumed(case_file, dir);
  ASSERT_FALSE(::testing::Test::HasFailure());
  EXPECT_EQ(a["eta_r"].get<double>(), b["eta_r"].get<double>());
  EXPECT_EQ(a["series"], b["series"]);
  EXPECT_EQ(a["solver"], b["solver"]);
  fs::remove_all(dir);
}

TEST(Restart, SigtermWritesACheckpointAndTheRerunFinishes) {
  const fs::path dir = scratch("term");
  const fs::path case_file = dir / "case.json";
  std::ofstream(case_file) << case_text;
  const int code = run_until_checkpoint_then(case_file, dir / "out", "TERM");
  EXPECT_EQ(code, 128 + 15);
  EXPECT_FALSE(fs::exists(dir / "out" / "result.json"));
  ASSERT_EQ(shell(froth() + " run " + case_file.string() + " --out " + (dir / "out").string() + " -q"), 0);
  EXPECT_EQ(read_json(dir / "out" / "result.json")["status"], "ok");
  fs::remove_all(dir);
}

TEST(Restart, DirectoryOfAnotherCaseIsRefused) {
  const fs::path dir = scratch("other");
  std::ofstream(dir / "a.json") << case_text;
  Json other = Json::parse(case_text);
  other["seed"] = 3;
  other["run"]["strain"] = 0.02;
  std::ofstream(dir / "b.json") << other.dump();
  ASSERT_EQ(shell(froth() + " run " + (dir / "b.json").string() + " --out " + (dir / "out").string() + " -q"), 0);
  const auto before = fs::last_write_time(dir / "out" / "result.json");
  EXPECT_EQ(shell(froth() + " run " + (dir / "a.json").string() + " --out " + (dir / "out").string() +
                  " -q 2>/dev/null"),
            2);
  EXPECT_EQ(fs::last_write_time(dir / "out" / "result.json"), before);
  fs::remove_all(dir);
}
