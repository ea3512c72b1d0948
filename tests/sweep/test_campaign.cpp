#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "engine/case/case.hpp"
#include "sweep/campaign.hpp"
#include "sweep/resolver.hpp"

using namespace froth::sweep;
using froth::CaseError;

namespace {

// A stand-in for the engine: fills the seed (7), rejects a negative LJ epsilon and LJ on spheres.
CaseResolver stub_resolver() {
  CaseResolver resolver;
  resolver.resolve = [](const Json& user_case) {
    Json resolved = user_case;
    if (!resolved.contains("seed")) resolved["seed"] = 7;
    if (const Json* epsilon = find_at_path(resolved, "model.lj.epsilon"); epsilon && epsilon->get<double>() < 0)
      throw CaseError("model.lj.epsilon", "must be >= 0");
    if (const Json* kind = find_at_path(resolved, "particles.kind"); kind && *kind == "sphere" &&
        find_at_path(resolved, "model.elastic"))
      throw CaseError("model.elastic", "is for bubbles only");
    return resolved;
  };
  resolver.case_id = [](const Json& resolved) { return resolved.dump(); };
  return resolver;
}

Json figure10_like() {
  return Json::parse(R"({
    "name": "f10", "base": {"scene": "shear", "particles": {"kind": "bubble", "count": 10},
                            "model": {"lj": {"epsilon": 0.008, "sigma": 0.9, "cutoff": 2.0}}},
    "sweeps": [
      {"particles.phi": [0.1, 0.2, 0.3], "model.lj": [{"epsilon": 0.001}, {"epsilon": 0.1, "sigma": 0.85}]},
      {"particles.kind": ["sphere"], "particles.phi": [0.1, 0.2]}],
    "fit": {"x": "particles.phi"}})");
}

}  // namespace

TEST(Campaign, SweepsAreCartesianProductsUnitedInOrder) {
  const auto cases = expand_campaign(parse_campaign(figure10_like()));
  ASSERT_EQ(cases.size(), 3u * 2u + 2u);
  // Axes in key order (model.lj before particles.phi), the last fastest.
  EXPECT_EQ(cases[0].user_case["model"]["lj"]["epsilon"], 0.001);
  EXPECT_EQ(cases[0].user_case["particles"]["phi"], 0.1);
  EXPECT_EQ(cases[1].user_case["particles"]["phi"], 0.2);
  EXPECT_EQ(cases[3].user_case["model"]["lj"]["epsilon"], 0.1);
  EXPECT_EQ(cases[6].sweep_index, 1);
  EXPECT_EQ(cases[7].user_case["particles"]["kind"], "sphere");
  std::set<std::string> distinct;
  for (const auto& expanded : cases) distinct.insert(expanded.user_case.dump());
  EXPECT_EQ(distinct.size(), cases.size());
}

TEST(Campaign, ObjectValuesMergeScalarsAndArraysReplace) {
  const auto cases = expand_campaign(parse_campaign(figure10_like()));
  const Json& lj = cases[3].user_case["model"]["lj"];
  EXPECT_EQ(lj["epsilon"], 0.1);
  EXPECT_EQ(lj["sigma"], 0.85);
  EXPECT_EQ(lj["cutoff"], 2.0);  // kept from the base
  EXPECT_EQ(cases[0].user_case["model"]["lj"]["sigma"], 0.9);
  Json target = {{"particles", {{"positions", {{0, 0, 0}, {1, 1, 1}}}}}};
  apply_at_path(target, "particles.positions", Json::array({Json::array({2, 2, 2})}));
  EXPECT_EQ(target["particles"]["positions"].size(), 1u);
  apply_at_path(target, "model.lj", nullptr);  // null replaces: turns the force off
  EXPECT_TRUE(target["model"]["lj"].is_null());
}

TEST(Campaign, ReplicasGetConsecutiveSeedsFromTheResolvedSeed) {
  Json definition = figure10_like();
  definition["replicas"] = 3;
  const auto cases = expand_and_resolve(parse_campaign(definition), stub_resolver());
  ASSERT_EQ(cases.size(), 8u * 3u);
  EXPECT_EQ(cases[0].resolved["seed"], 7);
  EXPECT_EQ(cases[1].resolved["seed"], 8);
  EXPECT_EQ(cases[2].resolved["seed"], 9);
  EXPECT_EQ(cases[2].expanded.replica, 2);
  EXPECT_EQ(cases[3].resolved["seed"], 7);
  EXPECT_NE(cases[0].case_id, cases[1].case_id);
}

TEST(Campaign, TheSameCaseTwiceIsKeptOnce) {
  Json definition = figure10_like();
  definition["sweeps"].push_back({{"particles.kind", {"sphere"}}, {"particles.phi", {0.2, 0.4}}});
  const auto cases = expand_and_resolve(parse_campaign(definition), stub_resolver());
  EXPECT_EQ(cases.size(), 8u + 1u);
}

TEST(Campaign, CaseErrorsNameTheCampaignPath) {
  Json definition = figure10_like();
  definition["sweeps"][0]["model.lj"].push_back({{"epsilon", -1}});
  try {
    expand_and_resolve(parse_campaign(definition), stub_resolver());
    FAIL() << "expected a CampaignError";
  } catch (const CampaignError& error) {
    // Reported once although three phi values hit it.
    EXPECT_EQ(std::string(error.what()), "sweeps[0][\"model.lj\"][2].epsilon: must be >= 0 [3 cases]");
  }
}

TEST(Campaign, BaseErrorsNameTheBasePathAndTheSweptValues) {
  Json definition = figure10_like();
  definition["base"]["model"]["elastic"] = {{"E", 100}};
  try {
    expand_and_resolve(parse_campaign(definition), stub_resolver());
    FAIL() << "expected a CampaignError";
  } catch (const CampaignError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind("base.model.elastic (in the case from sweeps[1]: particles.kind=\"sphere\", "
                            "particles.phi=0.1): is for bubbles only [2 cases]", 0), 0u) << message;
  }
}

TEST(Campaign, StructuralErrorsNameTheirPath) {
  auto message_of = [](const Json& definition) {
    try {
      parse_campaign(definition);
    } catch (const CampaignError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  Json definition = figure10_like();
  definition["sweeps"][0]["particles.phi"] = 0.1;
  EXPECT_EQ(message_of(definition), "sweeps[0][\"particles.phi\"]: must be a non-empty array of values");
  definition = figure10_like();
  definition["replicas"] = 0;
  EXPECT_EQ(message_of(definition), "replicas: must be an integer in [1, 100000] (got 0)");
  definition = figure10_like();
  definition["sweep"] = Json::array();
  EXPECT_EQ(message_of(definition).rfind("sweep: unknown key", 0), 0u);
  definition = figure10_like();
  definition.erase("name");
  EXPECT_EQ(message_of(definition).rfind("name: required", 0), 0u);
}

TEST(Campaign, EngineResolverMapsItsErrorsToo) {
  Json definition = figure10_like();
  definition["base"]["run"] = {{"strain", 2}};
  definition["sweeps"][0]["model.lj"].push_back({{"epsilon", -1}});
  try {
    expand_and_resolve(parse_campaign(definition), engine_resolver());
    FAIL() << "expected a CampaignError";
  } catch (const CampaignError& error) {
    EXPECT_NE(std::string(error.what()).find("sweeps[0][\"model.lj\"][2].epsilon: "), std::string::npos) << error.what();
  }
}

TEST(Campaign, FitWeightingDefaultsToThePapersOrdinaryLeastSquares) {
  EXPECT_EQ(parse_campaign(figure10_like()).fit.weighting, FitWeighting::none);
  Json definition = figure10_like();
  definition["fit"]["weighting"] = "stderr";
  EXPECT_EQ(parse_campaign(definition).fit.weighting, FitWeighting::by_stderr);
  for (const Json& bad : {Json("ols"), Json(1), Json(nullptr)}) {
    definition["fit"]["weighting"] = bad;
    try {
      parse_campaign(definition);
      ADD_FAILURE() << "accepted fit.weighting " << bad.dump();
    } catch (const CampaignError& error) {
      EXPECT_EQ(error.path(), "fit.weighting");
      EXPECT_NE(std::string(error.what()).find("\"stderr\""), std::string::npos);
    }
  }
}

TEST(Campaign, FitFormNoneLeavesPointsUnfitted) {
  Json definition = figure10_like();
  EXPECT_EQ(parse_campaign(definition).fit.form, FitForm::quadratic);
  definition["fit"]["form"] = "none";
  EXPECT_EQ(parse_campaign(definition).fit.form, FitForm::none);
  definition["fit"]["form"] = "log";
  try {
    parse_campaign(definition);
    ADD_FAILURE() << "accepted fit.form log";
  } catch (const CampaignError& error) {
    EXPECT_EQ(error.path(), "fit.form");
  }
}

// Every campaign froth ships must run as it stands: a broken file in campaigns/ would fail a user's
// first command, before anything tells them why.
TEST(Campaign, EveryShippedCampaignExpandsAndResolvesWithTheEngine) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(FROTH_SOURCE_DIR) + "/campaigns")) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    std::ifstream in(entry.path());
    SCOPED_TRACE(entry.path().filename().string());
    std::vector<ResolvedCase> cases;
    EXPECT_NO_THROW(cases = expand_and_resolve(parse_campaign(Json::parse(in)), engine_resolver()));
    EXPECT_FALSE(cases.empty());
    std::set<std::string> ids;
    for (const ResolvedCase& c : cases) ids.insert(c.case_id);
    EXPECT_EQ(ids.size(), cases.size());  // distinct cases, each once
  }
  EXPECT_GE(files, 15);  // the directory was found and read
}
