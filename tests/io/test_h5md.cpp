#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "engine/geometry/box.hpp"
#include "engine/io/h5md.hpp"
#include "engine/io/hdf5_util.hpp"
#include "engine/scenes/run_files.hpp"

namespace froth {
namespace {

namespace fs = std::filesystem;

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("froth_test_io_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool python_has(const std::string& modules) {
  return std::system(("/usr/bin/python3 -c 'import " + modules + "' >/dev/null 2>&1").c_str()) == 0;
}

nlohmann::json to_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json to_json(const Mat3& m) {
  return {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
}

// A small sheared system whose particles cross every boundary, so image and lees_edwards_shift are
// exercised; `unwrapped` is the truth the file's unwrapping recipe must reproduce.
struct MovingSystem {
  static constexpr std::size_t count = 7;
  LeesEdwardsBox box{Vec3(6.0, 5.0, 4.0), 1.3};
  Positions positions, velocities, unwrapped;
  std::vector<Eigen::Vector3i> images = std::vector<Eigen::Vector3i>(count, Eigen::Vector3i::Zero());
  std::vector<double> shifts = std::vector<double>(count, 0.0);
  std::vector<Mat3> particle_stress = std::vector<Mat3>(count, Mat3::Identity());
  std::vector<double> q6 = std::vector<double>(count);
  std::mt19937 rng{12345};

  MovingSystem() {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (std::size_t i = 0; i < count; ++i) {
      positions.push_back(box.lengths().cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng))));
      velocities.push_back(Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5) * 9.0);
    }
    unwrapped = positions;
  }

  void advance(double dt) {
    box.advance(dt);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (std::size_t i = 0; i < count; ++i) {
      positions[i] += velocities[i] * dt;
      unwrapped[i] += velocities[i] * dt;
      box.wrap(positions[i], images[i], shifts[i]);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) particle_stress[i](r, c) = 10 * r + c + unit(rng);
      q6[i] = 0.5 + 0.1 * unit(rng);
    }
  }

  TrajectoryFrame frame(std::int64_t step, double time) const {
    TrajectoryFrame f;
    f.step = step;
    f.time = time;
    f.strain = box.strain();
    f.lees_edwards_offset = box.lees_edwards_offset();
    f.box_lengths = box.lengths();
    f.tilt = box.tilt();
    f.positions = &positions;
    f.velocities = &velocities;
    f.images = &images;
    f.lees_edwards_shift = &shifts;
    f.stress << 1.5 * time, 2.0 + time, 3, 4, 5, 6, 7, 8, 9 - time;  // distinct entries expose transposes
    f.eta_r = 1.0 + time;
    f.eta_r_parts = {{"solvent", 1.0}, {"lubrication", 0.25 * time}, {"lj", 0.75 * time}};
    f.particle_stress = &particle_stress;
    f.scalar_observables = {{"q6_mean", 0.1 * time}};
    f.particle_observables = {{"q6", &q6}};
    return f;
  }

  nlohmann::json expected(const TrajectoryFrame& f) const {
    nlohmann::json frame{{"step", f.step},   {"time", f.time},         {"strain", f.strain},
                         {"eta_r", f.eta_r}, {"stress", to_json(f.stress)},
                         {"lees_edwards_offset", f.lees_edwards_offset}, {"tilt", f.tilt},
                         {"box_lengths", to_json(f.box_lengths)}};
    for (const auto& [name, value] : f.eta_r_parts) frame["eta_r_parts"].push_back({name, value});  // keeps order
    frame["q6_mean"] = f.scalar_observables.front().second;
    for (std::size_t i = 0; i < count; ++i) {
      frame["position"].push_back(to_json(positions[i]));
      frame["unwrapped"].push_back(to_json(unwrapped[i]));
      frame["velocity"].push_back(to_json(velocities[i]));
      frame["image"].push_back({images[i].x(), images[i].y(), images[i].z()});
      frame["lees_edwards_shift"].push_back(shifts[i]);
      frame["particle_stress"].push_back(to_json(particle_stress[i]));
      frame["q6"].push_back(q6[i]);
    }
    return frame;
  }
};

const std::vector<double> radii(MovingSystem::count, 0.7);
const std::vector<int> species{0, 1, 0, 1, 0, 1, 1};

TEST(H5md, FileMatchesTheLayoutCheckedByPython) {
  // The check needs both: a fresh machine without them fails here, saying so, instead of skipping.
  ASSERT_TRUE(python_has("h5py, numpy, MDAnalysis"))
      << "/usr/bin/python3 lacks h5py, numpy or MDAnalysis: run scripts/setup.sh (python3-h5py, python3-mdanalysis)";
  const fs::path dir = fresh_directory("layout");
  const std::string path = (dir / "trajectory.h5md").string();
  MovingSystem system;
  nlohmann::json expected{{"count", MovingSystem::count}, {"creator_version", "froth test (abc123)"},
                          {"radius", radii}, {"species", species}};
  {
    H5mdWriter writer(path, MovingSystem::count, radii, species, "froth test (abc123)", false);
    for (int frame = 0; frame < 6; ++frame) {
      const TrajectoryFrame f = system.frame(100 * frame, 0.5 * frame);
      writer.write_frame(f);
      expected["frames"].push_back(system.expected(f));
      for (int substep = 0; substep < 4; ++substep) system.advance(0.125);
    }
    writer.flush();
    EXPECT_EQ(writer.frame_count(), 6u);
  }
  const fs::path expected_path = dir / "expected.json";
  std::ofstream(expected_path) << expected.dump();
  const std::string command = "/usr/bin/python3 " FROTH_SOURCE_DIR "/tests/io/check_h5md.py " + path + " " +
                              expected_path.string();
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  fs::remove_all(dir);
}

std::vector<std::int64_t> steps_of(const std::string& path, const std::string& element) {
  const hdf5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path);
  const hdf5::Dataset dataset = hdf5::open_dataset(file.id(), element + "/step");
  std::vector<std::int64_t> steps(hdf5::dataset_dims(dataset.id())[0]);
  hdf5::read_dataset(dataset.id(), H5T_NATIVE_INT64, steps.data());
  const hdf5::Dataset value = hdf5::open_dataset(file.id(), element + "/value");
  EXPECT_EQ(hdf5::dataset_dims(value.id())[0], steps.size()) << element;
  return steps;
}

std::vector<double> strains_of(const std::string& path) {
  const hdf5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path);
  const hdf5::Dataset dataset = hdf5::open_dataset(file.id(), "observables/strain/value");
  std::vector<double> strains(hdf5::dataset_dims(dataset.id())[0]);
  hdf5::read_dataset(dataset.id(), H5T_NATIVE_DOUBLE, strains.data());
  return strains;
}

TEST(H5md, AppendingAfterARestartDropsFramesFromTheResumedStepOn) {
  const fs::path dir = fresh_directory("append");
  const std::string path = (dir / "trajectory.h5md").string();
  MovingSystem system;
  {
    H5mdWriter writer(path, MovingSystem::count, radii, species, "v", false);
    for (int frame = 0; frame < 5; ++frame) {
      system.box.set_strain(0.1 * frame);
      writer.write_frame(system.frame(10 * frame, frame));
    }
  }
  // The run resumes from a checkpoint at step 20: frames 20, 30, 40 were written after it.
  {
    H5mdWriter writer(path, MovingSystem::count, radii, species, "v", true);
    EXPECT_EQ(writer.frame_count(), 5u);
    system.box.set_strain(7.0);
    writer.write_frame(system.frame(20, 2));
    EXPECT_EQ(writer.frame_count(), 3u);
    system.box.set_strain(8.0);
    writer.write_frame(system.frame(25, 2.5));
    EXPECT_EQ(writer.frame_count(), 4u);
  }
  const std::vector<std::int64_t> expected_steps{0, 10, 20, 25};
  for (const char* element : {"particles/all/position", "particles/all/velocity", "particles/all/image",
                              "particles/all/lees_edwards_shift", "particles/all/box/edges", "observables/strain",
                              "observables/stress", "observables/eta_r_parts", "observables/particle_stress",
                              "observables/q6", "observables/q6_mean"})
    EXPECT_EQ(steps_of(path, element), expected_steps) << element;
  const std::vector<double> strains = strains_of(path);
  ASSERT_EQ(strains.size(), 4u);
  EXPECT_EQ(strains[1], 0.1);
  EXPECT_EQ(strains[2], 7.0);
  EXPECT_EQ(strains[3], 8.0);
  fs::remove_all(dir);
}

// Frames 0 .. count - 1 (step = time = the frame's index) into a new trajectory at `path`.
void write_new_trajectory(const std::string& path, MovingSystem& system, int count) {
  H5mdWriter writer(path, MovingSystem::count, radii, species, "v", false);
  for (int frame = 0; frame < count; ++frame) writer.write_frame(system.frame(frame, frame));
}

// Appending to `path` sets the file aside (kept for inspection) and starts a new trajectory, whose
// first frame is then the only one.
void expect_set_aside_and_started_again(const std::string& path, MovingSystem& system) {
  {
    H5mdWriter writer(path, MovingSystem::count, radii, species, "v", true);
    ASSERT_TRUE(writer.set_aside_path().has_value());
    EXPECT_TRUE(fs::exists(*writer.set_aside_path()));
    writer.write_frame(system.frame(2, 2));
  }
  EXPECT_EQ(steps_of(path, "particles/all/position"), std::vector<std::int64_t>{2});
}

TEST(H5md, AppendingToAMissingFileCreatesIt) {
  const fs::path dir = fresh_directory("append_missing");
  const std::string path = (dir / "trajectory.h5md").string();
  MovingSystem system;
  {
    H5mdWriter writer(path, MovingSystem::count, radii, species, "v", true);
    writer.write_frame(system.frame(3, 0.3));
  }
  EXPECT_EQ(steps_of(path, "particles/all/position"), std::vector<std::int64_t>{3});
  fs::remove_all(dir);
}

TEST(H5md, AppendingToAnUnreadableFileSetsItAsideAndStartsAgain) {
  const fs::path dir = fresh_directory("append_unreadable");
  const std::string path = (dir / "trajectory.h5md").string();
  MovingSystem system;
  write_new_trajectory(path, system, 3);
  fs::resize_file(path, fs::file_size(path) / 2);  // as if killed while writing
  expect_set_aside_and_started_again(path, system);
  H5mdWriter healthy(path, MovingSystem::count, radii, species, "v", true);
  EXPECT_FALSE(healthy.set_aside_path().has_value());
  fs::remove_all(dir);
}

// A run killed between the appends of one frame (step, then time, then value): the element's step
// dataset is one longer than its value. Resuming keeps the whole frames and writes the torn one again.
TEST(H5md, AppendingAfterAFrameTornBetweenItsDatasetsKeepsTheWholeFrames) {
  const fs::path dir = fresh_directory("append_torn");
  const std::string path = (dir / "trajectory.h5md").string();
  MovingSystem system;
  write_new_trajectory(path, system, 3);
  {  // the torn frame: step 3 appended to the position's step dataset only
    const hdf5::File file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "open " + path);
    const hdf5::Dataset step = hdf5::open_dataset(file.id(), "particles/all/position/step");
    const hsize_t four = 4;
    ASSERT_GE(H5Dset_extent(step.id(), &four), 0);
    const std::int64_t values[4] = {0, 1, 2, 3};
    ASSERT_GE(H5Dwrite(step.id(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), 0);
  }
  {
    H5mdWriter writer(path, MovingSystem::count, radii, species, "v", true);
    EXPECT_FALSE(writer.set_aside_path().has_value());  // the file is kept: nothing whole is lost
    EXPECT_EQ(writer.frame_count(), 3u);
    writer.write_frame(system.frame(3, 3));
  }
  for (const char* element : {"particles/all/position", "particles/all/velocity", "observables/strain"})
    EXPECT_EQ(steps_of(path, element), (std::vector<std::int64_t>{0, 1, 2, 3})) << element;  // and value alike
  fs::remove_all(dir);
}

// A file HDF5 opens but cannot read all of (here a dataset of an element is missing, as a torn
// metadata write can leave it): resuming sets it aside and starts again, instead of failing every
// later attempt.
TEST(H5md, AppendingToAFileWithAnUnreadableDatasetSetsItAside) {
  const fs::path dir = fresh_directory("append_unreadable_dataset");
  const std::string path = (dir / "trajectory.h5md").string();
  MovingSystem system;
  write_new_trajectory(path, system, 3);
  {
    const hdf5::File file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "open " + path);
    ASSERT_GE(H5Ldelete(file.id(), "particles/all/position/time", H5P_DEFAULT), 0);
  }
  expect_set_aside_and_started_again(path, system);
  fs::remove_all(dir);
}

TEST(H5md, AppendingWithAnotherParticleCountFails) {
  const fs::path dir = fresh_directory("append_count");
  const std::string path = (dir / "trajectory.h5md").string();
  { H5mdWriter writer(path, MovingSystem::count, radii, species, "v", false); }
  EXPECT_THROW(H5mdWriter(path, 3, {0.7, 0.7, 0.7}, {0, 0, 0}, "v", true), std::runtime_error);
  fs::remove_all(dir);
}

TEST(H5md, FramesMustKeepTheElementsOfTheFirstFrame) {
  const fs::path dir = fresh_directory("layout_fixed");
  const std::string path = (dir / "trajectory.h5md").string();
  MovingSystem system;
  H5mdWriter writer(path, MovingSystem::count, radii, species, "v", false);
  writer.write_frame(system.frame(0, 0));
  TrajectoryFrame without_stress = system.frame(1, 1);
  without_stress.particle_stress = nullptr;
  EXPECT_THROW(writer.write_frame(without_stress), std::invalid_argument);
  TrajectoryFrame extra = system.frame(2, 2);
  extra.scalar_observables.push_back({"crystalline_fraction", 0.1});
  EXPECT_THROW(writer.write_frame(extra), std::invalid_argument);
  TrajectoryFrame short_positions = system.frame(3, 3);
  const Positions two(2, Vec3::Zero());
  short_positions.positions = &two;
  EXPECT_THROW(writer.write_frame(short_positions), std::invalid_argument);
  TrajectoryFrame reordered = system.frame(4, 4);
  std::swap(reordered.eta_r_parts[0], reordered.eta_r_parts[1]);
  EXPECT_THROW(writer.write_frame(reordered), std::invalid_argument);
  TrajectoryFrame reserved = system.frame(4, 4);
  reserved.scalar_observables = {{"strain", 0.0}};
  EXPECT_THROW(writer.write_frame(reserved), std::invalid_argument);
  EXPECT_EQ(writer.frame_count(), 1u);
  fs::remove_all(dir);
}

bool has_attribute(hid_t file, const std::string& dataset, const char* name) {
  const hdf5::Dataset d = hdf5::open_dataset(file, dataset);
  return H5Aexists(d.id(), name) > 0;
}

// Files written before froth_unit carried H5MD `unit` attributes, which MDAnalysis refuses; a run
// resumed into one (append) moves every one of them to froth_unit.
TEST(H5md, AppendingToAFileWithUnitAttributesMovesThemToFrothUnit) {
  const fs::path dir = fresh_directory("old_units");
  const std::string path = (dir / trajectory_file_name).string();
  MovingSystem system;
  { H5mdWriter(path, MovingSystem::count, radii, species, "v", false).write_frame(system.frame(0, 0)); }
  const std::vector<std::string> datasets{"particles/all/position/value", "particles/all/position/time",
                                          "observables/stress/value", "particles/all/radius"};
  {
    const hdf5::File file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "open " + path);
    for (const std::string& name : datasets) {
      const hdf5::Dataset d = hdf5::open_dataset(file.id(), name);
      H5Adelete(d.id(), froth_unit_attribute);
      hdf5::write_string_attribute(d.id(), "unit", "old");
    }
    const hdf5::Group units = hdf5::open_group(file.id(), "h5md/modules/units");
    H5Adelete(units.id(), "system");
  }
  { H5mdWriter(path, MovingSystem::count, radii, species, "v", true).write_frame(system.frame(1, 1)); }
  const hdf5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path);
  for (const std::string& name : datasets) {
    EXPECT_FALSE(has_attribute(file.id(), name, "unit")) << name;
    const hdf5::Dataset d = hdf5::open_dataset(file.id(), name);
    EXPECT_EQ(hdf5::read_string_attribute(d.id(), froth_unit_attribute), "old") << name;
  }
  const hdf5::Group units = hdf5::open_group(file.id(), "h5md/modules/units");
  EXPECT_EQ(hdf5::read_string_attribute(units.id(), "system"), units_system);
  fs::remove_all(dir);
}

// A run folder from before the .h5md name: readers find its trajectory.h5, a resumed run renames it.
TEST(H5md, LegacyTrajectoryNameIsReadAndAdopted) {
  const fs::path dir = fresh_directory("legacy_name");
  EXPECT_EQ(existing_trajectory_path(dir.string()), (dir / "trajectory.h5md").string());
  std::ofstream(dir / "trajectory.h5") << "old";
  EXPECT_EQ(existing_trajectory_path(dir.string()), (dir / "trajectory.h5").string());
  adopt_legacy_trajectory(dir.string());
  EXPECT_FALSE(fs::exists(dir / "trajectory.h5"));
  EXPECT_TRUE(fs::exists(dir / "trajectory.h5md"));
  EXPECT_EQ(existing_trajectory_path(dir.string()), (dir / "trajectory.h5md").string());
  std::ofstream(dir / "trajectory.h5") << "older";  // both present: the current name wins, nothing moves
  adopt_legacy_trajectory(dir.string());
  EXPECT_TRUE(fs::exists(dir / "trajectory.h5"));
  EXPECT_EQ(existing_trajectory_path(dir.string()), (dir / "trajectory.h5md").string());
  fs::remove_all(dir);
}

TEST(H5md, AnOpenBoxHasNoPeriodicBoundaries) {
  const fs::path dir = fresh_directory("open_box");
  const std::string path = (dir / "trajectory.h5md").string();
  const LeesEdwardsBox box = LeesEdwardsBox::open();
  const Positions positions{Vec3(-1.0, 0, 0), Vec3(1.0, 0, 0)};
  {
    H5mdOptions options;
    options.periodic = false;
    H5mdWriter writer(path, 2, {0.7, 0.7}, {0, 0}, "v", false, options);
    TrajectoryFrame f;
    f.box_lengths = box.lengths();
    f.positions = &positions;
    writer.write_frame(f);
  }
  const hdf5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path);
  const hdf5::Group group = hdf5::open_group(file.id(), "particles/all/box");
  EXPECT_EQ(hdf5::read_string_array_attribute(group.id(), "boundary"),
            (std::vector<std::string>{"none", "none", "none"}));
  EXPECT_FALSE(hdf5::link_exists(file.id(), "particles/all/velocity"));
  EXPECT_TRUE(hdf5::link_exists(file.id(), "particles/all/position/value"));
  fs::remove_all(dir);
}

// Measures the file size per frame of a 60,000-particle run (positions, velocities, images, shifts;
// with and without per-particle stress) against the budget of a few hundred MB per 100 frames.
TEST(H5md, SixtyThousandParticlesFitTheSizeBudget) {
  const fs::path dir = fresh_directory("size");
  constexpr std::size_t n = 60000;
  constexpr int frames = 4;
  const Vec3 lengths(42.0, 42.0, 42.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Positions positions(n), velocities(n);
  std::vector<Eigen::Vector3i> images(n, Eigen::Vector3i::Zero());
  std::vector<double> shifts(n, 0.0);
  std::vector<Mat3> particle_stress(n);
  for (bool with_particle_stress : {false, true}) {
    const std::string path = (dir / ("trajectory" + std::to_string(with_particle_stress) + ".h5md")).string();
    const auto start = std::chrono::steady_clock::now();
    {
      H5mdWriter writer(path, n, std::vector<double>(n, 0.5), std::vector<int>(n, 0), "v", false);
      for (int frame = 0; frame < frames; ++frame) {
        for (std::size_t i = 0; i < n; ++i) {
          positions[i] = lengths.cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng)));
          velocities[i] = Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
          images[i] = Eigen::Vector3i(static_cast<int>(unit(rng) * 3), static_cast<int>(unit(rng) * 3), 0);
          shifts[i] = images[i].y() * 13.7 * frame;
          particle_stress[i] = Mat3::Random();
        }
        TrajectoryFrame f;
        f.step = frame;
        f.box_lengths = lengths;
        f.positions = &positions;
        f.velocities = &velocities;
        f.images = &images;
        f.lees_edwards_shift = &shifts;
        f.particle_stress = with_particle_stress ? &particle_stress : nullptr;
        writer.write_frame(f);
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double bytes_per_frame = static_cast<double>(fs::file_size(path)) / frames;
    std::cout << "N = 60000, particle_stress " << (with_particle_stress ? "on" : "off") << ": "
              << bytes_per_frame / 1e6 << " MB per frame, " << seconds / frames << " s per frame\n";
    RecordProperty(with_particle_stress ? "bytes_per_frame_with_particle_stress" : "bytes_per_frame",
                   std::to_string(static_cast<long long>(bytes_per_frame)));
    EXPECT_LT(bytes_per_frame, (with_particle_stress ? 5e6 : 3e6));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace froth
