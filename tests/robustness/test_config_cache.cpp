// The configuration cache is checked by content: a file copied over another key's name or with one
// flipped bit is rebuilt, never used, so a case_id always means the same initial configuration.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>

#include "engine/case/case.hpp"
#include "tests/robustness/robustness_fixtures.hpp"

using namespace froth::robustness;
using froth::Json;

namespace {

// The file offset of the `positions` dataset's raw data (contiguous layout).
long positions_offset(const fs::path& file) {
  const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t dataset = H5Dopen2(id, "positions", H5P_DEFAULT);
  const haddr_t offset = H5Dget_offset(dataset);
  H5Dclose(dataset);
  H5Fclose(id);
  return offset == HADDR_UNDEF ? -1 : static_cast<long>(offset);
}

void flip_bit(const fs::path& file, long offset) {
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(offset);
  char byte = 0;
  io.read(&byte, 1);
  byte = static_cast<char>(byte ^ 0x01);
  io.seekp(offset);
  io.write(&byte, 1);
}

struct CachedRun {
  CommandOutput output;
  Json result;
};

CachedRun run_cached(const Scratch& scratch, const fs::path& case_file, const std::string& name) {
  const fs::path out = scratch.dir / name;
  fs::remove_all(out);
  CachedRun run;
  run.output = run_froth("run " + quoted(case_file) + " --out " + quoted(out) + " -q -t 1 --config-cache " +
                         quoted(scratch.dir / "cache"));
  std::ifstream in(out / "result.json");
  if (in) run.result = Json::parse(in);
  return run;
}

}  // namespace

TEST(ConfigCache, CopiedOrFlippedCacheFileIsRebuiltNotUsed) {
  const Scratch scratch("cache");
  const auto low = scratch.write("low.json", small_shear_case(0.1));
  const auto high = scratch.write("high.json", small_shear_case(0.2));
  const CachedRun clean = run_cached(scratch, low, "clean");
  ASSERT_EQ(clean.output.code, 0) << clean.output.text;
  ASSERT_EQ(run_cached(scratch, high, "high").output.code, 0);
  fs::path low_file, high_file;
  for (const auto& entry : fs::directory_iterator(scratch.dir / "cache")) {
    if (entry.path().filename().string().find("phi0.1-") != std::string::npos) low_file = entry.path();
    if (entry.path().filename().string().find("phi0.2-") != std::string::npos) high_file = entry.path();
  }
  ASSERT_FALSE(low_file.empty());
  ASSERT_FALSE(high_file.empty());
  const double eta = clean.result["eta_r"].get<double>();

  fs::copy_file(high_file, low_file, fs::copy_options::overwrite_existing);
  const CachedRun copied = run_cached(scratch, low, "copied");
  ASSERT_EQ(copied.output.code, 0) << copied.output.text;
  EXPECT_NE(copied.output.text.find("not used (it was built for"), std::string::npos) << copied.output.text;
  EXPECT_EQ(copied.result["eta_r"].get<double>(), eta);
  EXPECT_EQ(copied.result["case_id"], clean.result["case_id"]);

  // The rebuilt file is good again; now one bit of one coordinate.
  const long offset = positions_offset(low_file);
  ASSERT_GT(offset, 0);
  flip_bit(low_file, offset + 8 * 150 + 6);
  const CachedRun flipped = run_cached(scratch, low, "flipped");
  ASSERT_EQ(flipped.output.code, 0) << flipped.output.text;
  EXPECT_NE(flipped.output.text.find("checksum does not match"), std::string::npos) << flipped.output.text;
  EXPECT_EQ(flipped.result["eta_r"].get<double>(), eta);

  // An intact cache file is used as it is.
  const CachedRun reused = run_cached(scratch, low, "reused");
  EXPECT_EQ(reused.output.text, "");
  EXPECT_EQ(reused.result["configuration"].value("source", ""), "cache") << reused.result.dump();
  EXPECT_EQ(reused.result["eta_r"].get<double>(), eta);
}

TEST(RunIo, FullDiskIsAnIoFailureWithExitThreeAndNoCrash) {
  Scratch scratch("run_full");
  const std::string disk = scratch.mount_tmpfs("disk", "96k");
  ASSERT_FALSE(disk.empty()) << "this test mounts a 96 kB tmpfs as --out and needs root (CAP_SYS_ADMIN)";
  Json c = Json::parse(small_shear_case());
  c["output"] = {{"trajectory_every", 1}, {"checkpoint_every", 5}};
  const auto file = scratch.write("traj.json", c.dump());
  const CommandOutput run = run_froth("run " + quoted(file) + " --out " + disk + "/o -q -t 1");
  EXPECT_EQ(run.code, 3) << run.text;
  EXPECT_NE(run.text.find("I/O failure"), std::string::npos) << run.text;
  EXPECT_FALSE(fs::exists(fs::path(disk) / "o" / "result.json"));
}
