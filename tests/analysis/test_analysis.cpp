#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <sys/wait.h>

#include "db/database.hpp"
#include "db/store.hpp"
#include "engine/io/h5md.hpp"
#include "engine/observables/structure.hpp"
#include "engine/observables/trajectory_analysis.hpp"
#include "tests/common/run_froth.hpp"
#include "tests/common/scratch_dir.hpp"

namespace froth {
namespace {

namespace fs = std::filesystem;

// a = 0.7, not 1/2, so a slip between radius and diameter shows.
constexpr double radius = 0.7;
constexpr double diameter = 2 * radius;
constexpr double phi = 0.5;
constexpr int cells = 6;
constexpr int particle_count = 4 * cells * cells * cells;

double fcc_cell() { return std::cbrt(4 * (4.0 / 3.0) * M_PI * radius * radius * radius / phi); }
double box_edge() { return cells * fcc_cell(); }

Positions fcc_positions() {
  const std::array<Vec3, 4> basis{Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  Positions positions;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const Vec3& b : basis) positions.push_back(fcc_cell() * (Vec3(i, j, k) + b));
  return positions;
}

Positions random_positions(std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> uniform(0, box_edge());
  Positions positions(particle_count);
  for (Vec3& x : positions) x = Vec3(uniform(engine), uniform(engine), uniform(engine));
  return positions;
}

// Per process (parallel ctest runs never share one), removed when the test binary exits.
fs::path scratch(const std::string& name) {
  static const froth::testing::ScratchDir root("froth_test_analysis_", "all");
  const fs::path dir = root.dir / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Offsets of the two frames: 0 for the lattice (a lattice is one only without a shift), and an
// arbitrary one for the gas, so the box read back must carry it.
constexpr double gas_offset = 2.345;

// DIR/trajectory.h5md with frame 0 a perfect FCC lattice (step 0) and frame 1 an ideal gas (step 500).
fs::path write_lattice_and_gas(const std::string& name) {
  const fs::path dir = scratch(name);
  H5mdWriter writer((dir / "trajectory.h5md").string(), particle_count, std::vector<double>(particle_count, radius),
                    std::vector<int>(particle_count, 0), "test", false);
  const Positions lattice = fcc_positions();
  const Positions gas = random_positions(7);
  TrajectoryFrame frame;
  frame.box_lengths = Vec3::Constant(box_edge());
  frame.positions = &lattice;
  writer.write_frame(frame);
  frame.step = 500;
  frame.time = 0.25;
  frame.strain = 0.75;
  frame.lees_edwards_offset = gas_offset;
  frame.tilt = gas_offset;
  frame.positions = &gas;
  writer.write_frame(frame);
  return dir;
}

// Runs `command` through the shell; returns its exit code and leaves stdout+stderr in `output`.
int run(const std::string& command, std::string& output) {
  froth::testing::CommandOutput result = froth::testing::run_command(command);
  output = std::move(result.text);
  return result.code;
}

bool python_has(const std::string& modules) {
  std::string output;
  return run("/usr/bin/python3 -c 'import " + modules + "'", output) == 0;
}

TEST(TrajectoryAnalysis, ReadsTheFrameAsWritten) {
  const fs::path file = write_lattice_and_gas("read") / "trajectory.h5md";
  EXPECT_EQ(trajectory_frame_count(file.string()), 2u);
  const TrajectorySnapshot gas = read_trajectory_frame(file.string(), 1);
  EXPECT_EQ(gas.step, 500);
  EXPECT_DOUBLE_EQ(gas.time, 0.25);
  EXPECT_DOUBLE_EQ(gas.strain, 0.75);
  EXPECT_DOUBLE_EQ(gas.diameter, diameter);
  EXPECT_DOUBLE_EQ(gas.box_lengths.y(), box_edge());
  ASSERT_EQ(gas.positions.size(), static_cast<std::size_t>(particle_count));
  const Positions expected = random_positions(7);
  EXPECT_NEAR(gas.positions[17].z(), expected[17].z(), 1e-6 * box_edge());  // stored as float32
  EXPECT_NEAR(snapshot_box(gas).lees_edwards_offset(), gas_offset, 1e-12);
  EXPECT_THROW(read_trajectory_frame(file.string(), 2), std::out_of_range);
}

TEST(TrajectoryAnalysis, FccLatticeIsCrystallineAndGasIsNot) {
  const fs::path file = write_lattice_and_gas("measures") / "trajectory.h5md";
  const FrameStructure lattice = analyze_snapshot(read_trajectory_frame(file.string(), 0));
  EXPECT_NEAR(lattice.q6_mean, 0.5745, 5e-4);
  EXPECT_DOUBLE_EQ(lattice.crystalline_fraction, 1.0);
  // Every particle has its 12 nearest neighbours within 1.5 d and no more.
  const double density = particle_count / std::pow(box_edge(), 3);
  const double ideal_count = density * (4.0 / 3.0) * M_PI * std::pow(1.5 * diameter, 3);
  EXPECT_NEAR(lattice.g_eta_mean, 12 / ideal_count, 1e-9);
  EXPECT_NEAR(lattice.g_eta_std, 0, 1e-9);
  // The first peak of g(r) sits at the nearest-neighbour distance, within one bin (d / 50).
  EXPECT_NEAR(lattice.gr_peak_r, fcc_cell() / std::sqrt(2.0), diameter / 50);

  const TrajectorySnapshot gas_snapshot = read_trajectory_frame(file.string(), 1);
  const FrameStructure gas = analyze_snapshot(gas_snapshot);
  EXPECT_LT(gas.crystalline_fraction, 0.02);
  EXPECT_LT(gas.q6_mean, 0.45);
  EXPECT_NEAR(gas.g_eta_mean, 1.0, 0.06);
  EXPECT_GT(gas.g_eta_std, 0.1);
  // The same numbers as the structure functions on the box with the stored offset.
  LeesEdwardsBox box(Vec3::Constant(box_edge()), 1.0);
  box.set_strain(gas_offset / box_edge());
  const StructureSummary direct = summarize_structure(gas_snapshot.positions, box, diameter);
  EXPECT_DOUBLE_EQ(gas.q6_mean, direct.mean_q6);
  EXPECT_DOUBLE_EQ(gas.crystalline_fraction, direct.crystalline_fraction);
  EXPECT_DOUBLE_EQ(gas.g_eta_mean, direct.mean_correlation);
}

// Mixed radii (issue 17): the frame carries particles/all/radius, d is twice their mean, and the
// measures use the pair-scaled neighbour ranges.
TEST(TrajectoryAnalysis, MixedRadiiAreReadAndUsed) {
  const fs::path dir = scratch("mixed");
  std::vector<double> radii(particle_count);
  for (int i = 0; i < particle_count; ++i) radii[i] = i % 2 == 0 ? 0.5 : 0.9;
  H5mdWriter writer((dir / "trajectory.h5md").string(), particle_count, radii, std::vector<int>(particle_count, 1),
                    "test", false);
  const Positions gas = random_positions(9);
  TrajectoryFrame frame;
  frame.box_lengths = Vec3::Constant(box_edge());
  frame.positions = &gas;
  writer.write_frame(frame);
  writer.flush();
  const TrajectorySnapshot snapshot = read_trajectory_frame((dir / "trajectory.h5md").string(), 0);
  EXPECT_EQ(snapshot.radii, radii);
  EXPECT_NEAR(snapshot.diameter, 1.4, 1e-12);
  const FrameStructure measured = analyze_snapshot(snapshot);
  const StructureSummary direct = summarize_structure(snapshot.positions, snapshot_box(snapshot), radii);
  EXPECT_EQ(measured.q6_mean, direct.mean_q6);
  EXPECT_EQ(measured.g_eta_mean, direct.mean_correlation);
  EXPECT_EQ(measured.crystalline_fraction, direct.crystalline_fraction);
  EXPECT_NE(measured.q6_mean, summarize_structure(snapshot.positions, snapshot_box(snapshot), 1.4).mean_q6);
}

TEST(AnalyzeCommand, PrintsWritesAndH5pyReadsTheObservables) {
  const fs::path dir = write_lattice_and_gas("cli");
  std::string output;
  ASSERT_EQ(run(std::string(FROTH_BINARY) + " analyze " + dir.string() + " --all --write", output), 0) << output;
  EXPECT_NE(output.find("0.574"), std::string::npos) << output;
  // Writing again replaces the elements rather than failing on existing ones.
  ASSERT_EQ(run(std::string(FROTH_BINARY) + " analyze " + dir.string() + " --all --write", output), 0) << output;
  // The sidecar is refreshed with the new per-particle fields, so ParaView shows them.
  std::ifstream sidecar(dir / "trajectory.xdmf");
  const std::string xdmf((std::istreambuf_iterator<char>(sidecar)), std::istreambuf_iterator<char>());
  EXPECT_NE(xdmf.find("trajectory.h5md:/observables/g_eta/value"), std::string::npos) << xdmf.substr(0, 2000);
  EXPECT_NE(xdmf.find("trajectory.h5md:/observables/q6/value"), std::string::npos);
  ASSERT_TRUE(python_has("h5py, numpy")) << "/usr/bin/python3 lacks h5py or numpy: run scripts/setup.sh";
  const fs::path script = dir / "check.py";
  std::ofstream(script) << R"(import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
o = f["observables"]
assert list(o["q6_mean"]["step"][()]) == [0, 500], o["q6_mean"]["step"][()]
assert np.allclose(o["q6_mean"]["time"][()], [0, 0.25])
q6 = o["q6_mean"]["value"][()]
assert abs(q6[0] - 0.5745) < 5e-4 and q6[1] < 0.45, q6
assert list(o["crystalline_fraction"]["value"][()]) [0] == 1.0
assert o["q6"]["value"].shape == (2, int(sys.argv[2])), o["q6"]["value"].shape
assert o["g_eta_mean"]["value"].shape == (2,)
g_eta = o["g_eta"]["value"][()].astype(float)
assert g_eta.shape == (2, int(sys.argv[2])), g_eta.shape
assert np.allclose(g_eta.mean(axis=1), o["g_eta_mean"]["value"][()], rtol=1e-6), (g_eta.mean(axis=1), o["g_eta_mean"]["value"][()])
assert np.allclose(g_eta.std(axis=1), o["g_eta_std"]["value"][()], rtol=1e-5)
assert f["particles/all/position/value"].shape[0] == 2
print("ok")
)";
  EXPECT_EQ(run("/usr/bin/python3 " + script.string() + " " + (dir / "trajectory.h5md").string() + " " +
                    std::to_string(particle_count), output),
            0)
      << output;
}

TEST(AnalyzeCommand, OneFrameAndBadInputExitTwo) {
  const fs::path dir = write_lattice_and_gas("bad");
  std::string output;
  EXPECT_EQ(run(std::string(FROTH_BINARY) + " analyze " + dir.string() + " --frame 0", output), 0) << output;
  EXPECT_NE(output.find("0.574"), std::string::npos) << output;
  EXPECT_EQ(output.find(" 500 "), std::string::npos) << "only frame 0 was asked for:\n" << output;
  EXPECT_EQ(run(std::string(FROTH_BINARY) + " analyze " + dir.string() + " --frame 2", output), 2) << output;
  EXPECT_EQ(run(std::string(FROTH_BINARY) + " analyze " + (dir / "missing").string(), output), 2) << output;
  EXPECT_NE(output.find("no trajectory file"), std::string::npos) << output;
  // A trajectory opened but never given a frame.
  const fs::path empty = scratch("empty");
  { H5mdWriter writer((empty / "trajectory.h5md").string(), 1, {radius}, {0}, "test", false); }
  EXPECT_EQ(run(std::string(FROTH_BINARY) + " analyze " + empty.string(), output), 2) << output;
  EXPECT_NE(output.find("no frames"), std::string::npos) << output;
}

TEST(TrajectoryAnalysis, PartialWritesFillTheirFramesAndKeepEarlierOnes) {
  const fs::path file = write_lattice_and_gas("partial") / "trajectory.h5md";
  const FrameStructure lattice = analyze_snapshot(read_trajectory_frame(file.string(), 0));
  const FrameStructure gas = analyze_snapshot(read_trajectory_frame(file.string(), 1));
  write_structure_observables(file.string(), {gas});
  if (python_has("h5py, numpy")) {
    std::string output;
    EXPECT_EQ(run("/usr/bin/python3 -c 'import h5py, numpy as np; o = h5py.File(\"" + file.string() +
                      "\")[\"observables/q6_mean\"]; v = o[\"value\"][()]; "
                      "assert list(o[\"step\"][()]) == [0, 500] and np.isnan(v[0]) and abs(v[1] - " +
                      std::to_string(gas.q6_mean) + ") < 1e-5, v'",
                  output),
              0)
        << output;
  }
  write_structure_observables(file.string(), {lattice});
  EXPECT_THROW(write_structure_observables(file.string(), {}), std::invalid_argument);
  FrameStructure stranger = gas;
  stranger.step = 501;  // not the step of frame 1
  EXPECT_THROW(write_structure_observables(file.string(), {stranger}), std::invalid_argument);
  ASSERT_TRUE(python_has("h5py, numpy")) << "/usr/bin/python3 lacks h5py or numpy: scripts/setup.sh installs them";
  std::string output;
  EXPECT_EQ(run("/usr/bin/python3 -c 'import h5py; o = h5py.File(\"" + file.string() +
                    "\")[\"observables\"]; v = o[\"q6_mean\"][\"value\"][()]; c = o[\"crystalline_fraction\"][\"value\"][()]; "
                    "assert abs(v[0] - 0.5745) < 5e-4 and abs(v[1] - " + std::to_string(gas.q6_mean) +
                    ") < 1e-5 and c[0] == 1, (v, c)'",
                output),
            0)
      << output;
}

TEST(Figure10Script, DrawsAPngFromADatabase) {
  ASSERT_TRUE(python_has("matplotlib, numpy")) << "/usr/bin/python3 lacks matplotlib or numpy: scripts/setup.sh installs them";
  const fs::path dir = scratch("figure10");
  const std::string db_path = (dir / "tiny.db").string();
  {
    const db::Database database(db_path, db::OpenMode::read_write);
    const std::int64_t campaign =
        db::record_campaign(database, {"tiny", "two curves", db::Json::object(), "particles.phi"}, {});
    std::vector<db::Curve> curves(2);
    for (int c = 0; c < 2; ++c) {
      curves[c].index = c;
      curves[c].label = c == 0 ? "bubble" : "sphere";
      curves[c].group_keys = {{"particles.kind", curves[c].label}, {"model.preset", "corrected"}};
      if (c == 0) curves[c].group_keys.update({{"model.lj.epsilon", 0.008}, {"model.lj.sigma", 0.9}});
      for (double x : {0.1, 0.2, 0.3}) {
        db::CurvePoint point;
        point.x = x;
        point.eta_r = 1 + (2 + c) * x + 3 * x * x;
        point.eta_r_stderr = 0.01;
        point.replicas_done = point.replicas = 1;
        curves[c].points.push_back(point);
      }
      curves[c].fit = db::QuadraticFit{2.0 + c, 3.0, 0.0, true, 3};
    }
    db::store_curves(database, campaign, curves);
  }
  const std::string out = (dir / "fig10.png").string();
  std::string output;
  ASSERT_EQ(run("/usr/bin/python3 " + std::string(FROTH_SOURCE_DIR) + "/analysis/figure10.py --db " + db_path +
                    " --campaign tiny --out " + out,
                output),
            0)
      << output;
  // The paper's two panels: a, the bubbles per LJ pair; b, the chosen bubble pair against the spheres.
  EXPECT_NE(output.find("2 curves from stored curves in 1 x 2 panels"), std::string::npos) << output;
  ASSERT_TRUE(fs::exists(out));
  EXPECT_GT(fs::file_size(out), 1000u);
  EXPECT_NE(run("/usr/bin/python3 " + std::string(FROTH_SOURCE_DIR) + "/analysis/figure10.py --db " + db_path +
                    " --campaign nosuch --out " + out,
                output),
            0);
}

}  // namespace
}  // namespace froth
