#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "engine/io/atomic_file.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/io/hdf5_util.hpp"

namespace froth {
namespace {

namespace fs = std::filesystem;

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("froth_test_ckpt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Doubles whose last bits matter: a lossy or float32 path would change them.
double awkward(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  return unit(rng) * std::pow(10.0, unit(rng) * 12);
}

Checkpoint sample_checkpoint(std::size_t count, unsigned seed) {
  std::mt19937_64 rng(seed);
  Checkpoint c;
  c.case_id = "c0ffee" + std::to_string(seed);
  c.step = 123456789012LL + seed;
  c.time = awkward(rng);
  c.strain = awkward(rng);
  c.lees_edwards_offset = awkward(rng);
  for (std::size_t i = 0; i < count; ++i) {
    c.positions.push_back(Vec3(awkward(rng), awkward(rng), awkward(rng)));
    c.velocities.push_back(Vec3(awkward(rng), awkward(rng), awkward(rng)));
    c.spins.push_back(Vec3(awkward(rng), awkward(rng), awkward(rng)));
    c.images.push_back(Eigen::Vector3i(static_cast<int>(rng() % 2001) - 1000, -7, static_cast<int>(i)));
    c.lees_edwards_shift.push_back(awkward(rng));
  }
  // Values that round trips through text or float32 would mangle.
  c.positions[0] = Vec3(-0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max());
  c.velocities[0].x() = std::nextafter(1.0, 2.0);
  c.rng_state = "1 2 3 4294967295 " + std::to_string(seed);
  c.statistics_json = R"({"eta_r":{"samples":[1.25,1.5]},"unicode":"µ ✓"})";
  c.warm_start = Eigen::VectorXd::Random(static_cast<Eigen::Index>(6 * count));
  return c;
}

bool same_bits(const void* a, const void* b, std::size_t bytes) { return std::memcmp(a, b, bytes) == 0; }

void expect_bit_identical(const Checkpoint& a, const Checkpoint& b) {
  EXPECT_EQ(a.case_id, b.case_id);
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(same_bits(&a.time, &b.time, sizeof(double)));
  EXPECT_TRUE(same_bits(&a.strain, &b.strain, sizeof(double)));
  EXPECT_TRUE(same_bits(&a.lees_edwards_offset, &b.lees_edwards_offset, sizeof(double)));
  const auto vectors_equal = [](const Positions& x, const Positions& y) {
    return x.size() == y.size() && same_bits(x.data(), y.data(), x.size() * sizeof(Vec3));
  };
  EXPECT_TRUE(vectors_equal(a.positions, b.positions));
  EXPECT_TRUE(vectors_equal(a.velocities, b.velocities));
  EXPECT_TRUE(vectors_equal(a.spins, b.spins));
  ASSERT_EQ(a.images.size(), b.images.size());
  for (std::size_t i = 0; i < a.images.size(); ++i) EXPECT_EQ(a.images[i], b.images[i]);
  ASSERT_EQ(a.lees_edwards_shift.size(), b.lees_edwards_shift.size());
  EXPECT_TRUE(same_bits(a.lees_edwards_shift.data(), b.lees_edwards_shift.data(),
                        a.lees_edwards_shift.size() * sizeof(double)));
  EXPECT_EQ(a.rng_state, b.rng_state);
  EXPECT_EQ(a.statistics_json, b.statistics_json);
  ASSERT_EQ(a.warm_start.size(), b.warm_start.size());
  EXPECT_TRUE(same_bits(a.warm_start.data(), b.warm_start.data(),
                        static_cast<std::size_t>(a.warm_start.size()) * sizeof(double)));
  ASSERT_EQ(a.solve_history.size(), b.solve_history.size());
  for (std::size_t k = 0; k < a.solve_history.size(); ++k) {
    ASSERT_EQ(a.solve_history[k].size(), b.solve_history[k].size()) << k;
    EXPECT_TRUE(same_bits(a.solve_history[k].data(), b.solve_history[k].data(),
                          static_cast<std::size_t>(a.solve_history[k].size()) * sizeof(double)))
        << k;
  }
}

// The message of the exception `read_checkpoint(path)` throws, or "" if it does not throw.
std::string read_error(const std::string& path) {
  try {
    read_checkpoint(path);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

TEST(Checkpoint, RoundTripIsBitForBit) {
  const fs::path dir = fresh_directory("roundtrip");
  const std::string path = (dir / "checkpoint.h5").string();
  const Checkpoint written = sample_checkpoint(50, 1);
  write_checkpoint(path, written);
  expect_bit_identical(read_checkpoint(path), written);
  EXPECT_FALSE(fs::exists(temporary_path_for(path)));
  fs::remove_all(dir);
}

// A warm-start predictor other than `previous` keeps the last solves' solutions; they round trip
// with the rest. Without them the file has no solve_history datasets at all (the layout and checksum
// of the checkpoints written before they existed, which therefore still read).
TEST(Checkpoint, SolveHistoryRoundTripsAndIsAbsentWhenEmpty) {
  const fs::path dir = fresh_directory("history");
  const std::string path = (dir / "checkpoint.h5").string();
  Checkpoint written = sample_checkpoint(20, 4);
  written.solve_history = {Eigen::VectorXd::Random(120), Eigen::VectorXd::Random(120)};
  write_checkpoint(path, written);
  expect_bit_identical(read_checkpoint(path), written);
  Checkpoint tampered = written;
  tampered.solve_history[1](7) += 1e-9;  // the checksum covers the history too
  {
    const hdf5::File file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "reopen");
    const hdf5::Dataset dataset = hdf5::open_dataset(file.id(), "solve_history_1");
    ASSERT_GE(H5Dwrite(dataset.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, tampered.solve_history[1].data()),
              0);
  }
  EXPECT_NE(read_error(path).find("checksum"), std::string::npos) << read_error(path);
  written.solve_history.clear();
  write_checkpoint(path, written);
  {
    const hdf5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "reopen");
    EXPECT_FALSE(hdf5::link_exists(file.id(), "solve_history_0"));
  }
  expect_bit_identical(read_checkpoint(path), written);
  fs::remove_all(dir);
}

TEST(Checkpoint, EmptyOptionalFieldsRoundTrip) {
  const fs::path dir = fresh_directory("empty");
  const std::string path = (dir / "checkpoint.h5").string();
  Checkpoint written = sample_checkpoint(3, 2);
  written.velocities.clear();
  written.spins.clear();
  written.warm_start.resize(0);
  written.rng_state.clear();
  write_checkpoint(path, written);
  expect_bit_identical(read_checkpoint(path), written);
  fs::remove_all(dir);
}

TEST(Checkpoint, InconsistentArraysAreRejectedBeforeWriting) {
  const fs::path dir = fresh_directory("inconsistent");
  const std::string path = (dir / "checkpoint.h5").string();
  Checkpoint c = sample_checkpoint(4, 3);
  c.images.pop_back();
  EXPECT_THROW(write_checkpoint(path, c), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(temporary_path_for(path)));
  fs::remove_all(dir);
}

TEST(Checkpoint, MissingFileGivesAClearError) {
  const std::string message = read_error("/nonexistent/dir/checkpoint.h5");
  EXPECT_NE(message.find("/nonexistent/dir/checkpoint.h5"), std::string::npos) << message;
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  EXPECT_EQ(checkpoint_case_id("/nonexistent/dir/checkpoint.h5"), std::nullopt);
}

TEST(Checkpoint, TruncatedFileGivesAClearError) {
  const fs::path dir = fresh_directory("truncated");
  const std::string path = (dir / "checkpoint.h5").string();
  write_checkpoint(path, sample_checkpoint(200, 4));
  const auto full_size = fs::file_size(path);
  for (const double fraction : {0.9, 0.5, 0.01}) {
    fs::copy_file(path, path + ".copy", fs::copy_options::overwrite_existing);
    const std::string truncated = path + ".copy";
    fs::resize_file(truncated, static_cast<std::uintmax_t>(fraction * static_cast<double>(full_size)));
    const std::string message = read_error(truncated);
    EXPECT_NE(message.find("cannot read checkpoint '" + truncated + "'"), std::string::npos) << message;
    EXPECT_EQ(checkpoint_case_id(truncated), std::nullopt) << fraction;
  }
  fs::remove_all(dir);
}

// Offset in the file of a contiguous dataset's raw data.
haddr_t raw_data_offset(const std::string& path, const std::string& dataset_name) {
  const hdf5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path);
  const hdf5::Dataset dataset = hdf5::open_dataset(file.id(), dataset_name);
  return H5Dget_offset(dataset.id());
}

TEST(Checkpoint, FlippedDataByteFailsTheChecksum) {
  const fs::path dir = fresh_directory("corrupt");
  const std::string path = (dir / "checkpoint.h5").string();
  write_checkpoint(path, sample_checkpoint(20, 5));
  for (const char* field : {"positions", "lees_edwards_shift", "warm_start"}) {
    const std::string corrupt = (dir / (std::string(field) + ".h5")).string();
    fs::copy_file(path, corrupt);
    const haddr_t offset = raw_data_offset(corrupt, field);
    ASSERT_NE(offset, HADDR_UNDEF) << field;
    {
      std::fstream file(corrupt, std::ios::in | std::ios::out | std::ios::binary);
      file.seekg(static_cast<std::streamoff>(offset + 5));
      const char byte = static_cast<char>(file.get());
      file.seekp(static_cast<std::streamoff>(offset + 5));
      file.put(static_cast<char>(byte ^ 0x10));
    }
    const std::string message = read_error(corrupt);
    EXPECT_NE(message.find("checksum"), std::string::npos) << field << ": " << message;
    EXPECT_NE(message.find(corrupt), std::string::npos) << message;
  }
  fs::remove_all(dir);
}

TEST(Checkpoint, OtherFilesAreNotCheckpoints) {
  const fs::path dir = fresh_directory("other");
  const std::string text_path = (dir / "notes.txt").string();
  write_text_atomically(text_path, "not HDF5 at all\n");
  EXPECT_NE(read_error(text_path).find("not an HDF5 file"), std::string::npos);
  const std::string other_hdf5 = (dir / "other.h5").string();
  { const hdf5::File file(H5Fcreate(other_hdf5.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create"); }
  EXPECT_NE(read_error(other_hdf5).find("not a froth checkpoint"), std::string::npos) << read_error(other_hdf5);
  fs::remove_all(dir);
}

TEST(Checkpoint, CaseIdIsReadWithoutTheRest) {
  const fs::path dir = fresh_directory("case_id");
  const std::string path = (dir / "checkpoint.h5").string();
  const Checkpoint c = sample_checkpoint(2, 6);
  write_checkpoint(path, c);
  EXPECT_EQ(checkpoint_case_id(path), c.case_id);
  fs::remove_all(dir);
}

TEST(Checkpoint, ACrashBeforeTheRenameLeavesThePreviousCheckpoint) {
  const fs::path dir = fresh_directory("crash");
  const std::string path = (dir / "checkpoint.h5").string();
  const Checkpoint old_checkpoint = sample_checkpoint(30, 7);
  write_checkpoint(path, old_checkpoint);
  // A process that died while writing the next checkpoint leaves a partial temporary behind.
  std::ofstream(temporary_path_for(path), std::ios::binary) << "\x89HDF\r\n\x1a\n half a checkpoint";
  expect_bit_identical(read_checkpoint(path), old_checkpoint);
  EXPECT_EQ(checkpoint_case_id(path), old_checkpoint.case_id);
  // A writer that throws halfway (disk full...) leaves the target intact and removes its temporary.
  EXPECT_THROW(write_file_atomically(path,
                                     [](const std::string& temporary) {
                                       std::ofstream(temporary) << "partial";
                                       throw std::runtime_error("disk full");
                                     }),
               std::runtime_error);
  expect_bit_identical(read_checkpoint(path), old_checkpoint);
  EXPECT_FALSE(fs::exists(temporary_path_for(path)));
  // The next successful write replaces both the stale temporary and the old checkpoint.
  std::ofstream(temporary_path_for(path)) << "stale";
  const Checkpoint new_checkpoint = sample_checkpoint(30, 8);
  write_checkpoint(path, new_checkpoint);
  expect_bit_identical(read_checkpoint(path), new_checkpoint);
  EXPECT_FALSE(fs::exists(temporary_path_for(path)));
  fs::remove_all(dir);
}

TEST(AtomicFile, TextIsReplacedWhole) {
  const fs::path dir = fresh_directory("text");
  const std::string path = (dir / "result.json").string();
  write_text_atomically(path, "{\"status\": \"running\"}\n");
  write_text_atomically(path, "{\"status\": \"done\"}\n");
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "{\"status\": \"done\"}\n");
  EXPECT_FALSE(fs::exists(temporary_path_for(path)));
  EXPECT_THROW(write_text_atomically((dir / "missing_dir" / "x.json").string(), "x"), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace froth
