// particles.from reads froth's configuration files and H5MD (count and box), by content.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/case/case.hpp"
#include "engine/case/configuration_file.hpp"

namespace froth {
namespace {

std::string temporary_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("froth-case-" + std::to_string(::getpid()) + "-" + name)).string();
}

void write_dataset(hid_t location, const char* name, const std::vector<hsize_t>& dims, const std::vector<double>& values) {
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t set = H5Dcreate2(location, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(set);
  H5Sclose(space);
}

void write_attribute(hid_t location, const char* name, const std::vector<double>& values) {
  const hsize_t n = values.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t attribute = H5Acreate2(location, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attribute, H5T_NATIVE_DOUBLE, values.data());
  H5Aclose(attribute);
  H5Sclose(space);
}

void write_string_attribute(hid_t location, const char* name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size());
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(location, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attribute, type, value.c_str());
  H5Aclose(attribute);
  H5Sclose(space);
  H5Tclose(type);
}

TEST(ConfigurationFile, FrothFormat) {
  const std::string path = temporary_path("froth.h5");
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  write_string_attribute(file, "format", "froth-configuration");
  write_dataset(file, "positions", {5, 3}, std::vector<double>(15, 0.5));
  write_attribute(file, "box_lengths", {3, 4, 5});
  write_attribute(file, "radius", {0.3});
  H5Fclose(file);
  const auto summary = case_file::summarize_configuration(path, case_file::read_bytes(path));
  EXPECT_EQ(summary.count, 5);
  EXPECT_EQ(summary.box_lengths, (std::vector<double>{3, 4, 5}));
  ASSERT_TRUE(summary.radius);
  EXPECT_DOUBLE_EQ(*summary.radius, 0.3);
  const Json p = resolve_case({{"scene", "shear"}, {"particles", {{"kind", "sphere"}, {"radius", 0.3}, {"from", path}}}})["particles"];
  EXPECT_EQ(p["count"], 5);
  EXPECT_EQ(p["from_hash"], case_file::hex16(case_file::fnv1a64(case_file::read_bytes(path))));
  std::filesystem::remove(path);
}

TEST(ConfigurationFile, H5mdLastFrame) {
  const std::string path = temporary_path("traj.h5md");
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t particles = H5Gcreate2(file, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t all = H5Gcreate2(particles, "all", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t position = H5Gcreate2(all, "position", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  write_dataset(position, "value", {2, 7, 3}, std::vector<double>(42, 1.0));
  const hid_t box = H5Gcreate2(all, "box", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t edges = H5Gcreate2(box, "edges", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  write_dataset(edges, "value", {2, 3}, {6, 6, 6, 6, 7, 8});
  for (const hid_t g : {edges, box, position, all, particles}) H5Gclose(g);
  H5Fclose(file);
  const auto summary = case_file::summarize_configuration(path, case_file::read_bytes(path));
  EXPECT_EQ(summary.count, 7);
  EXPECT_EQ(summary.box_lengths, (std::vector<double>{6, 7, 8}));
  EXPECT_FALSE(summary.radius);
  std::filesystem::remove(path);
}

TEST(ConfigurationFile, HdfWithoutEitherLayoutIsRefused) {
  const std::string path = temporary_path("other.h5");
  H5Fclose(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  try {
    resolve_case({{"scene", "shear"}, {"particles", {{"kind", "sphere"}, {"from", path}}}});
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "particles.from");
    EXPECT_NE(std::string(e.what()).find("neither a froth configuration"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace froth
