#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <unistd.h>

#include "engine/case/configuration_file.hpp"
#include "tests/config/brute_force.hpp"
#include "engine/config/configuration.hpp"
#include "engine/geometry/box.hpp"
#include "engine/observables/structure.hpp"

namespace froth {
namespace {

// a = 0.7 (not 1/2) so that a slip between a, d and reduced units shows.
constexpr double radius = 0.7;
constexpr double diameter = 2 * radius;

ConfigurationRequest by_count(double phi, int count, std::uint64_t seed = 1) {
  return testing::request_by_count(radius, SizeDistribution{}, phi, count, seed);
}

// Brute force over all pairs, independent of the builder's cell grid.
double brute_force_min_distance(const InitialConfiguration& c) {
  return testing::brute_force_min_pair(c, [](std::size_t, std::size_t) { return 1.0; });
}

std::string temporary_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("froth_test_config_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class BuildAtPhi : public ::testing::TestWithParam<double> {};

TEST_P(BuildAtPhi, HasNoOverlapsAndTheRequestedDensity) {
  const double phi = GetParam();
  const InitialConfiguration c = build_configuration(by_count(phi, 500));
  ASSERT_EQ(c.positions.size(), 500u);
  EXPECT_NEAR(c.box_lengths.x(), std::cbrt(500 * sphere_volume(radius) / phi), 1e-12);
  EXPECT_NEAR(c.phi, phi, 1e-12);
  const double min_r = brute_force_min_distance(c);
  EXPECT_GE(min_r, diameter);
  EXPECT_NEAR(c.min_centre_distance, min_r, 1e-12);
  for (const auto& x : c.positions)
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(x[d], 0);
      EXPECT_LT(x[d], c.box_lengths[d]);
    }
}

INSTANTIATE_TEST_SUITE_P(Phi, BuildAtPhi, ::testing::Values(0.3, 0.5, 0.55));

TEST(BuildConfiguration, IsDeterministicForASeed) {
  const InitialConfiguration a = build_configuration(by_count(0.5, 400, 42));
  const InitialConfiguration b = build_configuration(by_count(0.5, 400, 42));
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    for (int d = 0; d < 3; ++d) ASSERT_EQ(a.positions[i][d], b.positions[i][d]);  // bit for bit
  const InitialConfiguration other = build_configuration(by_count(0.5, 400, 43));
  double largest_difference = 0;
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    largest_difference = std::max(largest_difference, (a.positions[i] - other.positions[i]).norm());
  EXPECT_GT(largest_difference, diameter);
}

TEST(BuildConfiguration, ScalesExactlyWithTheRadius) {
  ConfigurationRequest small = by_count(0.4, 300, 5);
  small.radius = 0.5;
  const InitialConfiguration a = build_configuration(small), b = build_configuration(by_count(0.4, 300, 5));
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    EXPECT_NEAR((b.positions[i] - a.positions[i] * (radius / 0.5)).norm(), 0, 1e-12);
}

TEST(BuildConfiguration, RefusesPhiAboveRandomPackingQuickly) {
  const auto start = std::chrono::steady_clock::now();
  try {
    build_configuration(by_count(0.7, 500));
    FAIL() << "phi = 0.7 was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("0.7"), std::string::npos) << message;
    EXPECT_NE(message.find("0.6"), std::string::npos) << message;  // names the limit
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.1);
}

TEST(BuildConfiguration, RejectsBadRequests) {
  ConfigurationRequest neither = by_count(0.3, 0);
  EXPECT_THROW(build_configuration(neither), std::invalid_argument);
  ConfigurationRequest both = by_count(0.3, 100);
  both.box = 10;
  EXPECT_THROW(build_configuration(both), std::invalid_argument);
  EXPECT_THROW(build_configuration(by_count(-0.1, 100)), std::invalid_argument);
  ConfigurationRequest bad_radius = by_count(0.3, 100);
  bad_radius.radius = 0;
  EXPECT_THROW(build_configuration(bad_radius), std::invalid_argument);
  EXPECT_THROW(build_configuration(by_count(0.3, 2)), std::invalid_argument);  // box below 2 r_c
}

TEST(BuildConfiguration, MinimiserCapIsAClearError) {
  ConfigurationRequest request = by_count(0.5, 500);
  request.max_minimiser_iterations = 3;
  try {
    build_configuration(request);
    FAIL() << "three iterations sufficed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("3 iterations"), std::string::npos) << e.what();
  }
}

TEST(BuildConfiguration, ReplicatedBaseBoxHasTheCountAndBoxOfThePaperConstruction) {
  ConfigurationRequest request;
  request.radius = radius;
  request.phi = 0.3;
  request.box = 5;  // in d
  request.replicate = 3;
  request.seed = 9;
  const InitialConfiguration c = build_configuration(request);
  const int base = static_cast<int>(std::lround(0.3 * 125 / (pi / 6)));
  EXPECT_EQ(c.base_count, base);
  EXPECT_EQ(c.positions.size(), static_cast<std::size_t>(27 * base));
  EXPECT_NEAR(c.box_lengths.x(), 15 * diameter, 1e-12);
  EXPECT_NEAR(c.phi, 27 * base * sphere_volume(radius) / std::pow(15 * diameter, 3), 1e-12);
  EXPECT_GE(brute_force_min_distance(c), diameter);
  EXPECT_GE(c.mean_displacement_diameters, request.target_displacement_diameters);
  EXPECT_GT(c.randomise_sweeps, 0);
  // Decorrelated copies: particle i of copy 0 and its twin in copy 1 (i + base, shifted by one base
  // edge in x) no longer sit at the same place in their boxes.
  const LeesEdwardsBox box(c.box_lengths, 0);
  double twin_distance = 0;
  for (int i = 0; i < base; ++i)
    twin_distance += box.minimum_image(c.positions[i + base] - c.positions[i] -
                                       Vec3(5 * diameter, 0, 0)).norm() / base;
  // Independent displacements of mean 0.5 d put twins about sqrt(2) x 0.5 d apart.
  EXPECT_GT(twin_distance, 0.55 * diameter);
}

TEST(BuildConfiguration, DenseStartsAreLiquidLike) {
  // Random placement + minimisation, and the replicated construction with Monte Carlo, at phi = 0.5:
  // q6 near the disordered value (about 0.3; FCC 0.5745) and essentially no crystalline particles.
  const InitialConfiguration random_start = build_configuration(by_count(0.5, 2000));
  EXPECT_LT(random_start.mean_q6, 0.40);
  EXPECT_LT(random_start.crystalline_fraction, 0.01);
  ConfigurationRequest request;
  request.radius = radius;
  request.phi = 0.5;
  request.box = 6;
  request.replicate = 2;
  request.max_sweeps = 300;  // enough to show whether the moves order the spheres, and fast
  const InitialConfiguration replicated = build_configuration(request);
  EXPECT_GE(brute_force_min_distance(replicated), diameter);
  EXPECT_LT(replicated.mean_q6, 0.40);
  EXPECT_LT(replicated.crystalline_fraction, 0.01);
  // The reported numbers are the structure module's.
  const LeesEdwardsBox box(replicated.box_lengths, 0);
  const auto q6 = steinhardt_q(replicated.positions, box, diameter);
  double mean = 0;
  for (double q : q6) mean += q / q6.size();
  EXPECT_NEAR(replicated.mean_q6, mean, 1e-12);
}

// FNV-1a of the positions' bytes (x, y, z of each particle in order, IEEE doubles as stored).
std::string positions_checksum(const Positions& positions) {
  std::string bytes;
  for (const auto& x : positions)
    for (int d = 0; d < 3; ++d) bytes.append(reinterpret_cast<const char*>(&x[d]), sizeof(double));
  return case_file::hex16(case_file::fnv1a64(bytes));
}

// The monodisperse builder must give the positions it gave before polydispersity (issue 17): cached
// configurations and the campaigns' initial states stay what they were. Frozen from the build at
// commit 47d5b02.
TEST(BuildConfiguration, MonodisperseIsBitForBitAsBeforePolydispersity) {
  EXPECT_EQ(positions_checksum(build_configuration(by_count(0.5, 300, 11)).positions), "dc0b22675b78e058");
  ConfigurationRequest replicated;
  replicated.radius = 0.5;
  replicated.phi = 0.3;
  replicated.box = 5;
  replicated.replicate = 2;
  replicated.seed = 4;
  replicated.max_sweeps = 20;
  EXPECT_EQ(positions_checksum(build_configuration(replicated).positions), "397b37b15872885b");
}

TEST(ConfigurationFile, RoundTripsAndIsReproducibleByteForByte) {
  ConfigurationRequest request;
  request.radius = radius;
  request.phi = 0.3;
  request.box = 5;
  request.replicate = 2;
  request.seed = 3;
  const InitialConfiguration c = build_configuration(request);
  const std::string path = temporary_path("a.h5"), again = temporary_path("b.h5");
  write_initial_configuration(path, c);
  const InitialConfiguration back = read_initial_configuration(path);
  ASSERT_EQ(back.positions.size(), c.positions.size());
  for (std::size_t i = 0; i < c.positions.size(); ++i)
    for (int d = 0; d < 3; ++d) ASSERT_EQ(back.positions[i][d], c.positions[i][d]);
  EXPECT_EQ(back.box_lengths, c.box_lengths);
  EXPECT_EQ(back.radius, c.radius);
  EXPECT_EQ(back.phi, c.phi);
  EXPECT_EQ(back.seed, c.seed);
  EXPECT_EQ(back.base_count, c.base_count);
  EXPECT_EQ(back.replicate, c.replicate);
  EXPECT_EQ(back.min_centre_distance, c.min_centre_distance);
  EXPECT_EQ(back.mean_displacement_diameters, c.mean_displacement_diameters);
  EXPECT_EQ(back.randomise_sweeps, c.randomise_sweeps);
  EXPECT_EQ(back.minimiser_iterations, c.minimiser_iterations);
  EXPECT_EQ(back.mean_q6, c.mean_q6);
  EXPECT_EQ(back.crystalline_fraction, c.crystalline_fraction);
  // A second build written elsewhere gives the same bytes (no timestamps in the file), which a
  // content hash of `particles.from` relies on.
  write_initial_configuration(again, build_configuration(request));
  EXPECT_EQ(file_bytes(path), file_bytes(again));
  // No temporary left next to it.
  int entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
    entries += entry.path().string().rfind(path + ".tmp", 0) == 0 ? 1 : 0;
  EXPECT_EQ(entries, 0);
  std::filesystem::remove(path);
  std::filesystem::remove(again);
}

TEST(ConfigurationFile, ReadingSomethingElseFailsClearly) {
  EXPECT_THROW(read_initial_configuration(temporary_path("missing.h5")), std::runtime_error);
  const std::string path = temporary_path("text.h5");
  std::ofstream(path) << "not hdf5";
  try {
    read_initial_configuration(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(ConfigurationCacheKey, NamesEveryInput) {
  ConfigurationRequest request;
  request.phi = 0.5;
  request.box = 10;
  request.replicate = 4;
  request.seed = 1;
  const std::string key = configuration_cache_key(request);
  EXPECT_EQ(key, "config-v1-a0.5-phi0.5-box10-rep4-seed1-disp0.5-sweeps2000");
  for (auto change : {+[](ConfigurationRequest& r) { r.phi = 0.45; },
                      +[](ConfigurationRequest& r) { r.seed = 2; },
                      +[](ConfigurationRequest& r) { r.radius = 0.7; },
                      +[](ConfigurationRequest& r) { r.replicate = 2; },
                      +[](ConfigurationRequest& r) { r.box = 12; }}) {
    ConfigurationRequest changed = request;
    change(changed);
    EXPECT_NE(configuration_cache_key(changed), key);
  }
  EXPECT_EQ(configuration_cache_key(by_count(0.3, 500, 7)), "config-v1-a0.7-phi0.3-n500-seed7");
}

}  // namespace
}  // namespace froth
