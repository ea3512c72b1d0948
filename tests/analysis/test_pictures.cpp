// The picture scripts (analysis/snapshot.py, series.py, tradeoff.py) and `froth plot`, run on small
// runs and a small campaign made here: each must write an image of plausible size and refuse bad
// input with a message. Looking at the pictures is the engineer's job; this guards that they draw.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/common/run_froth.hpp"

namespace froth {
namespace {

namespace fs = std::filesystem;
using testing::CommandOutput;
using testing::run_command;
using testing::run_froth;

const std::string python = "/usr/bin/python3 ";
const std::string analysis = std::string(FROTH_SOURCE_DIR) + "/analysis/";

// A short shear run of 80 particles with 5 trajectory frames (strain 0.3), analysed with --write.
struct Runs {
  fs::path root;
  fs::path bubbles, spheres;

  Runs() {
    root = fs::temp_directory_path() / ("froth_test_pictures_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    bubbles = run("bubble");
    spheres = run("sphere");
  }
  ~Runs() { fs::remove_all(root); }

  fs::path run(const std::string& kind) const {
    const fs::path dir = root / kind;
    const fs::path case_path = root / (kind + ".json");
    std::ofstream(case_path) << R"({"scene": "shear", "particles": {"kind": ")" << kind
                             << R"(", "count": 80, "phi": 0.3},
        "run": {"strain": 0.3, "dt": 0.002, "block_strain": 0.1, "steady_from": 0.05},
        "output": {"trajectory_every": 30}})";
    const CommandOutput ran = run_froth("run " + case_path.string() + " --out " + dir.string() + " --quiet");
    EXPECT_EQ(ran.code, 0) << ran.text;
    EXPECT_TRUE(fs::exists(dir / "trajectory.xdmf")) << "a shear run writes the ParaView sidecar";
    const CommandOutput analysed = run_froth("analyze " + dir.string() + " --all --write");
    EXPECT_EQ(analysed.code, 0) << analysed.text;
    return dir;
  }
};

const Runs& runs() {
  static const Runs shared;
  return shared;
}

// An image file of plausible size: a real PNG/PDF header and tens of KB, not an empty canvas.
void expect_image(const fs::path& path, std::uintmax_t min_bytes = 15000) {
  ASSERT_TRUE(fs::exists(path)) << path;
  std::ifstream in(path, std::ios::binary);
  std::string head(8, '\0');
  in.read(head.data(), 8);
  if (path.extension() == ".png") {
    EXPECT_EQ(head.substr(1, 3), "PNG") << path;
  } else {
    EXPECT_EQ(head.substr(0, 5), "%PDF-") << path;
  }
  EXPECT_GT(fs::file_size(path), min_bytes) << path;
  EXPECT_LT(fs::file_size(path), 5u << 20) << path;
}

// The discs are drawn: in the left half of a snapshot PNG (the first panel, not the colour bar) at
// least 15 % of the pixels are coloured (channel spread > 0.15). Lines and text alone give ~0 %.
void expect_discs(const fs::path& png) {
  const CommandOutput measured = run_command(
      python + "-c \"import matplotlib.image as image; a = image.imread('" + png.string() + "')[..., :3]; "
               "h, w = a.shape[:2]; r = a[int(.15 * h):int(.85 * h), int(.1 * w):int(.6 * w)]; "
               "share = ((r.max(axis=2) - r.min(axis=2)) > 0.15).mean(); "
               "assert share > 0.15, f'only {share:.3f} of the panel is coloured'\"");
  EXPECT_EQ(measured.code, 0) << png << ": " << measured.text;
}

CommandOutput script(const std::string& name, const std::string& arguments) {
  return run_command(python + analysis + name + " " + arguments);
}

// Sweeps CAMPAIGN (JSON text) for real into runs().root / SUBDIR (database t.db, one worker); returns
// the folder, or an empty path when the sweep failed (reported).
fs::path swept_campaign(const std::string& subdir, const std::string& campaign) {
  const fs::path dir = runs().root / subdir;
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.json") << campaign;
  const CommandOutput swept = run_froth("sweep " + (dir / "tiny.json").string() + " --db " + (dir / "t.db").string() +
                                        " --workers 1 --threads 1 --work-dir " + (dir / "work").string());
  EXPECT_EQ(swept.code, 0) << swept.text;
  return swept.code == 0 ? dir : fs::path();
}

TEST(Pictures, ThePythonTheScriptsNeedIsInstalled) {
  ASSERT_EQ(run_command(python + "-c 'import numpy, matplotlib, h5py'").code, 0)
      << "/usr/bin/python3 lacks numpy, matplotlib or h5py: run scripts/setup.sh";
}

TEST(Pictures, EveryScriptExplainsItself) {
  for (const char* name : {"snapshot.py", "series.py", "tradeoff.py"}) {
    const CommandOutput help = script(name, "--help");
    EXPECT_EQ(help.code, 0) << name << help.text;
    EXPECT_NE(help.text.find("--out"), std::string::npos) << name;
  }
}

TEST(Pictures, SnapshotDrawsEachColouringAndLayout) {
  const fs::path out = runs().root / "out";
  fs::create_directories(out);
  for (const char* colour : {"stress", "g_eta", "q6"}) {
    const fs::path image = out / (std::string("snapshot-") + colour + ".png");
    const CommandOutput drawn =
        script("snapshot.py", runs().bubbles.string() + " --color " + colour + " --out " + image.string());
    EXPECT_EQ(drawn.code, 0) << drawn.text;
    expect_image(image);
    expect_discs(image);
  }
  const fs::path pair = out / "pair.pdf";
  EXPECT_EQ(script("snapshot.py", runs().bubbles.string() + " --pair --half-size --out " + pair.string()).code, 0);
  expect_image(pair, 5000);
  const fs::path both = out / "both.png";
  const CommandOutput side_by_side =
      script("snapshot.py", runs().spheres.string() + " " + runs().bubbles.string() + " --pair --out " + both.string());
  EXPECT_EQ(side_by_side.code, 0) << side_by_side.text;
  expect_image(both, 40000);
  expect_discs(both);
}

TEST(Pictures, SnapshotRefusesAMissingFrameOrField) {
  const CommandOutput far = script("snapshot.py", runs().bubbles.string() + " --frame 99 --out /dev/null");
  EXPECT_NE(far.code, 0);
  EXPECT_NE(far.text.find("--frame 99 is outside the 5 frames"), std::string::npos) << far.text;
  const fs::path bare = runs().root / "bare";
  fs::create_directories(bare);
  fs::copy_file(runs().bubbles / "trajectory.h5md", bare / "trajectory.h5md");
  const CommandOutput unanalysed = run_command(python + "-c \"import h5py; f = h5py.File('" +
                                               (bare / "trajectory.h5md").string() + "', 'a'); del f['observables/q6']\"");
  ASSERT_EQ(unanalysed.code, 0) << unanalysed.text;
  const CommandOutput missing = script("snapshot.py", bare.string() + " --color q6 --out /dev/null");
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.text.find("froth analyze"), std::string::npos) << missing.text;
}

TEST(Pictures, SeriesMarksTheSteadyWindowAndBlocks) {
  const fs::path image = runs().root / "series.png";
  const CommandOutput drawn =
      script("series.py", runs().bubbles.string() + " " + runs().spheres.string() + " --out " + image.string());
  EXPECT_EQ(drawn.code, 0) << drawn.text;
  expect_image(image);
  // The drawn blocks are the engine's: their count and scatter give result.json's blocks and stderr.
  for (const fs::path& dir : {runs().bubbles, runs().spheres}) {
    const CommandOutput blocks = run_command(
        python + "-c \"import sys, json, math; sys.path.insert(0, '" + analysis + "'); import series; "
                 "run = series.load('" + dir.string() + "'); "
                 "means = [m for _, _, m in series.block_means(run['strain'], run['eta_r'], run['steady_from'], "
                 "run['block_strain'], run['end'])]; "
                 "result = json.load(open('" + (dir / "result.json").string() + "')); "
                 "mean = sum(means) / len(means); "
                 "se = math.sqrt(sum((m - mean) ** 2 for m in means) / (len(means) - 1) / len(means)); "
                 "assert len(means) == result['blocks'] == 2, (means, result['blocks']); "
                 "assert abs(se - result['eta_r_stderr']) < 1e-12, (se, result['eta_r_stderr']); print('blocks ok')\"");
    EXPECT_EQ(blocks.code, 0) << blocks.text;
  }
  const CommandOutput missing = script("series.py", (runs().root / "nowhere").string() + " --out /dev/null");
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.text.find("result.json"), std::string::npos) << missing.text;
}

// A three-case fidelity campaign (reference, a larger dt, a looser tolerance) swept for real.
TEST(Pictures, TradeoffDrawsAFidelityCampaign) {
  const fs::path dir = swept_campaign("tradeoff", R"({"name": "tiny-fidelity",
    "base": {"scene": "shear", "particles": {"kind": "bubble", "count": 80, "phi": 0.3},
             "run": {"strain": 0.3, "dt": 0.002, "block_strain": 0.1, "steady_from": 0.05}},
    "sweeps": [{"particles.phi": [0.3]}, {"particles.phi": [0.3], "run.dt": [0.004]},
               {"particles.phi": [0.3], "solver.tolerance": [1e-4]}],
    "replicas": 1, "reference": {"system": ["particles.kind", "particles.phi"], "sweeps": [0]}})");
  ASSERT_FALSE(dir.empty());
  const std::string db = (dir / "t.db").string();
  const fs::path image = dir / "tradeoff.png";
  const CommandOutput drawn = script("tradeoff.py", "--db " + db + " --campaign tiny-fidelity --froth " +
                                                        std::string(FROTH_BINARY) + " --out " + image.string());
  EXPECT_EQ(drawn.code, 0) << drawn.text;
  expect_image(image);
  const CommandOutput unknown = script("tradeoff.py", "--db " + db + " --campaign nope --froth " +
                                                          std::string(FROTH_BINARY) + " --out /dev/null");
  EXPECT_NE(unknown.code, 0);
  EXPECT_NE(unknown.text.find("nope"), std::string::npos) << unknown.text;
}

// A four-case polydispersity campaign (spheres, spread 0 and 0.1, two shear rates) swept for real: the
// table has a row per spread and a column pair per (kind, phi), numbers where cases finished, and the
// drift mark is froth table's own, matched to the point through the curve's group keys (a radius
// distribution is an object there: "<absent>" as a leaf).
TEST(Pictures, PolydispersityTablesAndFigureFromACampaign) {
  const fs::path dir = swept_campaign("poly", R"({"name": "tiny-poly",
    "base": {"scene": "shear", "particles": {"kind": "sphere", "count": 60, "phi": 0.3},
             "run": {"strain": 0.2, "dt": 0.002, "block_strain": 0.05, "steady_from": 0.0}},
    "sweeps": [{"particles.radius": [0.5, {"distribution": "lognormal", "mean": 0.5, "sd": 0.05}],
                "flow.shear_rate": [1, 0.5]}],
    "replicas": 1, "fit": {"x": "particles.phi", "form": "none"}})");
  ASSERT_FALSE(dir.empty());
  const std::string db = (dir / "t.db").string();
  const fs::path image = dir / "poly.png";
  const std::string froth = " --froth " + std::string(FROTH_BINARY);
  const CommandOutput drawn = script("polydispersity.py", "--db " + db + " --campaign tiny-poly --table --out " +
                                                              image.string() + froth);
  ASSERT_EQ(drawn.code, 0) << drawn.text;
  expect_image(image);
  for (const char* heading : {"**shear rate 1**", "**shear rate 0.5**", "| sphere phi=0.3: eta_r | crystalline |"})
    EXPECT_NE(drawn.text.find(heading), std::string::npos) << heading << "\n" << drawn.text;
  for (const char* row : {"\n| 0 | ", "\n| 0.1 | "}) EXPECT_NE(drawn.text.find(row), std::string::npos) << row;
  EXPECT_EQ(drawn.text.find("pending"), std::string::npos) << drawn.text;
  // Every point's drift flag equals froth table's for the same point.
  const CommandOutput table = run_froth("table tiny-poly --db " + db + " --format json");
  ASSERT_EQ(table.code, 0) << table.text;
  const std::size_t flagged_by_froth = [&] {
    std::size_t n = 0;
    for (std::size_t at = table.text.find("\"replicas_drifting\": 1"); at != std::string::npos;
         at = table.text.find("\"replicas_drifting\": 1", at + 1))
      ++n;
    return n;
  }();
  std::size_t flagged_by_script = 0;
  for (std::size_t at = drawn.text.find(" drifting "); at != std::string::npos; at = drawn.text.find(" drifting ", at + 1))
    ++flagged_by_script;
  EXPECT_EQ(flagged_by_script, flagged_by_froth) << drawn.text << table.text;
  // The matching itself, on curves whose points drift: only the curve of the same spread and kind.
  const CommandOutput matched = run_command(
      python + "-c \"import sys; sys.path.insert(0, '" + analysis + "'); from polydispersity import drift_of; "
               "curves = [{'group_keys': {'particles.kind': 'sphere', 'particles.radius': '<absent>', "
               "'particles.radius.sd': sd, 'model.lj': None}, 'points': [{'x': 0.3, 'replicas_drifting': 1, "
               "'drift_relative_change': change}]} for sd, change in ((0.05, -0.2), (0.1, 0.3))]; "
               "case = {'particles': {'kind': 'sphere', 'phi': 0.3, 'radius': {'distribution': 'lognormal', "
               "'mean': 0.5, 'sd': 0.1}}, 'model': {'lj': None}}; "
               "assert drift_of(curves, case) == (1, 0.3), drift_of(curves, case); "
               "case['particles']['kind'] = 'bubble'; assert drift_of(curves, case) == (0, None); "
               "case['particles']['radius'] = 0.5; case['particles']['kind'] = 'sphere'; "
               "assert drift_of(curves, case) == (0, None)\"");
  EXPECT_EQ(matched.code, 0) << matched.text;
  const CommandOutput unknown = script("polydispersity.py", "--db " + db + " --campaign nope --table" + froth);
  EXPECT_NE(unknown.code, 0);
  EXPECT_NE(unknown.text.find("nope"), std::string::npos) << unknown.text;
}

TEST(Pictures, FrothPlotRunsTheScriptsByName) {
  const fs::path image = runs().root / "plot-series.png";
  const CommandOutput drawn = run_froth("plot series " + runs().bubbles.string() + " --out " + image.string());
  EXPECT_EQ(drawn.code, 0) << drawn.text;
  expect_image(image);
  const CommandOutput help = run_froth("plot snapshot --help");
  EXPECT_EQ(help.code, 0) << help.text;
  EXPECT_NE(help.text.find("--half-size"), std::string::npos) << help.text;  // the script's own help
  const CommandOutput unknown = run_froth("plot figure99");
  EXPECT_EQ(unknown.code, 2) << unknown.text;
  EXPECT_NE(unknown.text.find("figure10"), std::string::npos) << unknown.text;
  const CommandOutput listing = run_froth("plot --help");
  EXPECT_EQ(listing.code, 0);
  EXPECT_NE(listing.text.find("tradeoff"), std::string::npos) << listing.text;
}

TEST(Pictures, TopLevelHelpListsEachCommandOnOneLine) {
  const CommandOutput help = run_froth("--help");
  EXPECT_EQ(help.code, 0) << help.text;
  const std::size_t list = help.text.find("Subcommands:\n");
  ASSERT_NE(list, std::string::npos) << help.text;
  std::istringstream lines(help.text.substr(list + 13));
  std::vector<std::string> listed;
  for (std::string line; std::getline(lines, line) && !line.empty();) {
    // "  name   one line": a line that does not start with a name would continue a description.
    ASSERT_TRUE(line.size() > 3 && line.compare(0, 2, "  ") == 0 && line[2] != ' ') << "continued: '" << line << "'";
    listed.push_back(line.substr(2, line.find(' ', 2) - 2));
  }
  EXPECT_EQ(listed, (std::vector<std::string>{"run", "sweep", "status", "table", "query", "config", "analyze",
                                               "export", "plot"}));
  const CommandOutput analyze = run_froth("analyze --help");
  EXPECT_NE(analyze.text.find("ten Wolde-Frenkel"), std::string::npos) << "the long text stays in analyze --help";
}

}  // namespace
}  // namespace froth
