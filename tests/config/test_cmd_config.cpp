#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "engine/config/configuration.hpp"

namespace froth {
namespace {

struct Outcome {
  int exit_code;
  std::string output;  // stdout and stderr
};

Outcome froth_config(const std::string& arguments) {
  const std::string log = (std::filesystem::temp_directory_path() /
                           ("froth_test_cmd_config_" + std::to_string(::getpid()) + ".log"))
                              .string();
  const int status = std::system((std::string(FROTH_BINARY) + " config " + arguments + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  Outcome outcome{WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                  std::string(std::istreambuf_iterator<char>(in), {})};
  std::filesystem::remove(log);
  return outcome;
}

std::string output_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("froth_test_cmd_config_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(FrothConfig, BuildsWritesAndSummarises) {
  const std::string out = output_path("n200.h5");
  const Outcome outcome = froth_config("--phi 0.3 --count 200 --radius 0.7 --seed 4 --out " + out);
  ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
  EXPECT_NE(outcome.output.find("200"), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.output.find("min centre distance"), std::string::npos) << outcome.output;
  const InitialConfiguration c = read_initial_configuration(out);
  EXPECT_EQ(c.positions.size(), 200u);
  EXPECT_EQ(c.radius, 0.7);
  EXPECT_EQ(c.seed, 4u);
  EXPECT_GE(c.min_centre_distance, 1.4);
  std::filesystem::remove(out);
}

TEST(FrothConfig, BadInputExitsTwoWithTheReasonAndWritesNothing) {
  const std::string out = output_path("bad.h5");
  const Outcome dense = froth_config("--phi 0.7 --count 100 --out " + out);
  EXPECT_EQ(dense.exit_code, 2);
  EXPECT_NE(dense.output.find("0.6"), std::string::npos) << dense.output;
  const Outcome both = froth_config("--phi 0.3 --count 100 --box 10 --out " + out);
  EXPECT_EQ(both.exit_code, 2) << both.output;
  const Outcome missing = froth_config("--count 100 --out " + out);
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(FrothConfig, TakesASizeDistributionAsParticlesRadiusDoes) {
  const std::string out = output_path("ln.h5");
  const Outcome outcome = froth_config(
      "--phi 0.4 --count 200 --seed 2 --radius '{\"distribution\": \"lognormal\", \"mean\": 0.6, \"sd\": 0.12}' --out " + out);
  ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
  EXPECT_NE(outcome.output.find("radii                mean 0."), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.output.find("min surface gap"), std::string::npos) << outcome.output;
  const InitialConfiguration c = read_initial_configuration(out);
  EXPECT_EQ(c.radius, 0.6);
  ASSERT_EQ(c.radii.size(), 200u);
  const RadiusStatistics s = radius_statistics(c.radii);
  EXPECT_NE(outcome.output.find(std::to_string(s.max).substr(0, 6)), std::string::npos) << outcome.output;
  std::filesystem::remove(out);
  const Outcome spread = froth_config(
      "--phi 0.4 --count 200 --radius '{\"distribution\": \"lognormal\", \"mean\": 0.6, \"sd\": 0.4}' --out " + out);
  EXPECT_EQ(spread.exit_code, 2) << spread.output;
  EXPECT_NE(spread.output.find("--radius.sd: must be <= 0.5 mean"), std::string::npos) << spread.output;
  const Outcome garbage = froth_config("--phi 0.4 --count 200 --radius big --out " + out);
  EXPECT_EQ(garbage.exit_code, 2) << garbage.output;
  EXPECT_NE(garbage.output.find("--radius"), std::string::npos) << garbage.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace froth
