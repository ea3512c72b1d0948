// Every invalid case is a CaseError naming its JSON path and what would be accepted.
#include <gtest/gtest.h>

#include "engine/case/case.hpp"

namespace froth {
namespace {

Json bubbles() {
  return {{"scene", "shear"}, {"particles", {{"kind", "bubble"}, {"radius", 0.4}, {"phi", 0.3}, {"count", 100}}}};
}
Json spheres() {
  return {{"scene", "shear"}, {"particles", {{"kind", "sphere"}, {"radius", 0.4}, {"phi", 0.3}, {"count", 100}}}};
}
Json with(Json user, const std::string& pointer, const Json& value) {
  user[Json::json_pointer(pointer)] = value;
  return user;
}

// The error's full text, or "" if the case resolved.
std::string error_of(const Json& user, std::string* path = nullptr) {
  try {
    resolve_case(user);
  } catch (const CaseError& e) {
    if (path) *path = e.path();
    return e.what();
  }
  return "";
}

void expect_error(const Json& user, const std::string& path, const std::string& text) {
  std::string got_path;
  const std::string message = error_of(user, &got_path);
  EXPECT_EQ(got_path, path) << message;
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(text), std::string::npos) << "message: " << message << "\nexpected to contain: " << text;
}

TEST(CaseValidation, MessagesOfTheBrief) {
  expect_error(with(bubbles(), "/model/lj", {{"epsilon", -1}}), "model.lj.epsilon", "model.lj.epsilon: must be >= 0 (got -1)");
  expect_error(with(bubbles(), "/particles/phi", 0.7), "particles.phi", "particles.phi: must be in (0, 0.64) (got 0.7)");
  expect_error(with(bubbles(), "/run/integrator", "rk4"), "run.integrator",
               R"(run.integrator: must be one of euler, midpoint, inertial (got "rk4"))");
  expect_error(with(bubbles(), "/model/foo", 1), "model.foo", "model.foo: unknown key (accepted: preset, lubrication, ");
  expect_error(with(bubbles(), "/run/dt", "fast"), "run.dt", R"(run.dt: must be a number (got "fast"))");
}

TEST(CaseValidation, UnknownKeysEverywhere) {
  expect_error(with(bubbles(), "/colour", 1), "colour", "unknown key (accepted: scene, seed, particles");
  expect_error(with(bubbles(), "/particles/mass", 1), "particles.mass", "unknown key");
  expect_error(with(bubbles(), "/model/lj", {{"eps", 1}}), "model.lj.eps", "unknown key (accepted: epsilon, sigma, cutoff)");
  expect_error(with(bubbles(), "/model/elastic", {{"e", 1}}), "model.elastic.e", "unknown key");
  expect_error(with(spheres(), "/model/repulsion", {{"A", 1}}), "model.repulsion.A", "unknown key");
  expect_error(with(bubbles(), "/flow/rate", 1), "flow.rate", "unknown key");
  expect_error(with(bubbles(), "/run/steps", 1), "run.steps", "unknown key");
  expect_error(with(bubbles(), "/solver/method", 1), "solver.method", "unknown key");
  expect_error(with(bubbles(), "/output/every", 1), "output.every", "unknown key");
  expect_error(with(bubbles(), "/scene_params/force", 1), "scene_params.force", "unknown key (scene shear takes no scene_params)");
  const Json push = {{"scene", "push"}, {"particles", {{"kind", "bubble"}}}, {"scene_params", {{"gap", 1}}}};
  expect_error(push, "scene_params.gap", "unknown key (accepted: force, duration)");
}

TEST(CaseValidation, RequiredKeys) {
  expect_error({{"particles", {{"kind", "bubble"}}}}, "scene", "required");
  expect_error({{"scene", "shear"}}, "particles", "required");
  expect_error({{"scene", "shear"}, {"particles", {{"phi", 0.1}, {"count", 4}}}}, "particles.kind", "required");
  expect_error({{"scene", "stir"}, {"particles", {{"kind", "bubble"}}}}, "scene", "must be one of shear, squeeze, push");
  expect_error(with(bubbles(), "/particles/kind", "drop"), "particles.kind", "must be one of bubble, sphere");
}

TEST(CaseValidation, KeysOfTheOtherKind) {
  expect_error(with(bubbles(), "/model/lubrication", "full"), "model.lubrication", "applies to spheres only");
  expect_error(with(spheres(), "/model/bubble_squeeze", "exact"), "model.bubble_squeeze", "applies to bubbles only");
  expect_error(with(spheres(), "/model/far_field", "bubble"), "model.far_field", "bubble is for bubbles only");
  expect_error(with(bubbles(), "/model/far_field", "none"), "model.far_field", "only allowed in scene squeeze");
  expect_error(with(spheres(), "/model/lubrication", "stokes"), "model.lubrication", "must be one of full, lammps, published");
}

TEST(CaseValidation, ParticleSpecifications) {
  Json no_count = bubbles();
  no_count["particles"].erase("count");
  expect_error(no_count, "particles.count", "required with particles.phi");
  Json no_phi = bubbles();
  no_phi["particles"].erase("phi");
  expect_error(no_phi, "particles.phi", "required with particles.count");
  expect_error(with(bubbles(), "/particles/count", 0), "particles.count", "must be an integer in [1, ");
  expect_error(with(bubbles(), "/particles/count", 2.5), "particles.count", "must be an integer (got 2.5)");
  expect_error(with(bubbles(), "/particles/radius", 0), "particles.radius", "must be > 0");
  expect_error(with(bubbles(), "/particles/replicate", 2), "particles.replicate", "needs particles.box");
  expect_error(with(bubbles(), "/particles/box_lengths", {1, 1, 1}), "particles.box_lengths", "is derived");
  expect_error(with(bubbles(), "/particles/from_hash", "00"), "particles.from_hash", "only with particles.from");
  Json box = with(bubbles(), "/particles/box", {3, 3, 3});
  box["particles"].erase("count");
  expect_error(box, "particles.box", "must be a number, the edge of the cubic base box");
  box["particles"]["box"] = 0.5;
  expect_error(box, "particles.phi", "gives no particle in the base box");
  box["particles"]["box"] = 4;
  expect_error(with(box, "/particles/replicate", 0), "particles.replicate", "must be an integer in [1, 1000]");
  expect_error(with(box, "/particles/count", 7), "particles.count", "is derived");
  const Json positions = {{"scene", "shear"}, {"particles", {{"kind", "sphere"}, {"positions", {{0, 0, 0}}}}}};
  expect_error(positions, "particles.box", "required with particles.positions");
  expect_error(with(positions, "/particles/box", {1, 2}), "particles.box", "must be [Lx, Ly, Lz]");
  expect_error(with(positions, "/particles/box", {1, -2, 3}), "particles.box[1]", "must be > 0");
  expect_error(with(with(positions, "/particles/box", 2), "/particles/positions", {{0, 0}}), "particles.positions[0]",
               "must be [x, y, z]");
  expect_error(with(with(positions, "/particles/box", 2), "/particles/positions", Json::array()), "particles.positions",
               "must be a non-empty array");
  expect_error({{"scene", "shear"}, {"particles", {{"kind", "sphere"}}}}, "particles",
               "must give phi and count, phi and box (with replicate), from, or positions with box");
  expect_error(with(bubbles(), "/particles/from", ""), "particles.from", "must be a file path");
}

TEST(CaseValidation, DirectForces) {
  expect_error(with(bubbles(), "/model/lj", true), "model.lj", "must be an object or null (got true)");
  expect_error(with(bubbles(), "/model/lj", {{"sigma", 0}}), "model.lj.sigma", "must be > 0");
  expect_error(with(bubbles(), "/model/lj", {{"cutoff", -1}}), "model.lj.cutoff", "must be > 0");
  expect_error(with(bubbles(), "/model/elastic", {{"E", -5}}), "model.elastic.E", "must be >= 0");
  expect_error(with(bubbles(), "/model/elastic", {{"delta_max", 0}}), "model.elastic.delta_max", "must be > 0");
  expect_error(with(bubbles(), "/model/elastic", {{"onset", "touch"}}), "model.elastic.onset", "must be one of film, overlap");
  expect_error(with(bubbles(), "/model/elastic", {{"sign", "attractive"}}), "model.elastic.sign",
               "must be one of repulsive, published");
  expect_error(with(spheres(), "/model/repulsion", {{"strength", -1}}), "model.repulsion.strength", "must be >= 0");
  expect_error(with(spheres(), "/model/repulsion", {{"kappa", 0}}), "model.repulsion.kappa", "must be > 0");
  expect_error(with(spheres(), "/model/repulsion", {{"range", -0.1}}), "model.repulsion.range", "must be > 0");
  // Invalid parameters are reported even where the strength switches the force off.
  expect_error(with(bubbles(), "/model/lj", {{"epsilon", 0}, {"sigma", -1}}), "model.lj.sigma", "must be > 0");
}

TEST(CaseValidation, ModelNumbers) {
  expect_error(with(bubbles(), "/model/preset", "paper"), "model.preset", "must be one of corrected, published");
  expect_error(with(bubbles(), "/model/h_min", 0), "model.h_min", "must be > 0");
  expect_error(with(bubbles(), "/model/h_min", 0.3), "model.h_min", "must be < 0.2 (model.h_cut)");
  expect_error(with(bubbles(), "/model/h_cut", nullptr), "model.h_cut", "only in scene squeeze");
  expect_error(with(bubbles(), "/model/gap_floor", "never"), "model.gap_floor", "must be one of always, overlap");
}

// physics.md 4: no h_cut at which an active coefficient is <= 0.
TEST(CaseValidation, HCutRule) {
  const double a = 0.4;
  expect_error(with(spheres(), "/model/h_cut", a), "model.h_cut", "must be < 0.4");
  EXPECT_EQ(error_of(with(spheres(), "/model/h_cut", 0.999 * a)), "");
  for (const std::string lubrication : {"lammps", "published"})
    expect_error(with(with(spheres(), "/model/h_cut", a), "/model/lubrication", lubrication), "model.h_cut", "must be < 0.4");
  // Bubble exact: xi < exp(c0), c0 = 2 (gamma_E + ln 2) - R0 / (2 pi mu a).
  const double bubble_limit = std::exp(0.54072) * a, rigid_limit = std::exp(-0.45928) * a;
  EXPECT_EQ(error_of(with(bubbles(), "/model/h_cut", 0.999 * bubble_limit)), "");
  expect_error(with(bubbles(), "/model/h_cut", 1.001 * bubble_limit), "model.h_cut", "far_field bubble is <= 0 beyond 1.71");
  Json rigid = with(bubbles(), "/model/far_field", "rigid");
  EXPECT_EQ(error_of(with(rigid, "/model/h_cut", 0.999 * rigid_limit)), "");
  expect_error(with(rigid, "/model/h_cut", 1.001 * rigid_limit), "model.h_cut", "far_field rigid is <= 0 beyond 0.631");
  // Published bubbles: 2 L + 4 (gamma_E + ln 2) > 0 up to xi = 12.69 whatever the far field.
  Json published = with(rigid, "/model/bubble_squeeze", "published");
  EXPECT_EQ(error_of(with(published, "/model/h_cut", 12.6 * a)), "");
  expect_error(with(published, "/model/h_cut", 12.8 * a), "model.h_cut", "published bubble squeeze");
}

TEST(CaseValidation, SqueezeChecksTheInitialGap) {
  const double a = 0.4;
  const Json rigid = {{"scene", "squeeze"}, {"particles", {{"kind", "bubble"}, {"radius", a}}},
                      {"model", {{"far_field", "rigid"}}}};
  // The default initial gap a is beyond 0.632 a for exact with rigid.
  expect_error(rigid, "scene_params.initial_gap", "must be < 0.252");
  EXPECT_EQ(error_of(with(rigid, "/scene_params/initial_gap", 0.6 * a)), "");
  // A cutoff below the initial gap moves the check to h_cut.
  expect_error(with(rigid, "/model/h_cut", 0.7 * a), "model.h_cut", "must be < 0.252");
  EXPECT_EQ(error_of(with(rigid, "/model/h_cut", 0.6 * a)), "");
  // Spheres squeezed head on: only a_sq acts, positive up to xi = 1.71.
  const Json sphere = {{"scene", "squeeze"}, {"particles", {{"kind", "sphere"}, {"radius", a}}}};
  EXPECT_EQ(error_of(sphere), "");
  EXPECT_EQ(error_of(with(sphere, "/scene_params/initial_gap", 1.7 * a)), "");
  expect_error(with(sphere, "/scene_params/initial_gap", 1.72 * a), "scene_params.initial_gap", "sphere squeeze coefficient");
  expect_error(with(sphere, "/scene_params/end_gap", a), "scene_params.end_gap", "must be < 0.4 (scene_params.initial_gap)");
  expect_error(with(sphere, "/scene_params/force", 0), "scene_params.force", "must be > 0");
  expect_error(with(sphere, "/scene_params/duration", -1), "scene_params.duration", "must be > 0");
  const Json bubble = {{"scene", "squeeze"}, {"particles", {{"kind", "bubble"}, {"radius", a}}}};
  expect_error(with(bubble, "/scene_params/end_gap", 0.001), "scene_params.end_gap", "applies to spheres only");
  expect_error(with(bubble, "/model/lj", Json::object()), "scene_params.duration", "required for bubbles");
  EXPECT_EQ(error_of(with(with(bubble, "/model/lj", Json::object()), "/scene_params/duration", 2)), "");
}

TEST(CaseValidation, ScenesPlaceTheirOwnBodies) {
  const Json squeeze = {{"scene", "squeeze"}, {"particles", {{"kind", "bubble"}}}};
  expect_error(with(squeeze, "/particles/box", 3), "particles.box", "not used by scene squeeze");
  expect_error(with(squeeze, "/particles/count", 3), "particles.count", "is derived");
  EXPECT_EQ(error_of(with(squeeze, "/particles/count", 2)), "");
  const Json push = {{"scene", "push"}, {"particles", {{"kind", "bubble"}}}};
  expect_error(with(push, "/particles/positions", {{0, 0, 0}}), "particles.positions", "not used by scene push");
}

TEST(CaseValidation, FlowAndRun) {
  expect_error(with(bubbles(), "/flow/shear_rate", 0), "flow.shear_rate", "must be > 0 in scene shear");
  expect_error(with(bubbles(), "/flow/shear_rate", -1), "flow.shear_rate", "must be >= 0");
  expect_error(with(bubbles(), "/flow/viscosity", 0), "flow.viscosity", "must be > 0");
  const Json push = {{"scene", "push"}, {"particles", {{"kind", "bubble"}}}};
  expect_error(with(push, "/flow/shear_rate", 1), "flow.shear_rate", "must be 0 in scene push");
  EXPECT_EQ(error_of(with(push, "/flow/shear_rate", 0)), "");
  expect_error(with(push, "/run/strain", 5), "run.strain", "does not apply to scene push");
  expect_error(with(bubbles(), "/run/dt", 0), "run.dt", "must be > 0");
  expect_error(with(bubbles(), "/run/dt", -0.001), "run.dt", "must be > 0 (got -0.001)");
  expect_error(with(bubbles(), "/run/strain", 0), "run.strain", "must be > 0");
  expect_error(with(bubbles(), "/run/steady_from", 10), "run.steady_from", "must be < 10 (run.strain)");
  expect_error(with(bubbles(), "/run/steady_from", -1), "run.steady_from", "must be >= 0");
  expect_error(with(bubbles(), "/run/block_strain", 0), "run.block_strain", "must be > 0");
  expect_error(with(bubbles(), "/run/sample_every", 0), "run.sample_every", "must be an integer in [1, ");
  expect_error(with(bubbles(), "/run/density", 0), "run.density", "must be > 0");
  expect_error(with(bubbles(), "/run/max_overlap_distance", 0.8), "run.max_overlap_distance", "must be < 0.8");
  expect_error(with(bubbles(), "/run/max_overlap_distance", -0.1), "run.max_overlap_distance", "must be >= 0");
}

TEST(CaseValidation, SolverOutputSeed) {
  expect_error(with(bubbles(), "/solver/tolerance", 1), "solver.tolerance", "must be in (0, 1) (got 1)");
  expect_error(with(bubbles(), "/solver/tolerance", 0), "solver.tolerance", "must be in (0, 1)");
  expect_error(with(bubbles(), "/solver/max_iterations", 0), "solver.max_iterations", "must be an integer in [1, ");
  expect_error(with(bubbles(), "/solver/preconditioner", "ilu"), "solver.preconditioner", "must be one of");
  expect_error(with(bubbles(), "/solver/predictor", 2), "solver.predictor", "must be one of");
  expect_error(with(bubbles(), "/solver/block_precision", "half"), "solver.block_precision", "must be one of");
  // Float pair blocks are refused below their floor's tolerance (the default 1e-6 is accepted).
  Json tight = with(bubbles(), "/solver/block_precision", "float");
  EXPECT_NO_THROW(load_case(tight));
  tight["solver"]["tolerance"] = 9e-7;
  expect_error(tight, "solver.block_precision", "\"float\" needs solver.tolerance in [1e-06, 1)");
  expect_error(tight, "solver.block_precision", "(got solver.tolerance 9e-07)");
  expect_error(with(bubbles(), "/output/trajectory_every", -1), "output.trajectory_every", "must be an integer in [0, ");
  expect_error(with(bubbles(), "/output/checkpoint_every", "often"), "output.checkpoint_every", "must be an integer");
  expect_error(with(bubbles(), "/seed", -3), "seed", "must be an integer in [0, ");
  expect_error(with(bubbles(), "/run", 5), "run", "must be an object (got 5)");
  expect_error(Json::array(), "case", "must be a JSON object");
}

}  // namespace
}  // namespace froth
