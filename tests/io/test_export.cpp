// `froth export`: the LAMMPS dump read back by stock LAMMPS, and the XDMF sidecar checked for the
// datasets it points at and opened with ParaView (tests/io/check_xdmf.py).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "engine/geometry/box.hpp"
#include "engine/io/h5md.hpp"
#include "tests/common/run_froth.hpp"

namespace froth {
namespace {

namespace fs = std::filesystem;
using testing::run_command;
using testing::run_froth;

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("froth_test_export_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

constexpr std::size_t particle_count = 9;
constexpr int frame_count = 4;

// What the trajectory holds per frame, kept to compare the exports with.
struct WrittenFrame {
  std::int64_t step = 0;
  Vec3 lengths;
  double tilt = 0;
  Positions positions, velocities;
  std::vector<Mat3> stress;
  std::vector<double> q6;
};

// A sheared box with a tilt that changes sign across the frames and particles everywhere in it.
std::vector<WrittenFrame> write_trajectory(const fs::path& dir) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  LeesEdwardsBox box(Vec3(6.0, 5.0, 4.0), 1.0);
  std::vector<double> radius(particle_count);
  std::vector<int> species(particle_count);
  for (std::size_t i = 0; i < particle_count; ++i) {
    radius[i] = 0.4 + 0.05 * static_cast<double>(i % 3);
    species[i] = static_cast<int>(i % 2);
  }
  H5mdWriter writer((dir / trajectory_file_name).string(), particle_count, radius, species, "test", false);
  std::vector<WrittenFrame> frames;
  for (int k = 0; k < frame_count; ++k) {
    box.set_strain(0.45 * k);  // offsets 0, 2.25, 4.5, 6.75: tilts 0, 2.25, -1.5, 0.75
    WrittenFrame f;
    f.step = 100 * k;
    f.lengths = box.lengths();
    f.tilt = box.tilt();
    for (std::size_t i = 0; i < particle_count; ++i) {
      f.positions.push_back(box.lengths().cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng))));
      f.velocities.push_back(Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5));
      Mat3 sigma;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) sigma(r, c) = 10 * r + c + 0.25 * k + 0.01 * static_cast<double>(i);
      f.stress.push_back(sigma);
      f.q6.push_back(0.3 + 0.01 * static_cast<double>(i) + 0.1 * k);
    }
    TrajectoryFrame frame;
    frame.step = f.step;
    frame.time = 0.45 * k;
    frame.strain = box.strain();
    frame.lees_edwards_offset = box.lees_edwards_offset();
    frame.box_lengths = f.lengths;
    frame.tilt = f.tilt;
    frame.positions = &f.positions;
    frame.velocities = &f.velocities;
    frame.particle_stress = &f.stress;
    frame.particle_observables = {{"q6", &f.q6}};
    writer.write_frame(frame);
    frames.push_back(std::move(f));
  }
  return frames;
}

struct DumpFrame {
  std::int64_t step = 0;
  double bounds[3][3] = {};
  std::vector<std::string> columns;
  std::map<int, std::vector<double>> atoms;  // id -> the columns after id
};

std::vector<DumpFrame> read_dump(const fs::path& path) {
  std::ifstream in(path);
  std::vector<DumpFrame> frames;
  std::string line;
  while (std::getline(in, line)) {
    if (line != "ITEM: TIMESTEP") continue;
    DumpFrame f;
    in >> f.step;
    std::size_t n = 0;
    std::getline(in >> std::ws, line);  // ITEM: NUMBER OF ATOMS
    in >> n;
    std::getline(in >> std::ws, line);  // ITEM: BOX BOUNDS ...
    EXPECT_EQ(line, "ITEM: BOX BOUNDS xy xz yz pp pp pp");
    for (auto& row : f.bounds) in >> row[0] >> row[1] >> row[2];
    std::getline(in >> std::ws, line);
    std::istringstream header(line.substr(std::string("ITEM: ATOMS ").size()));
    for (std::string column; header >> column;) f.columns.push_back(column);
    for (std::size_t i = 0; i < n; ++i) {
      std::getline(in >> std::ws, line);
      std::istringstream row(line);
      int id = 0;
      row >> id;
      std::vector<double> values;
      for (std::string word; row >> word;) values.push_back(std::stod(word));
      f.atoms[id] = values;
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

// x minus the tilt's share at y, as a fraction of Lx: [0, 1) inside the tilted cell.
double tilted_fraction(double x, double y, const WrittenFrame& f) { return (x - f.tilt * y / f.lengths.y()) / f.lengths.x(); }

TEST(Export, LammpsDumpHoldsEveryFrameInItsTiltedCell) {
  const fs::path dir = fresh_directory("dump");
  const std::vector<WrittenFrame> written = write_trajectory(dir);
  const auto exported = run_froth("export " + dir.string() + " --format lammps-dump");
  ASSERT_EQ(exported.code, 0) << exported.text;
  const std::vector<DumpFrame> dump = read_dump(dir / "trajectory.lammpstrj");
  ASSERT_EQ(dump.size(), static_cast<std::size_t>(frame_count));
  const std::vector<std::string> columns{"type", "x", "y", "z", "radius", "vx", "vy", "vz",
                                         "stress_xx", "stress_xy", "stress_xz", "stress_yx", "stress_yy",
                                         "stress_yz", "stress_zx", "stress_zy", "stress_zz", "q6"};
  for (int k = 0; k < frame_count; ++k) {
    const DumpFrame& d = dump[static_cast<std::size_t>(k)];
    const WrittenFrame& w = written[static_cast<std::size_t>(k)];
    EXPECT_EQ(d.step, w.step);
    EXPECT_EQ(std::vector<std::string>(d.columns.begin() + 1, d.columns.end()), columns);
    EXPECT_EQ(d.columns.front(), "id");
    // LAMMPS' bounding box of the tilted cell: x from min(0, xy) to Lx + max(0, xy).
    EXPECT_NEAR(d.bounds[0][0], std::min(0.0, w.tilt), 1e-8);
    EXPECT_NEAR(d.bounds[0][1], w.lengths.x() + std::max(0.0, w.tilt), 1e-8);
    EXPECT_NEAR(d.bounds[0][2], w.tilt, 1e-8);
    EXPECT_NEAR(d.bounds[1][1], w.lengths.y(), 1e-8);
    EXPECT_NEAR(d.bounds[2][1], w.lengths.z(), 1e-8);
    ASSERT_EQ(d.atoms.size(), particle_count);
    for (std::size_t i = 0; i < particle_count; ++i) {
      const std::vector<double>& a = d.atoms.at(static_cast<int>(i) + 1);
      ASSERT_EQ(a.size(), columns.size());
      EXPECT_EQ(a[0], static_cast<double>(i % 2 + 1));  // type = species + 1
      const Vec3& r = w.positions[i];
      // The same point of the periodic system: x moved by a whole number of Lx, into the cell.
      const double shift = (a[1] - r.x()) / w.lengths.x();
      EXPECT_NEAR(shift, std::round(shift), 1e-6) << "frame " << k << " particle " << i;
      const double fraction = tilted_fraction(a[1], a[2], w);
      EXPECT_GE(fraction, -1e-7);
      EXPECT_LT(fraction, 1 + 1e-7);
      EXPECT_NEAR(a[2], r.y(), 1e-6);
      EXPECT_NEAR(a[3], r.z(), 1e-6);
      EXPECT_NEAR(a[4], 0.4 + 0.05 * static_cast<double>(i % 3), 1e-9);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[5 + static_cast<std::size_t>(c)], w.velocities[i][c], 1e-6);
      for (int c = 0; c < 9; ++c)
        EXPECT_NEAR(a[8 + static_cast<std::size_t>(c)], w.stress[i](c / 3, c % 3), 1e-5) << "stress " << c;
      EXPECT_NEAR(a[17], w.q6[i], 1e-6);
    }
  }
  fs::remove_all(dir);
}

// Stock LAMMPS reads every frame with rerun (read_dump underneath, box from the file) and writes what
// it holds; positions, velocities and tilts must come back within print precision. (read_dump reads
// no type or radius column: LAMMPS gives every added atom type 1.)
TEST(Export, StockLammpsReadsTheDumpBack) {
  ASSERT_EQ(run_command("command -v lmp").code, 0)
      << "lmp (Debian package lammps) is not installed: run scripts/setup.sh";
  const fs::path dir = fresh_directory("lammps");
  const std::vector<WrittenFrame> written = write_trajectory(dir);
  ASSERT_EQ(run_froth("export " + dir.string() + " --format lammps-dump").code, 0);
  const fs::path input = dir / "in.reread";
  std::ofstream(input) << "units lj\n"
                          "atom_style sphere\n"
                          "region cell prism 0 6 0 5 0 4 0 0 0\n"
                          "create_box 2 cell\n"
                          "pair_style zero 1.0\n"
                          "pair_coeff * *\n"
                          "dump back all custom 1 "
                       << (dir / "back.lammpstrj").string()
                       << " id type x y z vx vy vz\n"
                          "dump_modify back sort id format float %.12g\n"
                          "rerun "
                       << (dir / "trajectory.lammpstrj").string()
                       << " dump x y z vx vy vz box yes purge yes replace no add keep\n";
  const auto lammps = run_command("cd " + dir.string() + " && lmp -in in.reread -log none -screen none -echo none");
  ASSERT_EQ(lammps.code, 0) << lammps.text;
  const std::vector<DumpFrame> ours = read_dump(dir / "trajectory.lammpstrj");
  const std::vector<DumpFrame> theirs = read_dump(dir / "back.lammpstrj");
  ASSERT_EQ(theirs.size(), ours.size());
  for (std::size_t k = 0; k < ours.size(); ++k) {
    EXPECT_EQ(theirs[k].step, ours[k].step);
    EXPECT_NEAR(theirs[k].bounds[0][2], written[k].tilt, 1e-8) << "xy tilt of frame " << k;
    ASSERT_EQ(theirs[k].atoms.size(), particle_count);
    for (const auto& [id, values] : ours[k].atoms) {
      const std::vector<double>& back = theirs[k].atoms.at(id);
      // %.9g of numbers below 10: 1e-8 absolute; LAMMPS must not have remapped anything.
      for (int c = 1; c <= 3; ++c) EXPECT_NEAR(back[static_cast<std::size_t>(c)], values[static_cast<std::size_t>(c)], 2e-8);
      for (int c = 4; c <= 6; ++c)
        EXPECT_NEAR(back[static_cast<std::size_t>(c)], values[static_cast<std::size_t>(c) + 1], 2e-8) << "velocity";
    }
  }
  fs::remove_all(dir);
}

TEST(Export, RefusesWhatItCannotExport) {
  const fs::path dir = fresh_directory("refuse");
  const auto missing = run_froth("export " + (dir / "nothing").string() + " --format lammps-dump");
  EXPECT_EQ(missing.code, 2) << missing.text;
  EXPECT_NE(missing.text.find("no trajectory file"), std::string::npos) << missing.text;
  const auto format = run_froth("export " + dir.string() + " --format pdb");
  EXPECT_EQ(format.code, 2) << format.text;
  {
    H5mdOptions open_box;
    open_box.periodic = false;
    H5mdWriter writer((dir / trajectory_file_name).string(), 1, {0.5}, {0}, "test", false, open_box);
    const Positions one{Vec3::Zero()};
    TrajectoryFrame frame;
    frame.box_lengths = Vec3(1, 1, 1);
    frame.positions = &one;
    writer.write_frame(frame);
  }
  const auto open = run_froth("export " + dir.string() + " --format lammps-dump");
  EXPECT_EQ(open.code, 2) << open.text;
  EXPECT_NE(open.text.find("open box"), std::string::npos) << open.text;
  EXPECT_FALSE(fs::exists(dir / "trajectory.lammpstrj"));
  fs::remove_all(dir);
}

TEST(Export, XdmfSidecarPointsAtDatasetsParaViewOpens) {
  const fs::path dir = fresh_directory("xdmf");
  const std::vector<WrittenFrame> written = write_trajectory(dir);
  const auto exported = run_froth("export " + dir.string() + " --format xdmf");
  ASSERT_EQ(exported.code, 0) << exported.text;
  const std::string check = "/usr/bin/python3 " FROTH_SOURCE_DIR "/tests/io/check_xdmf.py " +
                            (dir / "trajectory.xdmf").string() + " " + std::to_string(frame_count) + " " +
                            std::to_string(particle_count);
  const auto checked = run_command(check);
  EXPECT_EQ(checked.code, 0) << checked.text;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace froth
