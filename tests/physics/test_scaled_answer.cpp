// physics.md 1: scaling every length by s (kappa by 1/s), forces by s^2, energies by s^3, E fixed,
// at fixed mu, gdot and dt leaves eta_r unchanged (not for sphere `published`).
#include "tests/physics/shear_fixtures.hpp"

#include "engine/config/configuration.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

Json scaled_case(const std::string& kind, const std::string& model_name, double s) {
  ConfigurationRequest request;
  request.radius = 0.5;
  request.phi = 0.35;
  request.count = 120;
  request.seed = 3;
  const InitialConfiguration base = build_configuration(request);
  Positions x = base.positions;
  for (Vec3& p : x) p *= s;
  Json model = {{"h_min", 0.005 * s}, {"h_cut", 0.25 * s}};
  if (kind == "bubble") {
    model["bubble_squeeze"] = model_name;
    model["lj"] = {{"epsilon", 0.05 * s * s * s}, {"sigma", 0.9 * s}, {"cutoff", 2.25 * s}};
    model["elastic"] = {{"E", 100}, {"delta_max", 0.025 * s}};
  } else {
    model["lubrication"] = model_name;
    model["repulsion"] = {{"strength", 50 * s * s}, {"kappa", 100 / s}, {"range", 0.06 * s}};
  }
  return {{"scene", "shear"},
          {"particles", {{"kind", kind}, {"radius", 0.5 * s}, {"positions", positions_json(x)},
                         {"box", base.box_lengths.x() * s}}},
          {"model", model},
          {"flow", {{"viscosity", 1.9}, {"shear_rate", 0.8}}},
          {"run", {{"dt", 0.002}, {"strain", 0.1}, {"max_overlap_distance", 0}}},
          // Tight: the stopping test is not scale invariant between translation and rotation.
          {"solver", {{"tolerance", 1e-12}}}};
}

double short_run_eta_r(const Json& user_case) {
  const Case c = load_case(user_case);
  Dynamics d(c, box_of(c), c.particles.positions);
  return mean_eta_r(d, c, 15);
}

}  // namespace

TEST(ScaledAnswer, EveryFrameInvariantModelGivesTheSameViscosity) {
  const std::vector<std::pair<std::string, std::string>> models = {
      {"bubble", "exact"}, {"bubble", "published"}, {"sphere", "full"}, {"sphere", "lammps"}};
  for (const auto& [kind, name] : models) {
    const double reference = short_run_eta_r(scaled_case(kind, name, 1.0));
    const double scaled = short_run_eta_r(scaled_case(kind, name, 2.6));
    EXPECT_GT(reference, 1.2) << kind << " " << name;  // a dense suspension, not a trivial number
    EXPECT_NEAR(scaled, reference, 1e-7 * reference) << kind << " " << name;
  }
}
