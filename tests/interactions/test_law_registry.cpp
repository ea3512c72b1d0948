// Every law, one place (issue 17): a direct force law declares its name, JSON keys, defaults,
// validation, factory and known defects next to its formula, and the rest of the code loops over the
// registry. The proof is a toy law that exists only in this test binary: registered here, and
// nowhere else, it is resolved and validated with JSON-path messages, read into the typed case,
// evaluated by the pair pass (force, virial by law, cap count), reported in active_terms,
// eta_r_parts and known_defects, and gone again when unregistered (case_ids unchanged).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/case/case.hpp"
#include "engine/case/presets.hpp"
#include "engine/case/schema_reader.hpp"
#include "engine/dynamics/dynamics.hpp"
#include "engine/interactions/direct_force.hpp"
#include "engine/scenes/scene.hpp"
#include "tests/physics/shear_fixtures.hpp"

namespace froth {
namespace {

// A linear spring on the surface gap: F = k (range - h) for h = r - (a_1 + a_2) < range; at its
// "cap" once the surfaces overlap.
class ToySpring final : public RuntimeDirectLaw {
 public:
  ToySpring(double stiffness, double range) : stiffness_(stiffness), range_(range) {}
  double normal_force(double r, double a_1, double a_2) const override {
    const double h = r - (a_1 + a_2);
    return h < range_ ? stiffness_ * (range_ - h) : 0.0;
  }
  double energy(double r, double a_1, double a_2) const override {
    const double h = r - (a_1 + a_2);
    return h < range_ ? 0.5 * stiffness_ * (range_ - h) * (range_ - h) : 0.0;
  }
  double cutoff(double a_1, double a_2) const override { return a_1 + a_2 + range_; }
  DirectLawReach reach() const override { return {.per_contact_distance = 1.0, .beyond_contact = range_}; }
  bool at_cap(double r, double a_1, double a_2) const override { return r < a_1 + a_2; }

 private:
  double stiffness_, range_;
};

// Everything the toy law needs: this entry (what a compiled-in law's static schema() and
// from_params() declare) and one registration.
RuntimeDirectLawEntry toy_entry() {
  RuntimeDirectLawEntry entry;
  entry.schema = {
      .name = "toy_spring",
      .keys = {"stiffness", "range"},
      .strength_key = "stiffness",
      .switched_on = [](const DirectLawContext& c) -> Json {
        return {{"stiffness", 2.0}, {"range", tidy_default(0.1 * c.radius)}};
      },
      .on_by_default = [](const DirectLawContext&) { return false; },
      .resolve = [](const Json& o, const std::string& path, const DirectLawContext&) -> Json {
        const double stiffness = schema::non_negative(o["stiffness"], path + ".stiffness");
        const double range = schema::positive(o["range"], path + ".range");
        if (stiffness == 0) return nullptr;
        return {{"stiffness", stiffness}, {"range", range}};
      },
      .known_defects = [](const Json&, Json& list) { list.push_back("toy spring (a test-only law)"); }};
  entry.make = [](const Json& p, const Case&) -> std::shared_ptr<const RuntimeDirectLaw> {
    return std::make_shared<ToySpring>(p.at("stiffness").get<double>(), p.at("range").get<double>());
  };
  return entry;
}

// Two bubbles of radius 0.5 at gap `gap` along the xy diagonal (so the pair has a shear stress; the
// toy's range is 0.05 by default), LJ and elastic off.
Json two_bubbles(double gap, const Json& toy) {
  const double offset = (1.0 + gap) / std::sqrt(2.0);
  return {{"scene", "shear"},
          {"particles",
           {{"kind", "bubble"}, {"positions", {{1.0, 1.0, 1.0}, {1.0 + offset, 1.0 + offset, 1.0}}}, {"box", 4.0}}},
          {"model", {{"lj", nullptr}, {"elastic", nullptr}, {"toy_spring", toy}}},
          {"run", {{"strain", 0.01}, {"sample_every", 1}, {"steady_from", 0.0}, {"block_strain", 0.005},
                   {"max_overlap_distance", 0.1}}}};
}

CaseError error_of(const Json& user) {
  try {
    resolve_case(user);
  } catch (const CaseError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a CaseError";
  return CaseError("", "");
}

TEST(DirectLawRegistry, TheCompiledInLawsInEtaRPartsOrder) {
  std::vector<std::string> names;
  for (const DirectLawSchema& law : direct_law_schemas()) names.push_back(law.name);
  EXPECT_EQ(names, (std::vector<std::string>{"lj", "elastic", "repulsion"}));
  RuntimeDirectLawEntry clash = toy_entry();
  clash.schema.name = "lj";
  EXPECT_THROW(ScopedDirectLawRegistration{clash}, std::invalid_argument) << "one law per name";
}

TEST(DirectLawRegistry, AToyLawIsResolvedAndValidatedFromItsSchema) {
  const ScopedDirectLawRegistration toy(toy_entry());
  // Off by default (null in the resolved case, like lj for spheres), on when the case gives it.
  EXPECT_TRUE(resolve_case(two_bubbles(0.02, nullptr))["model"]["toy_spring"].is_null());
  EXPECT_TRUE(resolve_case({{"scene", "shear"}, {"particles", {{"kind", "sphere"}, {"phi", 0.1}, {"count", 10}}}})
                  ["model"]["toy_spring"]
                      .is_null());
  EXPECT_EQ(resolve_case(two_bubbles(0.02, {{"stiffness", 3}}))["model"]["toy_spring"],
            Json({{"stiffness", 3.0}, {"range", 0.05}}));
  EXPECT_TRUE(resolve_case(two_bubbles(0.02, {{"stiffness", 0}}))["model"]["toy_spring"].is_null()) << "zero is off";
  EXPECT_TRUE(preset_defaults("corrected", ParticleKind::bubble, 0.5)["model"]["toy_spring"].is_null());
  EXPECT_EQ(direct_force_templates("published", ParticleKind::sphere, 0.5)["toy_spring"]["range"], 0.05);
  // Its validation names the JSON path and the accepted range.
  const CaseError range = error_of(two_bubbles(0.02, {{"range", -1}}));
  EXPECT_EQ(range.path(), "model.toy_spring.range");
  EXPECT_NE(std::string(range.what()).find("> 0"), std::string::npos) << range.what();
  EXPECT_EQ(error_of(two_bubbles(0.02, {{"springiness", 1}})).path(), "model.toy_spring.springiness");
  EXPECT_EQ(error_of(two_bubbles(0.02, 7)).path(), "model.toy_spring");
  // The typed case carries its parameters.
  const Case c = load_case(two_bubbles(0.02, {{"stiffness", 3}}));
  ASSERT_TRUE(c.model.direct_force("toy_spring"));
  EXPECT_EQ(c.model.direct_force("toy_spring")->at("stiffness"), 3.0);
  const auto laws = make_direct_forces(c);
  ASSERT_EQ(laws.size(), 1u);
  EXPECT_EQ(laws[0]->name(), "toy_spring");
  EXPECT_DOUBLE_EQ(laws[0]->normal_force(1.02), 3.0 * (0.05 - 0.02));
}

TEST(DirectLawRegistry, TheToyLawGoesThroughThePairPassWithItsVirialAndCap) {
  const ScopedDirectLawRegistration toy(toy_entry());
  for (const double gap : {0.02, -0.01}) {
    const Case c = load_case(two_bubbles(gap, {{"stiffness", 3}}));
    Dynamics d(c, testing::box_of(c), c.particles.positions);
    EXPECT_EQ(d.active_terms()["toy_spring"], true);
    EXPECT_EQ(d.active_terms()["lj"], false);
    d.step(/*measure_stress=*/true);
    // Virial r (x) f_12 / V of the one pair: r = (1 + gap) n, f on 1 = -F n, n = (1, 1, 0) / sqrt 2.
    const double force = 3.0 * (0.05 - gap);
    ASSERT_TRUE(d.stress().direct.count("toy_spring"));
    EXPECT_NEAR(d.stress().direct.at("toy_spring")(0, 1), -0.5 * (1.0 + gap) * force / 64.0, 1e-14);
    EXPECT_EQ(d.pair_statistics().pairs_at_cap, gap < 0 ? 1 : 0);
  }
}

TEST(DirectLawRegistry, TheToyLawReachesTheShearResult) {
  Json plain = two_bubbles(0.02, nullptr);
  plain["model"].erase("toy_spring");
  const std::string id_before = load_case(plain).case_id;
  {
    const ScopedDirectLawRegistration toy(toy_entry());
    const Case c = load_case(two_bubbles(0.02, {{"stiffness", 3}}));
    const Json result = run_shear_scene(c, RunContext{});
    ASSERT_EQ(result["status"], "ok") << result["reason"];
    EXPECT_TRUE(result["eta_r_parts"]["toy_spring"].is_number());
    EXPECT_NE(result["eta_r_parts"]["toy_spring"].get<double>(), 0.0);
    EXPECT_EQ(result["active_terms"]["toy_spring"], true);
    const Json& defects = result["known_defects"];
    EXPECT_NE(std::find(defects.begin(), defects.end(), Json("toy spring (a test-only law)")), defects.end());
    // Without the law switched on its part is 0, as lj's is for spheres.
    const Json off = run_shear_scene(load_case(two_bubbles(0.02, nullptr)), RunContext{});
    EXPECT_EQ(off["eta_r_parts"]["toy_spring"], 0.0);
    // While registered, every resolved case carries model.toy_spring (null when off).
    EXPECT_NE(load_case(plain).case_id, id_before);
  }
  // Unregistered: the key is unknown again and the other cases' resolved text (and id) is as before.
  EXPECT_EQ(error_of(two_bubbles(0.02, nullptr)).path(), "model.toy_spring");
  EXPECT_FALSE(resolve_case(plain)["model"].contains("toy_spring"));
  EXPECT_EQ(load_case(plain).case_id, id_before);
}

}  // namespace
}  // namespace froth
