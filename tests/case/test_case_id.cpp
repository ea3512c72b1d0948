// case_id: one id per physical case however it is written, a new id for any change (physics.md 13).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "engine/case/case.hpp"
#include "engine/case/configuration_file.hpp"

namespace froth {
namespace {

Json base_case() {
  return Json::parse(R"({ "scene": "shear", "seed": 3,
    "particles": { "kind": "bubble", "radius": 0.4, "phi": 0.3, "count": 100 },
    "model": { "lj": { "epsilon": 0.01 } },
    "run": { "strain": 20 } })");
}

std::string id_of(const Json& user) { return case_id(resolve_case(user)); }

TEST(CanonicalJson, SortedKeysNoSpacesRealsMarked) {
  const Json value = Json::parse(R"({"b": [1, 2.5, 1e-6, 100.0], "a": {"y": null, "x": "q\"s"}, "c": true})");
  EXPECT_EQ(canonical_json(value), R"({"a":{"x":"q\"s","y":null},"b":[1,2.5,1e-06,100.0],"c":true})");
}

TEST(CanonicalJson, ShortestRoundTripNumbers) {
  for (const double x : {0.1, 1.0 / 3.0, 12.039980656902276, 6.02214076e23, 5e-324}) {
    const std::string text = canonical_json(Json(x));
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), x) << text;
  }
  EXPECT_EQ(canonical_json(Json(0.1)), "0.1");
  EXPECT_EQ(canonical_json(Json(-0.0)), "0.0");
}

TEST(CaseId, SixteenHexDigitsOfFnv1a) {
  const std::string id = id_of(base_case());
  ASSERT_EQ(id.size(), 16u);
  EXPECT_EQ(id.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(case_file::hex16(case_file::fnv1a64("")), "cbf29ce484222325");  // FNV-1a 64 offset basis
  EXPECT_EQ(case_file::hex16(case_file::fnv1a64("a")), "af63dc4c8601ec8c");  // published test vector
}

TEST(CaseId, IgnoresKeyOrder) {
  const Json reordered = Json::parse(R"({ "run": { "strain": 20 },
    "model": { "lj": { "epsilon": 0.01 } },
    "particles": { "count": 100, "phi": 0.3, "radius": 0.4, "kind": "bubble" },
    "seed": 3, "scene": "shear" })");
  EXPECT_EQ(id_of(reordered), id_of(base_case()));
}

TEST(CaseId, IgnoresSpelledOutDefaults) {
  Json spelled = base_case();
  spelled["model"]["preset"] = "corrected";
  spelled["model"]["bubble_squeeze"] = "exact";
  spelled["model"]["far_field"] = "bubble";
  spelled["model"]["h_min"] = 0.004;
  spelled["model"]["h_cut"] = 0.2;
  spelled["model"]["lj"] = {{"epsilon", 0.01}, {"sigma", 0.72}, {"cutoff", 1.8}};
  spelled["model"]["repulsion"] = nullptr;
  spelled["flow"] = {{"shear_rate", 1}, {"viscosity", 1.0}};
  spelled["run"] = {{"strain", 20.0}, {"dt", 1e-3}, {"steady_from", 4}, {"integrator", "euler"}, {"sample_every", 10.0}};
  spelled["solver"] = {{"tolerance", 1e-6}, {"max_iterations", 1000}};
  spelled["output"] = {{"trajectory_every", 0}, {"checkpoint_every", 0}};
  spelled["scene_params"] = Json::object();
  EXPECT_EQ(id_of(spelled), id_of(base_case()));
}

TEST(CaseId, IntegersAndIntegralRealsAlike) {
  Json as_reals = base_case();
  as_reals["particles"]["count"] = 100.0;
  as_reals["seed"] = 3.0;
  as_reals["run"]["strain"] = 20.0;
  EXPECT_EQ(id_of(as_reals), id_of(base_case()));
}

TEST(CaseId, ZeroStrengthIsOff) {
  Json null_lj = base_case();
  null_lj["model"]["lj"] = nullptr;
  Json zero_lj = base_case();
  zero_lj["model"]["lj"] = {{"epsilon", 0}};
  EXPECT_EQ(id_of(null_lj), id_of(zero_lj));
  Json null_elastic = base_case();
  null_elastic["model"]["elastic"] = nullptr;
  Json zero_elastic = base_case();
  zero_elastic["model"]["elastic"] = {{"E", 0.0}};
  EXPECT_EQ(id_of(null_elastic), id_of(zero_elastic));
  const Json spheres = {{"scene", "shear"}, {"particles", {{"kind", "sphere"}, {"phi", 0.2}, {"count", 50}}}};
  Json null_repulsion = spheres;
  null_repulsion["model"]["repulsion"] = nullptr;
  Json zero_repulsion = spheres;
  zero_repulsion["model"]["repulsion"] = {{"strength", 0}};
  EXPECT_EQ(id_of(null_repulsion), id_of(zero_repulsion));
  EXPECT_NE(id_of(null_repulsion), id_of(spheres));
}

TEST(CaseId, AnyChangedValueChangesIt) {
  const std::vector<std::pair<std::string, Json>> changes = {
      {"/seed", 4},
      {"/particles/radius", 0.41},
      {"/particles/phi", 0.31},
      {"/particles/count", 101},
      {"/particles/kind", "sphere"},
      {"/model/preset", "published"},
      {"/model/bubble_squeeze", "published"},
      {"/model/far_field", "rigid"},
      {"/model/h_min", 0.005},
      {"/model/h_cut", 0.21},
      {"/model/gap_floor", "overlap"},
      {"/model/lj/epsilon", 0.011},
      {"/model/lj/sigma", 0.7},
      {"/model/lj/cutoff", 2.0},
      {"/model/elastic", {{"E", 101}}},
      {"/model/elastic", {{"delta_max", 0.021}}},
      {"/model/elastic", {{"onset", "overlap"}}},
      {"/model/elastic", {{"sign", "published"}}},
      {"/model/repulsion", Json::object()},
      {"/flow/shear_rate", 0.5},
      {"/flow/viscosity", 2},
      {"/run/dt", 0.0005},
      {"/run/strain", 21},
      {"/run/integrator", "midpoint"},
      {"/run/sample_every", 11},
      {"/run/steady_from", 5},
      {"/run/block_strain", 2},
      {"/run/density", 2},
      {"/run/max_overlap_distance", 0.3},
      {"/solver/tolerance", 1e-7},
      {"/solver/max_iterations", 999},
      {"/solver/preconditioner", "ssor"},
      {"/solver/predictor", "linear"},
      {"/solver/block_precision", "float"},
      {"/output/trajectory_every", 10},
      {"/output/checkpoint_every", 10},
  };
  std::set<std::string> ids = {id_of(base_case())};
  for (const auto& [pointer, value] : changes) {
    Json changed = base_case();
    changed[Json::json_pointer(pointer)] = value;
    EXPECT_TRUE(ids.insert(id_of(changed)).second) << pointer << " = " << value.dump();
  }
}

// The solver's preconditioner, predictor and block_precision keys are in the resolved case only away from their
// defaults: naming a default changes neither the resolved case nor its id (every case_id recorded
// before the keys existed stays valid).
TEST(CaseId, SolverChoicesAtTheirDefaultsKeepTheId) {
  Json spelled = base_case();
  spelled["solver"] = {{"preconditioner", "block_jacobi"}, {"predictor", "previous"}, {"block_precision", "double"}};
  EXPECT_EQ(resolve_case(spelled), resolve_case(base_case()));
  EXPECT_EQ(id_of(spelled), id_of(base_case()));
  Json chosen = base_case();
  chosen["solver"] = {{"preconditioner", "ssor"}, {"predictor", "latest"}, {"block_precision", "float"}};
  const Json resolved = resolve_case(chosen);
  EXPECT_EQ(resolved["solver"]["block_precision"], "float");
  EXPECT_EQ(resolved["solver"]["preconditioner"], "ssor");
  EXPECT_EQ(resolved["solver"]["predictor"], "latest");
  EXPECT_EQ(resolve_case(resolved), resolved);
  const Case c = case_from_resolved(resolved);
  EXPECT_EQ(c.solver.preconditioner, "ssor");
  EXPECT_EQ(c.solver.predictor, "latest");
  EXPECT_EQ(c.solver.block_precision, "float");
  EXPECT_EQ(case_from_resolved(resolve_case(base_case())).solver.block_precision, "double");
  EXPECT_EQ(case_from_resolved(resolve_case(base_case())).solver.preconditioner, "block_jacobi");
}

class TemporaryFolder {
 public:
  TemporaryFolder() : path_(std::filesystem::temp_directory_path() / ("froth-case-test-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TemporaryFolder() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name, const std::string& content) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

Json from_case(const std::string& path) {
  return {{"scene", "shear"}, {"particles", {{"kind", "bubble"}, {"radius", 0.5}, {"from", path}}}};
}

const char* configuration_text = R"({"box_lengths": [4, 5, 6], "positions": [[0,0,0],[1.5,0,0],[0,2,2]], "radius": 0.5})";

TEST(CaseFrom, RecordsCountBoxAndContentHash) {
  const TemporaryFolder folder;
  const std::string path = folder.file("a.json", configuration_text);
  const Json p = resolve_case(from_case(path))["particles"];
  EXPECT_EQ(p["from"], path);
  EXPECT_EQ(p["from_hash"], case_file::hex16(case_file::fnv1a64(configuration_text)));
  EXPECT_EQ(p["count"], 3);
  EXPECT_EQ(p["box_lengths"], Json({4.0, 5.0, 6.0}));
  EXPECT_FALSE(p.contains("positions"));
}

TEST(CaseFrom, IdDependsOnTheContentNotThePath) {
  const TemporaryFolder folder;
  const std::string here = folder.file("here.json", configuration_text);
  const std::string there = folder.file("there.json", configuration_text);
  EXPECT_EQ(id_of(from_case(here)), id_of(from_case(there)));
  std::string moved_text = configuration_text;
  moved_text.replace(moved_text.find("1.5"), 3, "1.6");
  const std::string moved = folder.file("moved.json", moved_text);
  EXPECT_NE(id_of(from_case(moved)), id_of(from_case(here)));
}

TEST(CaseFrom, ResolvedCaseRefusesAChangedFile) {
  const TemporaryFolder folder;
  const std::string path = folder.file("c.json", configuration_text);
  const Json resolved = resolve_case(from_case(path));
  EXPECT_EQ(resolve_case(resolved), resolved);
  folder.file("c.json", std::string(configuration_text) + "\n");
  try {
    resolve_case(resolved);
    FAIL() << "a changed file must be refused";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "particles.from_hash");
  }
}

TEST(CaseFrom, RadiusMustMatchTheFile) {
  const TemporaryFolder folder;
  Json user = from_case(folder.file("d.json", configuration_text));
  user["particles"]["radius"] = 0.3;
  EXPECT_THROW(resolve_case(user), CaseError);
}

TEST(CaseFrom, MissingFileIsACaseError) {
  try {
    resolve_case(from_case("/nonexistent/froth/config.h5"));
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "particles.from");
  }
}

}  // namespace
}  // namespace froth
