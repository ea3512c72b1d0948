// Where a shear run's positions and radii come from (issue 17): the radii reach the scene (and so
// Dynamics) from a size distribution, inline radii and every file format; monodisperse cases carry
// none, as before. Also the overlap statistics' per-pair contact distances.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "engine/case/case.hpp"
#include "engine/config/configuration.hpp"
#include "engine/dynamics/dynamics.hpp"
#include "engine/scenes/initial_positions.hpp"
#include "engine/scenes/result_common.hpp"

namespace froth {
namespace {

class Scratch {
 public:
  Scratch() : root_(std::filesystem::temp_directory_path() / ("froth-start-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(root_);
  }
  ~Scratch() { std::filesystem::remove_all(root_); }
  std::string path(const std::string& name) const { return (root_ / name).string(); }

 private:
  std::filesystem::path root_;
};

Case lognormal_case(int count = 120) {
  return load_case({{"scene", "shear"},
                    {"seed", 4},
                    {"particles",
                     {{"kind", "sphere"},
                      {"radius", {{"distribution", "lognormal"}, {"mean", 0.5}, {"sd", 0.1}}},
                      {"phi", 0.4},
                      {"count", count}}}});
}

TEST(StartingPositions, BuiltFromADistributionCarryTheDrawnRadiiAndTheResolvedBox) {
  const Case c = lognormal_case();
  const StartingPositions start = starting_positions(c, "");
  ASSERT_EQ(start.radii.size(), 120u);
  EXPECT_FALSE(equal_radii(start.radii));
  EXPECT_EQ(start.box_lengths.x(), c.particles.box_lengths[0]);  // the box the resolver recorded
  const Json& stats = start.summary.at("radius_statistics");
  const RadiusStatistics s = radius_statistics(start.radii);
  EXPECT_EQ(stats.at("mean"), s.mean);
  EXPECT_EQ(stats.at("sd"), s.sd);
  EXPECT_EQ(stats.at("min"), s.min);
  EXPECT_EQ(stats.at("max"), s.max);
  EXPECT_GE(start.summary.at("min_surface_gap").get<double>(), 0);
}

TEST(StartingPositions, TheCacheKeepsTheRadii) {
  const Scratch scratch;
  const Case c = lognormal_case();
  const StartingPositions built = starting_positions(c, scratch.path("cache"));
  const StartingPositions cached = starting_positions(c, scratch.path("cache"));
  EXPECT_EQ(built.summary.at("source"), "built");
  EXPECT_EQ(cached.summary.at("source"), "cache");
  EXPECT_EQ(cached.radii, built.radii);
  EXPECT_EQ(cached.positions, built.positions);
  // A monodisperse case of the same phi, count and seed has its own file.
  Json mono = c.resolved;
  mono["particles"]["radius"] = 0.5;
  mono["particles"].erase("box_lengths");
  const StartingPositions other = starting_positions(load_case(mono), scratch.path("cache"));
  EXPECT_EQ(other.summary.at("source"), "built");
  EXPECT_TRUE(other.radii.empty());
}

// A cache file that carries the distribution's key but no radii (written by hand, so its key and
// checksum are valid) is not taken for the distribution's configuration.
TEST(StartingPositions, ACachedFileWithoutRadiiIsRebuiltForADistribution) {
  const Scratch scratch;
  const Case c = lognormal_case();
  ConfigurationRequest request;
  request.radius = 0.5;
  request.sizes = c.particles.size_distribution;
  request.phi = 0.4;
  request.count = 120;
  request.seed = 4;
  const std::string key = configuration_cache_key(request);
  request.sizes = SizeDistribution{};
  InitialConfiguration impostor = build_configuration(request);
  impostor.cache_key = key;
  std::filesystem::create_directories(scratch.path("cache"));
  write_initial_configuration(scratch.path("cache/" + key + ".h5"), impostor);
  const StartingPositions start = starting_positions(c, scratch.path("cache"));
  EXPECT_EQ(start.summary.at("source"), "built");
  EXPECT_EQ(start.radii.size(), 120u);
}

TEST(StartingPositions, MonodisperseCasesCarryNoRadii) {
  const Case c = load_case({{"scene", "shear"}, {"particles", {{"kind", "bubble"}, {"phi", 0.3}, {"count", 60}}}});
  const StartingPositions start = starting_positions(c, "");
  EXPECT_TRUE(start.radii.empty());
  EXPECT_FALSE(start.summary.contains("radius_statistics"));
  EXPECT_FALSE(start.summary.contains("min_surface_gap"));
}

TEST(StartingPositions, InlineRadiiAndJsonFilesGiveTheirRadii) {
  const Case inline_case = load_case({{"scene", "shear"},
                                      {"particles",
                                       {{"kind", "sphere"},
                                        {"positions", {{0, 0, 0}, {1.5, 0, 0}, {0, 2, 0}}},
                                        {"radii", {0.4, 0.5, 0.6}},
                                        {"box", 5}}}});
  EXPECT_EQ(starting_positions(inline_case, "").radii, (std::vector<double>{0.4, 0.5, 0.6}));
  const Scratch scratch;
  const std::string path = scratch.path("c.json");
  std::ofstream(path) << R"({"box_lengths": [5, 6, 7], "positions": [[0,0,0],[1.5,0,0],[0,2,0]], "radii": [0.4, 0.5, 0.6]})";
  const Case from_json = load_case({{"scene", "shear"}, {"particles", {{"kind", "sphere"}, {"from", path}}}});
  const StartingPositions start = starting_positions(from_json, "");
  EXPECT_EQ(start.radii, (std::vector<double>{0.4, 0.5, 0.6}));
  ASSERT_EQ(start.positions.size(), 3u);
  EXPECT_EQ(start.positions[1], Vec3(1.5, 0, 0));
  EXPECT_EQ(start.box_lengths, Vec3(5, 6, 7));
  EXPECT_EQ(start.summary.at("source"), "file");
  EXPECT_TRUE(start.summary.contains("radius_statistics"));
}

TEST(StartingPositions, FrothFilesWithRadiiGiveThem) {
  const Scratch scratch;
  ConfigurationRequest request;
  request.sizes.kind = SizeDistributionKind::bidisperse;
  request.sizes.radii = {0.4, 0.6};
  request.sizes.number_fractions = {0.5, 0.5};
  request.radius = 0.5;
  request.phi = 0.3;
  request.count = 80;
  const InitialConfiguration built = build_configuration(request);
  const std::string path = scratch.path("bi.h5");
  write_initial_configuration(path, built);
  const Case c = load_case({{"scene", "shear"}, {"particles", {{"kind", "bubble"}, {"from", path}}}});
  EXPECT_EQ(c.particles.radius, 0.5);
  EXPECT_NEAR(c.particles.phi, 0.3, 1e-14);
  const StartingPositions start = starting_positions(c, "");
  EXPECT_EQ(start.radii, built.radii);
  EXPECT_EQ(start.summary.at("min_surface_gap"), built.min_surface_gap);
}

// Dynamics takes the radii the scene hands it; equal radii given explicitly are the monodisperse run.
TEST(StartingPositions, DynamicsReceivesTheRadii) {
  const Case c = load_case({{"scene", "shear"}, {"particles", {{"kind", "bubble"}, {"phi", 0.3}, {"count", 60}}}});
  StartingPositions start = starting_positions(c, "");
  const LeesEdwardsBox box(start.box_lengths, c.flow.shear_rate);
  const Dynamics implicit(c, box, start.positions);
  const Dynamics explicit_radii(c, box, start.positions, std::vector<double>(60, c.particles.radius));
  EXPECT_EQ(explicit_radii.radii(), implicit.radii());
  const Case mixed = lognormal_case(60);
  StartingPositions poly = starting_positions(mixed, "");
  const Dynamics dynamics(mixed, LeesEdwardsBox(poly.box_lengths, mixed.flow.shear_rate), poly.positions, poly.radii);
  EXPECT_EQ(dynamics.radii(), poly.radii);
}

TEST(OverlapStatistics, MixedRadiiFollowThePairClosestToContact) {
  const std::vector<double> radii{0.4, 0.5, 0.9, 0.6};
  PairStatistics pairs;
  pairs.min_centre_distance = 1.05;  // pair (0, 1): r / (a_i + a_j) = 1.1667
  pairs.closest_i = 0;
  pairs.closest_j = 1;
  pairs.min_contact_ratio = 0.98;    // pair (2, 3), r = 1.47: overlapping by 0.03
  pairs.contact_closest_i = 2;
  pairs.contact_closest_j = 3;
  OverlapStatistics mixed;
  mixed.add(pairs, radii);
  EXPECT_NEAR(mixed.min_gap(), -0.03, 1e-15);
  Json json = mixed.to_json(radii);
  EXPECT_NEAR(json["min_centre_distance_diameters"].get<double>(), 0.98, 1e-15);
  EXPECT_EQ(json["closest_pair"], Json({2, 3}));
  // A later sample nearer contact by ratio replaces it, one farther does not.
  PairStatistics later = pairs;
  later.min_contact_ratio = 0.99;
  later.contact_closest_i = 0;
  later.contact_closest_j = 1;
  mixed.add(later, radii);
  EXPECT_EQ(mixed.to_json(radii)["closest_pair"], Json({2, 3}));
  later.min_contact_ratio = 0.97;
  mixed.add(later, radii);
  json = mixed.to_json(radii);
  EXPECT_EQ(json["closest_pair"], Json({0, 1}));
  EXPECT_NEAR(mixed.min_gap(), -0.03 * 0.9, 1e-15);
  EXPECT_NEAR(json["min_centre_distance_diameters"].get<double>(), 0.97, 1e-15);
}

TEST(OverlapStatistics, EqualRadiiAreTheOneRadiusForm) {
  PairStatistics pairs;
  pairs.min_centre_distance = 1.05;
  pairs.closest_i = 0;
  pairs.closest_j = 2;
  OverlapStatistics one, per_particle;
  one.add(pairs, 0.55);
  per_particle.add(pairs, std::vector<double>(3, 0.55));
  EXPECT_EQ(one.min_gap(), per_particle.min_gap());
  EXPECT_EQ(one.to_json(0.55), per_particle.to_json(std::vector<double>(3, 0.55)));
  // No pair yet: no gap, and no index into the radii.
  OverlapStatistics none;
  none.add(PairStatistics{}, std::vector<double>{0.5, 0.6});
  EXPECT_TRUE(none.to_json(std::vector<double>{0.5, 0.6})["min_gap"].is_null());
}

}  // namespace
}  // namespace froth
