#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "db/store.hpp"
#include "sweep/campaign.hpp"
#include "sweep/tradeoff.hpp"
#include "tests/common/run_froth.hpp"

using namespace froth::sweep;
using froth::db::CaseOutcome;
using froth::db::CaseStatus;

namespace {

// Two systems (bubble phi 0.3, sphere phi 0.3), a count knob and an integrator knob (object values).
Json study_definition() {
  return Json::parse(R"({
    "name": "study", "base": {"scene": "shear", "particles": {"kind": "bubble", "count": 400},
                              "run": {"integrator": "midpoint", "dt": 0.001}},
    "sweeps": [
      {"particles.phi": [0.3]},
      {"particles.kind": ["sphere"], "particles.phi": [0.3]},
      {"particles.kind": ["bubble", "sphere"], "particles.phi": [0.3], "particles.count": [100, 200]},
      {"particles.kind": ["bubble"], "particles.phi": [0.3],
       "run": [{"integrator": "euler"}, {"integrator": "inertial", "density": 4}]}],
    "replicas": 2,
    "reference": {"system": ["particles.kind", "particles.phi"], "sweeps": [0, 1]}})");
}

CaseOutcome outcome(int sweep_index, const std::string& kind, int count, const std::string& integrator, int seed,
                    CaseStatus status, std::optional<double> eta_r, double stderr_value, double cpu_seconds) {
  CaseOutcome o;
  o.resolved = {{"seed", seed},
                {"particles", {{"kind", kind}, {"phi", 0.3}, {"count", count}}},
                {"run", {{"integrator", integrator}, {"density", integrator == "inertial" ? 4.0 : 1.0}, {"dt", 0.001}}}};
  o.case_id = o.resolved.dump();
  o.user_case = o.resolved;
  o.sweep_index = sweep_index;
  o.replica = seed - 1;
  o.status = status;
  if (status == CaseStatus::done) {
    o.eta_r = eta_r;
    o.eta_r_stderr = stderr_value;
    o.cpu_seconds = cpu_seconds;
    o.steps = 1000;
    o.solver_iterations_total = 20000;
  }
  if (status == CaseStatus::failed) o.error = "overlap: pair 3-7 at 0.4 d";
  return o;
}

// Each setting twice (seeds 1, 2) with the same eta_r, so the replica scatter is 0 and the error is
// the propagated 0.01 / sqrt(2).
void add_pair(std::vector<CaseOutcome>& outcomes, int sweep_index, const std::string& kind, int count,
              const std::string& integrator, std::optional<double> eta_r, double cpu_seconds,
              CaseStatus second = CaseStatus::done) {
  outcomes.push_back(outcome(sweep_index, kind, count, integrator, 1, CaseStatus::done, eta_r, 0.01, cpu_seconds));
  outcomes.push_back(outcome(sweep_index, kind, count, integrator, 2, second, eta_r, 0.01, cpu_seconds));
}

std::vector<CaseOutcome> study_outcomes() {
  std::vector<CaseOutcome> outcomes;
  add_pair(outcomes, 0, "bubble", 400, "midpoint", 2.0, 40);
  add_pair(outcomes, 1, "sphere", 400, "midpoint", 3.0, 50);
  add_pair(outcomes, 2, "bubble", 100, "midpoint", 2.2, 10);   // 10 % off: disagrees
  add_pair(outcomes, 2, "bubble", 200, "midpoint", 2.03, 20);  // 1.5 %: agrees
  add_pair(outcomes, 2, "sphere", 100, "midpoint", 2.9, 12, CaseStatus::failed);
  add_pair(outcomes, 2, "sphere", 200, "midpoint", 2.95, 25, CaseStatus::queued);
  add_pair(outcomes, 3, "bubble", 400, "euler", 2.01, 20);
  add_pair(outcomes, 3, "bubble", 400, "inertial", 2.02, 5);
  return outcomes;
}

const TradeoffKnob& knob_named(const TradeoffSystem& system, const std::string& name) {
  for (const TradeoffKnob& knob : system.knobs)
    if (knob.name == name) return knob;
  throw std::runtime_error("no knob " + name);
}

std::string run_froth(const std::string& arguments, int& exit_code) {
  const froth::testing::CommandOutput output = froth::testing::run_froth(arguments);
  exit_code = output.code;
  return output.text;
}

}  // namespace

TEST(TradeoffAgreement, TwoPercentWinsWhenTheErrorsAreSmall) {
  const Agreement close = compare_to_reference(2.03, 0.01, 2.0, 0.01);
  EXPECT_NEAR(close.difference, 0.03, 1e-12);
  EXPECT_NEAR(close.difference_percent, 1.5, 1e-9);
  EXPECT_NEAR(*close.combined_stderr, std::sqrt(2e-4), 1e-12);
  EXPECT_NEAR(*close.difference_sigmas, 0.03 / std::sqrt(2e-4), 1e-9);
  EXPECT_NEAR(close.allowed, 0.04, 1e-12);
  EXPECT_TRUE(close.agrees);
  EXPECT_FALSE(compare_to_reference(2.05, 0.01, 2.0, 0.01).agrees);  // 2.5 % and 3.5 se
  EXPECT_FALSE(compare_to_reference(1.95, 0.01, 2.0, 0.01).agrees);  // either sign
}

TEST(TradeoffAgreement, OneCombinedStandardErrorWinsWhenTheErrorsAreLarge) {
  // se 0.04 and 0.03 combine to 0.05 > 2 % of 2 (0.04).
  const Agreement inside = compare_to_reference(2.049, 0.04, 2.0, 0.03);
  EXPECT_NEAR(inside.allowed, 0.05, 1e-12);
  EXPECT_TRUE(inside.agrees);
  EXPECT_FALSE(compare_to_reference(2.051, 0.04, 2.0, 0.03).agrees);
  // A custom rule: 1 % or two standard errors.
  EXPECT_TRUE(compare_to_reference(2.09, 0.04, 2.0, 0.03, {0.01, 2.0}).agrees);
  EXPECT_FALSE(compare_to_reference(2.11, 0.04, 2.0, 0.03, {0.01, 2.0}).agrees);
}

TEST(TradeoffAgreement, AnUnknownErrorLeavesOnlyTheRelativeBound) {
  const Agreement a = compare_to_reference(2.05, std::nullopt, 2.0, 0.5);
  EXPECT_FALSE(a.combined_stderr.has_value());
  EXPECT_FALSE(a.difference_sigmas.has_value());
  EXPECT_NEAR(a.allowed, 0.04, 1e-12);
  EXPECT_FALSE(a.agrees);
}

TEST(TradeoffReplicas, TheLargerOfScatterAndPropagatedErrors) {
  auto done = [](double eta, double se) {
    CaseOutcome o;
    o.status = CaseStatus::done;
    o.eta_r = eta;
    o.eta_r_stderr = se;
    o.cpu_seconds = eta * 10;
    return o;
  };
  const CaseOutcome a = done(2.0, 0.01), b = done(2.2, 0.01);
  const ReplicaMean scattered = combine_replicas({&a, &b});
  EXPECT_EQ(scattered.status, SettingStatus::done);
  EXPECT_NEAR(*scattered.eta_r, 2.1, 1e-12);
  EXPECT_NEAR(*scattered.eta_r_stderr, 0.1, 1e-12);  // scatter sqrt(0.02 / 1 / 2) beats sqrt(2e-4) / 2
  EXPECT_NEAR(*scattered.cpu_seconds, 21, 1e-9);
  const CaseOutcome c = done(2.0, 0.1), d = done(2.002, 0.1);
  EXPECT_NEAR(*combine_replicas({&c, &d}).eta_r_stderr, std::sqrt(0.02) / 2, 1e-12);
  EXPECT_NEAR(*combine_replicas({&c}).eta_r_stderr, 0.1, 1e-12);  // one replica: its own error
}

TEST(TradeoffReplicas, FailedOrPendingReplicasGiveNoNumber) {
  CaseOutcome ok;
  ok.status = CaseStatus::done;
  ok.eta_r = 2.0;
  ok.eta_r_stderr = 0.01;
  CaseOutcome failed;
  failed.status = CaseStatus::failed;
  failed.error = "overlap";
  CaseOutcome running;
  running.status = CaseStatus::running;
  CaseOutcome nan_result;  // done, but eta_r was not finite (stored as NULL)
  nan_result.status = CaseStatus::done;

  const ReplicaMean with_failure = combine_replicas({&ok, &failed});
  EXPECT_EQ(with_failure.status, SettingStatus::failed);
  EXPECT_FALSE(with_failure.eta_r.has_value());
  EXPECT_FALSE(with_failure.cpu_seconds.has_value());
  EXPECT_EQ(with_failure.error, "overlap");
  EXPECT_EQ(with_failure.replicas_done, 1);
  EXPECT_EQ(with_failure.replicas_failed, 1);

  const ReplicaMean unfinished = combine_replicas({&ok, &running});
  EXPECT_EQ(unfinished.status, SettingStatus::pending);
  EXPECT_FALSE(unfinished.eta_r.has_value());

  const ReplicaMean not_finite = combine_replicas({&ok, &nan_result});
  EXPECT_EQ(not_finite.status, SettingStatus::failed);
  EXPECT_FALSE(not_finite.eta_r.has_value());
}

TEST(TradeoffCheapest, CheapestAmongTheDoneAndAgreeing) {
  auto setting = [](double cpu, bool agrees, SettingStatus status = SettingStatus::done) {
    TradeoffSetting s;
    s.mean.status = status;
    s.mean.cpu_seconds = cpu;
    s.agreement = Agreement{};
    s.agreement->agrees = agrees;
    return s;
  };
  std::vector<TradeoffSetting> settings = {setting(40, true), setting(5, false), setting(20, true), setting(25, true),
                                           setting(1, true, SettingStatus::failed)};
  EXPECT_EQ(cheapest_agreeing(settings), std::optional<std::size_t>(2));
  settings[2].agreement.reset();  // not compared (e.g. the reference is pending)
  EXPECT_EQ(cheapest_agreeing(settings), std::optional<std::size_t>(3));
  EXPECT_EQ(cheapest_agreeing({setting(5, false)}), std::nullopt);
}

TEST(Tradeoff, PerSystemAndKnobAgainstTheReference) {
  const Campaign campaign = parse_campaign(study_definition());
  const std::vector<CaseOutcome> outcomes = study_outcomes();
  const auto systems = build_tradeoff(campaign, outcomes);
  ASSERT_EQ(systems.size(), 2u);
  EXPECT_EQ(systems[0].label, "bubble phi=0.3");
  EXPECT_EQ(systems[1].label, "sphere phi=0.3");
  EXPECT_NEAR(*systems[0].reference.eta_r, 2.0, 1e-12);

  const TradeoffKnob& count = knob_named(systems[0], "particles.count");
  ASSERT_EQ(count.settings.size(), 3u);  // sorted by value, the reference among them
  EXPECT_EQ(count.settings[0].label, "100");
  EXPECT_EQ(count.settings[1].label, "200");
  EXPECT_EQ(count.settings[2].label, "400");
  EXPECT_TRUE(count.settings[2].is_reference);
  EXPECT_FALSE(count.settings[0].agreement->agrees);
  EXPECT_TRUE(count.settings[1].agreement->agrees);
  EXPECT_NEAR(*count.settings[1].cost_vs_reference, 0.5, 1e-12);
  EXPECT_FALSE(count.settings[0].cheapest_agreeing);
  EXPECT_TRUE(count.settings[1].cheapest_agreeing);
  EXPECT_FALSE(count.settings[2].cheapest_agreeing);

  const TradeoffKnob& integrator = knob_named(systems[0], "run.{density,integrator}");
  ASSERT_EQ(integrator.settings.size(), 3u);  // not numeric: reference first, then in order
  EXPECT_EQ(integrator.settings[0].label, "density=1.0 integrator=midpoint");
  EXPECT_EQ(integrator.settings[1].label, "density=1.0 integrator=euler");
  EXPECT_EQ(integrator.settings[2].label, "density=4.0 integrator=inertial");
  EXPECT_TRUE(integrator.settings[2].cheapest_agreeing);

  // Spheres: one setting failed, one pending: no numbers, and the reference is the cheapest that agrees.
  const TradeoffKnob& sphere_count = knob_named(systems[1], "particles.count");
  ASSERT_EQ(sphere_count.settings.size(), 3u);
  EXPECT_EQ(sphere_count.settings[0].mean.status, SettingStatus::failed);
  EXPECT_FALSE(sphere_count.settings[0].mean.eta_r.has_value());
  EXPECT_FALSE(sphere_count.settings[0].agreement.has_value());
  EXPECT_EQ(sphere_count.settings[1].mean.status, SettingStatus::pending);
  EXPECT_FALSE(sphere_count.settings[1].agreement.has_value());
  EXPECT_TRUE(sphere_count.settings[2].is_reference);
  EXPECT_TRUE(sphere_count.settings[2].cheapest_agreeing);
}

TEST(Tradeoff, ReferenceDetectionErrors) {
  const Campaign campaign = parse_campaign(study_definition());
  {  // the sphere reference is missing
    std::vector<CaseOutcome> outcomes = study_outcomes();
    std::erase_if(outcomes, [](const CaseOutcome& o) { return o.sweep_index == 1; });
    try {
      build_tradeoff(campaign, outcomes);
      FAIL() << "expected a ReferenceError";
    } catch (const ReferenceError& error) {
      EXPECT_NE(std::string(error.what()).find("system sphere phi=0.3 has no reference case"), std::string::npos)
          << error.what();
    }
  }
  {  // two different reference cases for one system
    std::vector<CaseOutcome> outcomes = study_outcomes();
    outcomes.push_back(outcome(0, "bubble", 300, "midpoint", 1, CaseStatus::done, 2.0, 0.01, 30));
    EXPECT_THROW(build_tradeoff(campaign, outcomes), ReferenceError);
  }
  {  // a system path the resolved cases do not have
    Json definition = study_definition();
    definition["reference"]["system"] = {"particles.kind", "particles.shape"};
    EXPECT_THROW(build_tradeoff(parse_campaign(definition), study_outcomes()), ReferenceError);
  }
  Json without = study_definition();
  without.erase("reference");
  EXPECT_THROW(build_tradeoff(parse_campaign(without), study_outcomes()), CampaignError);
}

TEST(Tradeoff, ReferenceBlockIsValidated) {
  auto error_of = [](const std::function<void(Json&)>& edit) {
    Json definition = study_definition();
    edit(definition);
    try {
      parse_campaign(definition);
    } catch (const CampaignError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of([](Json&) {}), "no error");
  EXPECT_NE(error_of([](Json& d) { d["reference"]["sweeps"] = {1}; }).find("reference.sweeps[0]: the reference entries must be the first"),
            std::string::npos);
  EXPECT_NE(error_of([](Json& d) { d["reference"]["sweeps"] = {0, 1, 2, 3}; }).find("leaves no sweep entry"), std::string::npos);
  EXPECT_NE(error_of([](Json& d) { d["reference"]["system"] = Json::array(); }).find("reference.system"), std::string::npos);
  EXPECT_NE(error_of([](Json& d) { d["reference"]["knobs"] = 1; }).find("reference.knobs: unknown key"), std::string::npos);
  EXPECT_NE(error_of([](Json& d) { d["sweeps"].push_back({{"particles.phi", {0.5}}}); }).find("sweeps[4]: varies no knob"),
            std::string::npos);
}

TEST(Tradeoff, ShippedFidelityCampaignsResolveWithAReferencePerSystem) {
  for (const char* file : {"campaigns/fidelity.json", "campaigns/fidelity-quick.json"}) {
    std::ifstream in(std::string(FROTH_SOURCE_DIR) + "/" + file);
    const Campaign campaign = parse_campaign(Json::parse(in));
    const auto cases = expand_and_resolve(campaign, engine_resolver());  // also checks the reference block
    std::vector<CaseOutcome> outcomes;
    for (const ResolvedCase& c : cases) {
      CaseOutcome o;
      o.case_id = c.case_id;
      o.resolved = c.resolved;
      o.user_case = c.expanded.user_case;
      o.sweep_index = c.expanded.sweep_index;
      outcomes.push_back(std::move(o));
    }
    const auto systems = build_tradeoff(campaign, outcomes);
    ASSERT_EQ(systems.size(), 3u) << file;
    EXPECT_EQ(systems[0].label, "bubble phi=0.3");
    EXPECT_EQ(systems[1].label, "bubble phi=0.5");
    EXPECT_EQ(systems[2].label, "sphere phi=0.3");
    EXPECT_EQ(systems[0].knobs.size(), 8u) << file;  // N, strain, dt, integrator, h_min, h_cut, tolerance, squeeze
    EXPECT_EQ(knob_named(systems[2], "model.lubrication").settings.size(), 2u);
    EXPECT_EQ(systems[0].reference.replicas, campaign.replicas);
  }
}

TEST(Tradeoff, TableCommandReportsATemporaryDatabase) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("froth-tradeoff-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path db_path = dir / "t.db";
  {
    const froth::db::Database database(db_path, froth::db::OpenMode::read_write);
    const Json definition = study_definition();
    std::vector<froth::db::Membership> members;
    const std::vector<CaseOutcome> outcomes = study_outcomes();
    for (const CaseOutcome& o : outcomes) members.push_back({o.case_id, o.resolved, o.user_case, o.sweep_index, o.replica});
    froth::db::record_campaign(database, {"study", "", definition, std::nullopt}, members);
    for (const CaseOutcome& o : outcomes) {
      if (o.status == CaseStatus::done)
        froth::db::ingest_result(database, o.case_id,
                                 {{"eta_r", *o.eta_r}, {"eta_r_stderr", *o.eta_r_stderr}, {"cpu_seconds", *o.cpu_seconds},
                                  {"wall_seconds", 2 * *o.cpu_seconds}, {"steps", 1000},
                                  {"solver", {{"iterations_mean", 20.0}, {"iterations_total", 20000}}}},
                                 2 * *o.cpu_seconds);
      if (o.status == CaseStatus::failed) froth::db::mark_failed(database, o.case_id, {*o.error, "exit 1", "", {}, 1.0});
    }
  }
  int code = -1;
  const std::string md = run_froth("table study --tradeoff --db " + db_path.string(), code);
  EXPECT_EQ(code, 0) << md;
  // Each replica's 0.01 propagates to 0.01 / sqrt(2) per setting; the pair combines to 0.01, so a
  // difference of 0.03 is 1.5 % and 3 standard errors (agreeing by the 2 % bound).
  const std::size_t row = md.find("| bubble phi=0.3 | particles.count ");
  ASSERT_NE(row, std::string::npos) << md;
  const std::size_t row_200 = md.find("| 200 ", row);
  ASSERT_NE(row_200, std::string::npos) << md;
  const std::string line = md.substr(row_200, md.find('\n', row_200) - row_200);
  for (const char* cell : {"2.0300 ± 0.0071", "+1.50", "+3.00", "yes", "0.50", "20000", "◀ cheapest"})
    EXPECT_NE(line.find(cell), std::string::npos) << cell << " not in: " << line;
  EXPECT_NE(md.find("failed (1 of 2: overlap: pair 3-7 at 0.4 d)"), std::string::npos) << md;
  EXPECT_NE(md.find("pending (1 of 2 done)"), std::string::npos) << md;

  const std::string json_text = run_froth("table study --tradeoff --format json --db " + db_path.string(), code);
  EXPECT_EQ(code, 0) << json_text;
  const Json report = Json::parse(json_text);
  const Json& bubble_count = report["systems"][0]["knobs"][0];
  EXPECT_EQ(bubble_count["knob"], "particles.count");
  EXPECT_EQ(bubble_count["settings"][1]["setting"], "200");
  EXPECT_TRUE(bubble_count["settings"][1]["cheapest_agreeing"].get<bool>());
  EXPECT_NEAR(bubble_count["settings"][1]["cost_vs_reference"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(bubble_count["settings"][1]["solver_iterations_total"].get<double>(), 20000, 1e-9);
  const Json& failed = report["systems"][1]["knobs"][0]["settings"][0];
  EXPECT_EQ(failed["status"], "failed");
  EXPECT_TRUE(failed["eta_r"].is_null());
  EXPECT_TRUE(failed["agreement"].is_null());

  const std::string csv = run_froth("table study --tradeoff --format csv --db " + db_path.string(), code);
  EXPECT_EQ(code, 0);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "system,knob,setting,eta_r,diff %,diff / se,agrees,CPU s,cost x ref,steps,solver iterations,cheapest agreeing");

  // No reference block: a clear refusal, exit 2.
  const std::string plain = run_froth("table nosuch --tradeoff --db " + db_path.string(), code);
  EXPECT_EQ(code, 2);
  fs::remove_all(dir);
}
