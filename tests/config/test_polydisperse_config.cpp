// Configurations drawn from a size distribution (issue 17): the radii drawn, per-pair contact
// distances, phi, the replicated construction, cache keys and files with radii.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "engine/case/configuration_file.hpp"
#include "engine/config/configuration.hpp"
#include "engine/config/size_distribution.hpp"
#include "engine/geometry/box.hpp"
#include "tests/config/brute_force.hpp"

namespace froth {
namespace {

SizeDistribution lognormal(double mean, double sd) {
  SizeDistribution d;
  d.kind = SizeDistributionKind::lognormal;
  d.mean = mean;
  d.sd = sd;
  return d;
}

SizeDistribution bidisperse(double a1, double a2, double x1) {
  SizeDistribution d;
  d.kind = SizeDistributionKind::bidisperse;
  d.radii = {a1, a2};
  d.number_fractions = {x1, 1 - x1};
  d.mean = d.number_mean_radius();
  return d;
}

ConfigurationRequest by_count(const SizeDistribution& sizes, double phi, int count, std::uint64_t seed = 1) {
  return testing::request_by_count(sizes.number_mean_radius(), sizes, phi, count, seed);
}

// Smallest r_ij / (a_i + a_j) over all pairs, brute force (independent of the builder's grid).
double min_contact_ratio(const InitialConfiguration& c) {
  return testing::brute_force_min_pair(c, [&](std::size_t i, std::size_t j) { return c.radii[i] + c.radii[j]; });
}

std::string checksum(const std::vector<double>& values) {
  return case_file::hex16(case_file::fnv1a64(
      std::string_view(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(double))));
}

TEST(UniformRandom, NormalDeviatesHaveUnitMomentsAndAFrozenStream) {
  detail::UniformRandom random(7);
  constexpr int n = 200000;
  double sum = 0, squares = 0, fourth = 0;
  for (int i = 0; i < n; ++i) {
    const double z = random.normal();
    sum += z;
    squares += z * z;
    fourth += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0, 5 / std::sqrt(n));
  EXPECT_NEAR(squares / n, 1, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(fourth / n, 3, 5 * std::sqrt(96.0 / n));
  // The stream is fixed by mt19937_64 and the polar method alone (no library distribution).
  detail::UniformRandom again(7);
  std::vector<double> first(8);
  for (double& z : first) z = again.normal();
  EXPECT_EQ(checksum(first), "1a39d6adf3e8d6a1");
}

TEST(SampleRadii, LognormalHasTheRequestedMeanAndSdOfTheRadius) {
  detail::UniformRandom random(3);
  const SizeDistribution d = lognormal(0.8, 0.24);  // 30 % spread
  constexpr int n = 100000;
  const std::vector<double> reduced = sample_reduced_radii(d, 0.8, n, random);
  std::vector<double> radii;
  for (double r : reduced) radii.push_back(r * 1.6);
  const RadiusStatistics s = radius_statistics(radii);
  EXPECT_NEAR(s.mean, 0.8, 4 * 0.24 / std::sqrt(n));
  EXPECT_NEAR(s.sd, 0.24, 0.005);
  // Lognormal: ln a is normal with variance ln(1 + 0.3^2) and mean ln 0.8 - variance / 2.
  double log_sum = 0, log_squares = 0;
  for (double r : radii) {
    log_sum += std::log(r);
    log_squares += std::log(r) * std::log(r);
  }
  const double variance = std::log1p(0.09);
  EXPECT_NEAR(log_sum / n, std::log(0.8) - variance / 2, 4 * std::sqrt(variance / n));
  EXPECT_NEAR(log_squares / n - std::pow(log_sum / n, 2), variance, 0.002);
  EXPECT_GT(s.min, 0);
}

TEST(SampleRadii, BidisperseHasExactCountsInShuffledOrder) {
  detail::UniformRandom random(3);
  const std::vector<double> reduced = sample_reduced_radii(bidisperse(0.4, 0.6, 0.3), 0.46, 101, random);
  ASSERT_EQ(reduced.size(), 101u);
  int small = 0, small_in_first_half = 0;
  for (std::size_t i = 0; i < reduced.size(); ++i) {
    const double a = reduced[i] * 0.92;
    EXPECT_TRUE(std::abs(a - 0.4) < 1e-15 || std::abs(a - 0.6) < 1e-15) << a;
    if (std::abs(a - 0.4) < 1e-15) {
      ++small;
      small_in_first_half += i < 50 ? 1 : 0;
    }
  }
  EXPECT_EQ(small, 30);  // round(0.3 x 101)
  EXPECT_GT(small_in_first_half, 5);
  EXPECT_LT(small_in_first_half, 25);
}

struct Mix {
  const char* name;
  SizeDistribution sizes;
};

class PolydisperseBuild : public ::testing::TestWithParam<Mix> {};

TEST_P(PolydisperseBuild, EveryPairAtItsContactDistanceAndPhiExact) {
  const SizeDistribution& sizes = GetParam().sizes;
  const InitialConfiguration c = build_configuration(by_count(sizes, 0.55, 400, 2));
  ASSERT_EQ(c.positions.size(), 400u);
  ASSERT_EQ(c.radii.size(), 400u);
  EXPECT_GE(min_contact_ratio(c), 1.0);
  EXPECT_NEAR(c.phi, 0.55, 1e-13);
  EXPECT_NEAR(total_sphere_volume(c.radii) / c.box_lengths.prod(), 0.55, 1e-13);
  EXPECT_GE(c.min_surface_gap, 0);
  for (const auto& x : c.positions)
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(x[d], 0);
      EXPECT_LT(x[d], c.box_lengths[d]);
    }
  const RadiusStatistics s = radius_statistics(c.radii);
  EXPECT_NEAR(s.mean, sizes.number_mean_radius(), 0.2 * sizes.number_mean_radius() * 0.3);
  // Random, not ordered.
  EXPECT_LT(c.mean_q6, 0.40);
  EXPECT_LT(c.crystalline_fraction, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Mixes, PolydisperseBuild,
                         ::testing::Values(Mix{"lognormal5", lognormal(0.5, 0.025)}, Mix{"lognormal30", lognormal(0.5, 0.15)},
                                           Mix{"bidisperse", bidisperse(0.4, 0.7, 0.6)}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(PolydisperseConfiguration, IsDeterministicAndFrozenForASeed) {
  const ConfigurationRequest request = by_count(lognormal(0.5, 0.1), 0.5, 300, 9);
  const InitialConfiguration a = build_configuration(request), b = build_configuration(request);
  EXPECT_EQ(a.radii, b.radii);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) ASSERT_EQ(a.positions[i], b.positions[i]);
  // Frozen when size distributions came in: a change here changes every cached polydisperse
  // configuration (bump builder_version with it).
  EXPECT_EQ(checksum(a.radii), "203e4cd6e5c56fde");
  EXPECT_NE(build_configuration(by_count(lognormal(0.5, 0.1), 0.5, 300, 10)).radii, a.radii);
}

TEST(PolydisperseConfiguration, ReplicatedCopiesRepeatTheRadiiAndAreDecorrelated) {
  ConfigurationRequest request = by_count(bidisperse(0.4, 0.6, 0.5), 0.4, 0, 4);
  request.count = 0;
  request.box = 6;  // in d = 2 x 0.5
  request.replicate = 2;
  request.max_sweeps = 400;
  const InitialConfiguration c = build_configuration(request);
  const int base = c.base_count;
  // round(phi box^3 / <v>), <v> the mean volume in units of the reference sphere's.
  EXPECT_EQ(base, std::lround(0.4 * 216 / (pi / 6) / bidisperse(0.4, 0.6, 0.5).mean_volume_ratio()));
  ASSERT_EQ(c.radii.size(), static_cast<std::size_t>(8 * base));
  for (int copy = 1; copy < 8; ++copy)
    for (int i = 0; i < base; ++i) ASSERT_EQ(c.radii[copy * base + i], c.radii[i]);
  EXPECT_GE(min_contact_ratio(c), 1.0);
  EXPECT_NEAR(c.phi, total_sphere_volume(c.radii) / c.box_lengths.prod(), 1e-15);
  EXPECT_GE(c.mean_displacement_diameters, 0.5);
  const LeesEdwardsBox box(c.box_lengths, 0);
  double twin_distance = 0;
  for (int i = 0; i < base; ++i)
    twin_distance += box.minimum_image(c.positions[i + base] - c.positions[i] - Vec3(6, 0, 0)).norm() / base;
  EXPECT_GT(twin_distance, 0.55);
}

TEST(PolydisperseConfiguration, RefusesAReferenceRadiusThatIsNotTheMean) {
  ConfigurationRequest request = by_count(bidisperse(0.4, 0.6, 0.5), 0.3, 100);
  request.radius = 0.45;
  EXPECT_THROW(build_configuration(request), std::invalid_argument);
  ConfigurationRequest spread = by_count(lognormal(0.5, 0.3), 0.3, 100);
  EXPECT_THROW(build_configuration(spread), std::invalid_argument);  // sd above 0.5 mean
}

TEST(PolydisperseCacheKey, NamesTheDistribution) {
  const ConfigurationRequest request = by_count(lognormal(0.5, 0.05), 0.5, 1000);
  EXPECT_EQ(configuration_cache_key(request), "config-v1-a0.5-phi0.5-n1000-seed1-lognormal-sd0.05");
  EXPECT_NE(configuration_cache_key(by_count(lognormal(0.5, 0.1), 0.5, 1000)), configuration_cache_key(request));
  EXPECT_EQ(configuration_cache_key(by_count(bidisperse(0.4, 0.6, 0.5), 0.5, 1000)),
            "config-v1-a0.5-phi0.5-n1000-seed1-bidisperse-r0.4-0.6-x0.5-0.5");
}

std::string temporary_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("froth_test_poly_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(PolydisperseFile, RoundTripsRadiiAndIsReadAsACaseConfiguration) {
  const InitialConfiguration c = build_configuration(by_count(lognormal(0.5, 0.1), 0.4, 150, 3));
  const std::string path = temporary_path("ln.h5");
  write_initial_configuration(path, c);
  const InitialConfiguration back = read_initial_configuration(path);
  EXPECT_EQ(back.radii, c.radii);
  EXPECT_EQ(back.min_surface_gap, c.min_surface_gap);
  EXPECT_TRUE(back.checksum_verified);
  // particles.from reads the radii (and particles/all/radius is the H5MD name of the same data).
  const std::string bytes = case_file::read_bytes(path);
  const auto content = case_file::read_configuration(path, bytes);
  EXPECT_EQ(content.radii, c.radii);
  EXPECT_EQ(content.radius, 0.5);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GT(H5Lexists(file, "particles/all/radius", H5P_DEFAULT), 0);
  H5Fclose(file);
  std::filesystem::remove(path);
}

TEST(PolydisperseFile, AChangedRadiusIsRefusedByTheChecksum) {
  const InitialConfiguration c = build_configuration(by_count(lognormal(0.5, 0.1), 0.4, 150, 3));
  const std::string path = temporary_path("flip.h5");
  write_initial_configuration(path, c);
  {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t dataset = H5Dopen2(file, "radii", H5P_DEFAULT);
    std::vector<double> radii = c.radii;
    radii[7] *= 1.0 + 1e-15;
    H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, radii.data());
    H5Dclose(dataset);
    H5Fclose(file);
  }
  EXPECT_THROW(read_initial_configuration(path), std::runtime_error);
  std::filesystem::remove(path);
}

TEST(PolydisperseFile, MonodisperseFilesCarryNoRadii) {
  ConfigurationRequest request;
  request.phi = 0.3;
  request.count = 100;
  const std::string path = temporary_path("mono.h5");
  write_initial_configuration(path, build_configuration(request));
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_EQ(H5Lexists(file, "radii", H5P_DEFAULT), 0);
  EXPECT_EQ(H5Aexists(file, "min_surface_gap"), 0);
  H5Fclose(file);
  EXPECT_TRUE(read_initial_configuration(path).radii.empty());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace froth
