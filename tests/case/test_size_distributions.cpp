// particles.radius as a size distribution and particles.radii (issue 17): the resolved forms, the
// reference radius behind every length default, one case_id per physical case, and invalid input
// naming its JSON path.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/case/case.hpp"
#include "engine/config/configuration.hpp"

namespace froth {
namespace {

Json shear(const Json& radius, const std::string& kind = "bubble") {
  return {{"scene", "shear"}, {"seed", 5}, {"particles", {{"kind", kind}, {"radius", radius}, {"phi", 0.3}, {"count", 100}}}};
}

Json lognormal(double mean, double sd) { return {{"distribution", "lognormal"}, {"mean", mean}, {"sd", sd}}; }

Json bidisperse(const Json& radii, const Json& fractions, const std::string& kind = "number_fractions") {
  return {{"distribution", "bidisperse"}, {"radii", radii}, {kind, fractions}};
}

std::string id_of(const Json& user) { return case_id(resolve_case(user)); }

void expect_error(const Json& user, const std::string& path, const std::string& text) {
  try {
    resolve_case(user);
    ADD_FAILURE() << "resolved: " << user.dump();
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), path) << e.what();
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what() << "\nexpected: " << text;
  }
}

// Every default that is a multiple of a, at reference radius a.
void expect_length_defaults_at(const Json& resolved, double a) {
  const Json& m = resolved["model"];
  EXPECT_NEAR(m["h_min"].get<double>(), 0.01 * a, 1e-15) << m.dump();
  EXPECT_NEAR(m["h_cut"].get<double>(), 0.5 * a, 1e-15);
  EXPECT_NEAR(m["lj"]["sigma"].get<double>(), 1.8 * a, 1e-14);
  EXPECT_NEAR(m["lj"]["cutoff"].get<double>(), 2.5 * 1.8 * a, 1e-14);
  EXPECT_NEAR(m["elastic"]["delta_max"].get<double>(), 0.05 * a, 1e-15);
  EXPECT_NEAR(resolved["run"]["max_overlap_distance"].get<double>(), 0.5 * 2 * a, 1e-15);
}

TEST(SizeDistribution, LognormalResolvesWithItsMeanAsTheReferenceRadius) {
  const Json resolved = resolve_case(shear(lognormal(0.4, 0.08)));
  EXPECT_EQ(resolved["particles"]["radius"], lognormal(0.4, 0.08));
  expect_length_defaults_at(resolved, 0.4);
  const Case c = case_from_resolved(resolved);
  EXPECT_EQ(c.particles.radius, 0.4);
  EXPECT_EQ(c.particles.size_distribution.kind, SizeDistributionKind::lognormal);
  EXPECT_EQ(c.particles.size_distribution.sd, 0.08);
  EXPECT_TRUE(c.particles.radii.empty());
  const Json spheres = resolve_case(shear(lognormal(0.4, 0.08), "sphere"));
  EXPECT_NEAR(spheres["model"]["repulsion"]["range"].get<double>(), 0.12 * 0.4, 1e-15);
  EXPECT_NEAR(spheres["model"]["repulsion"]["kappa"].get<double>(), 50 / 0.4, 1e-12);
}

TEST(SizeDistribution, NoSpreadIsTheMonodisperseCase) {
  EXPECT_EQ(id_of(shear(lognormal(0.4, 0))), id_of(shear(0.4)));
  EXPECT_TRUE(resolve_case(shear(lognormal(0.4, 0.0)))["particles"]["radius"].is_number());
  EXPECT_EQ(id_of(shear(bidisperse({0.4, 0.4}, {0.3, 0.7}))), id_of(shear(0.4)));
  EXPECT_EQ(id_of(shear(bidisperse({0.4, 0.6}, {0.0, 1.0}))), id_of(shear(0.6)));
  EXPECT_EQ(id_of(shear(bidisperse({0.4, 0.6}, {1, 0}, "volume_fractions"))), id_of(shear(0.4)));
  EXPECT_NE(id_of(shear(lognormal(0.4, 0.01))), id_of(shear(0.4)));
}

TEST(SizeDistribution, BidisperseReferenceIsTheNumberMean) {
  const Json resolved = resolve_case(shear(bidisperse({0.6, 0.4}, {0.25, 0.75})));
  // Sorted ascending with their fractions: one mix, one form.
  EXPECT_EQ(resolved["particles"]["radius"], bidisperse({0.4, 0.6}, {0.75, 0.25}));
  EXPECT_EQ(id_of(shear(bidisperse({0.6, 0.4}, {0.25, 0.75}))), id_of(shear(bidisperse({0.4, 0.6}, {0.75, 0.25}))));
  const double a = 0.75 * 0.4 + 0.25 * 0.6;
  expect_length_defaults_at(resolved, a);
  EXPECT_NEAR(case_from_resolved(resolved).particles.radius, a, 1e-15);
}

TEST(SizeDistribution, VolumeFractionsBecomeNumberFractions) {
  // Equal volumes of radii 0.5 and 1: eight small spheres to one large.
  const Json resolved = resolve_case(shear(bidisperse({0.5, 1.0}, {0.5, 0.5}, "volume_fractions")));
  const Json& radius = resolved["particles"]["radius"];
  EXPECT_FALSE(radius.contains("volume_fractions"));
  EXPECT_NEAR(radius["number_fractions"][0].get<double>(), 8.0 / 9, 1e-15);
  EXPECT_NEAR(radius["number_fractions"][1].get<double>(), 1.0 / 9, 1e-15);
  EXPECT_EQ(id_of(shear(radius)), case_id(resolved));
}

TEST(SizeDistribution, ResolvingAResolvedCaseChangesNothing) {
  for (const Json& user :
       {shear(lognormal(0.4, 0.1)), shear(bidisperse({0.3, 0.5}, {0.4, 0.6}, "volume_fractions")),
        Json{{"scene", "shear"},
             {"particles", {{"kind", "sphere"}, {"positions", {{0, 0, 0}, {1.5, 0, 0}}}, {"radii", {0.5, 0.6}}, {"box", 4}}}},
        Json{{"scene", "squeeze"}, {"particles", {{"kind", "bubble"}, {"radii", {0.5, 1.0}}}}},
        Json{{"scene", "shear"},
             {"particles",
              {{"kind", "bubble"}, {"radius", lognormal(0.5, 0.1)}, {"phi", 0.3}, {"box", 6}, {"replicate", 2}}}}}) {
    const Json resolved = resolve_case(user);
    EXPECT_EQ(resolve_case(resolved), resolved) << user.dump();
  }
}

TEST(SizeDistribution, CountBoxHoldsTheDrawnVolumeAtPhiExactly) {
  const Json resolved = resolve_case(shear(lognormal(0.4, 0.12)));
  const double edge = resolved["particles"]["box_lengths"][0];
  ConfigurationRequest request;
  request.radius = 0.4;
  request.sizes = case_from_resolved(resolved).particles.size_distribution;
  request.phi = 0.3;
  request.count = 100;
  request.seed = 5;
  const InitialConfiguration built = build_configuration(request);
  EXPECT_EQ(built.box_lengths.x(), edge);
  EXPECT_NEAR(total_sphere_volume(built.radii) / std::pow(edge, 3), 0.3, 1e-14);
  EXPECT_NEAR(built.phi, 0.3, 1e-14);
  // The radii, and so the box, depend on the seed; the monodisperse box does not.
  Json other_seed = shear(lognormal(0.4, 0.12));
  other_seed["seed"] = 6;
  EXPECT_NE(resolve_case(other_seed)["particles"]["box_lengths"][0].get<double>(), edge);
}

TEST(SizeDistribution, ReplicatedBoxCountsWithTheMeanVolume) {
  Json user = {{"scene", "shear"},
               {"particles", {{"kind", "bubble"}, {"radius", lognormal(0.5, 0.2)}, {"phi", 0.3}, {"box", 6}, {"replicate", 2}}}};
  const Json p = resolve_case(user)["particles"];
  // <a^3> = m^3 (1 + (sd/m)^2)^3 for the lognormal.
  const double per_box = std::round(0.3 * 216 / (sphere_volume(0.5) * std::pow(1 + 0.16, 3)));
  EXPECT_EQ(p["count"], 8 * per_box);
  EXPECT_EQ(p["box_lengths"], Json({12.0, 12.0, 12.0}));
  EXPECT_EQ(p["phi"], 0.3);
}

TEST(SizeDistribution, InvalidDistributionsNameTheirKey) {
  expect_error(shear(lognormal(0, 0.1)), "particles.radius.mean", "must be > 0");
  expect_error(shear(lognormal(0.5, -0.1)), "particles.radius.sd", "must be >= 0");
  expect_error(shear(lognormal(0.5, 0.26)), "particles.radius.sd", "must be <= 0.5 mean");
  expect_error(shear({{"distribution", "lognormal"}, {"mean", 0.5}}), "particles.radius.sd", "required");
  expect_error(shear({{"distribution", "lognormal"}, {"sd", 0.1}}), "particles.radius.mean", "required");
  expect_error(shear({{"distribution", "lognormal"}, {"mean", 0.5}, {"sd", 0.1}, {"mu", 1}}), "particles.radius.mu",
               "unknown key (accepted: distribution, mean, sd)");
  expect_error(shear({{"mean", 0.5}, {"sd", 0.1}}), "particles.radius.distribution", "required");
  expect_error(shear({{"distribution", "gamma"}}), "particles.radius.distribution", "must be one of lognormal, bidisperse");
  expect_error(shear("big"), "particles.radius", "must be a number (> 0) or a size distribution");
  expect_error(shear(-0.5), "particles.radius", "must be > 0");
  expect_error(shear(bidisperse({0.4, 0.6}, {0.3, 0.6})), "particles.radius.number_fractions", "must sum to 1");
  expect_error(shear(bidisperse({0.4, 0.6}, {-0.2, 1.2})), "particles.radius.number_fractions[0]", "must be in [0, 1]");
  expect_error(shear(bidisperse({0.4, 0.6}, {0.5, 0.6}, "volume_fractions")), "particles.radius.volume_fractions",
               "must sum to 1");
  expect_error(shear(bidisperse({0.4}, {0.5, 0.5})), "particles.radius.radii", "must be [a1, a2]");
  expect_error(shear(bidisperse({0.4, 0}, {0.5, 0.5})), "particles.radius.radii[1]", "must be > 0");
  expect_error(shear(bidisperse({0.1, 1.1}, {0.5, 0.5})), "particles.radius.radii", "at most 10 times the smaller");
  Json huge = shear(lognormal(0.5, 0.1));
  huge["particles"]["count"] = 20'000'000;
  expect_error(huge, "particles.count", "at most 10000000 with a size distribution");
  Json both = bidisperse({0.4, 0.6}, {0.5, 0.5});
  both["volume_fractions"] = {0.5, 0.5};
  expect_error(shear(both), "particles.radius", "exactly one of number_fractions or volume_fractions");
  expect_error(shear({{"distribution", "bidisperse"}, {"radii", {0.4, 0.6}}}), "particles.radius",
               "exactly one of number_fractions or volume_fractions");
}

TEST(SizeDistribution, OnlyTheShearSceneTakesOne) {
  expect_error({{"scene", "squeeze"}, {"particles", {{"kind", "bubble"}, {"radius", lognormal(0.5, 0.1)}}}},
               "particles.radius", "give their radii as particles.radii");
  expect_error({{"scene", "push"}, {"particles", {{"kind", "bubble"}, {"radius", lognormal(0.5, 0.1)}}}},
               "particles.radius", "a size distribution needs scene shear");
  // With zero spread it is the plain radius, which every scene takes.
  EXPECT_NO_THROW(resolve_case({{"scene", "push"}, {"particles", {{"kind", "bubble"}, {"radius", lognormal(0.5, 0)}}}}));
}

Json with_positions(const Json& radii) {
  return {{"scene", "shear"},
          {"particles", {{"kind", "sphere"}, {"positions", {{0, 0, 0}, {1.5, 0, 0}, {0, 2, 0}}}, {"radii", radii}, {"box", 5}}}};
}

TEST(ExplicitRadii, WithPositionsTheirMeanIsTheReference) {
  const Json resolved = resolve_case(with_positions({0.4, 0.5, 0.6}));
  const Json& p = resolved["particles"];
  EXPECT_EQ(p["radii"], Json({0.4, 0.5, 0.6}));
  EXPECT_EQ(p["radius"], 0.5);
  EXPECT_NEAR(p["phi"].get<double>(), (sphere_volume(0.4) + sphere_volume(0.5) + sphere_volume(0.6)) / 125, 1e-15);
  EXPECT_NEAR(resolved["model"]["h_cut"].get<double>(), 0.25, 1e-15);
  const Case c = case_from_resolved(resolved);
  EXPECT_EQ(c.particles.radii, (std::vector<double>{0.4, 0.5, 0.6}));
  EXPECT_EQ(c.particles.radius, 0.5);
  // Equal radii are the monodisperse case.
  Json equal = with_positions({0.45, 0.45, 0.45});
  Json plain = equal;
  plain["particles"].erase("radii");
  plain["particles"]["radius"] = 0.45;
  EXPECT_EQ(id_of(equal), id_of(plain));
  EXPECT_FALSE(resolve_case(equal)["particles"].contains("radii"));
}

TEST(ExplicitRadii, SqueezeTakesTheTwoBodies) {
  const Json resolved = resolve_case({{"scene", "squeeze"}, {"particles", {{"kind", "bubble"}, {"radii", {1.0, 0.5}}}}});
  EXPECT_EQ(resolved["particles"]["radii"], Json({1.0, 0.5}));
  EXPECT_EQ(resolved["particles"]["radius"], 0.75);
  EXPECT_EQ(resolved["scene_params"]["initial_gap"], 0.75);  // a multiple of the reference radius
  expect_error({{"scene", "squeeze"}, {"particles", {{"kind", "bubble"}, {"radii", {1.0, 0.5, 0.5}}}}},
               "particles.radii", "the two bodies");
}

TEST(ExplicitRadii, InvalidOrMisplacedNameTheirKey) {
  expect_error(with_positions({0.4, 0.5}), "particles.radii", "one radius per position (3)");
  expect_error(with_positions({0.4, 0.4}), "particles.radii", "one radius per position (3)");
  expect_error(with_positions({0.4, -0.5, 0.6}), "particles.radii[1]", "must be > 0");
  expect_error(with_positions(Json::array()), "particles.radii", "non-empty array");
  Json given_radius = with_positions({0.4, 0.5, 0.6});
  given_radius["particles"]["radius"] = 0.4;
  expect_error(given_radius, "particles.radius", "derived from the mean of particles.radii");
  given_radius["particles"]["radius"] = 0.5;
  EXPECT_NO_THROW(resolve_case(given_radius));
  Json counted = shear(0.5);
  counted["particles"]["radii"] = {0.5, 0.6};
  expect_error(counted, "particles.radii", "only with particles.positions");
  expect_error({{"scene", "push"}, {"particles", {{"kind", "bubble"}, {"radii", {0.5, 0.5, 0.5, 0.6}}}}},
               "particles.radii", "not used by scene push");
}

class ConfigurationFile {
 public:
  explicit ConfigurationFile(const std::string& text)
      : path_((std::filesystem::temp_directory_path() / ("froth-sizes-" + std::to_string(::getpid()) + ".json")).string()) {
    std::ofstream(path_, std::ios::binary) << text;
  }
  ~ConfigurationFile() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

Json from(const std::string& path) { return {{"scene", "shear"}, {"particles", {{"kind", "bubble"}, {"from", path}}}}; }

TEST(FromFileRadii, TheFileGivesRadiiAndPhi) {
  const ConfigurationFile file(R"({"box_lengths": [5, 5, 5], "positions": [[0,0,0],[1.5,0,0],[0,2,0]],
                                   "radii": [0.4, 0.5, 0.9]})");
  const Json resolved = resolve_case(from(file.path()));
  const Json& p = resolved["particles"];
  EXPECT_FALSE(p.contains("radii"));  // in the file, whose hash the case_id covers
  EXPECT_NEAR(p["radius"].get<double>(), 0.6, 1e-15);  // no radius recorded: the mean of its radii
  EXPECT_NEAR(p["phi"].get<double>(), (sphere_volume(0.4) + sphere_volume(0.5) + sphere_volume(0.9)) / 125, 1e-15);
  EXPECT_NEAR(resolved["model"]["h_cut"].get<double>(), 0.3, 1e-15);
  Json object_radius = from(file.path());
  object_radius["particles"]["radius"] = lognormal(0.6, 0.1);
  expect_error(object_radius, "particles.radius", "must be a number with particles.from");
  Json wrong_radius = from(file.path());
  wrong_radius["particles"]["radius"] = 0.5;
  expect_error(wrong_radius, "particles.radius", "must equal the configuration's radius 0.6");
  Json with_radii = from(file.path());
  with_radii["particles"]["radii"] = {0.4, 0.5, 0.9};
  expect_error(with_radii, "particles.radii", "the file gives the radii");
}

TEST(FromFileRadii, RecordedRadiusIsTheDefaultAndBadRadiiAreRefused) {
  const ConfigurationFile recorded(R"({"box_lengths": [5, 5, 5], "positions": [[0,0,0],[1.5,0,0]], "radius": 0.7,
                                       "radii": [0.6, 0.8]})");
  EXPECT_EQ(resolve_case(from(recorded.path()))["particles"]["radius"], 0.7);
  const ConfigurationFile short_radii(R"({"box_lengths": [5, 5, 5], "positions": [[0,0,0],[1.5,0,0]], "radii": [0.6]})");
  expect_error(from(short_radii.path()), "particles.from", "holds 1 radii for 2 particles");
  const ConfigurationFile negative(R"({"box_lengths": [5, 5, 5], "positions": [[0,0,0],[1.5,0,0]], "radii": [0.6, -1]})");
  expect_error(from(negative.path()), "particles.from", "not positive");
}

}  // namespace
}  // namespace froth
