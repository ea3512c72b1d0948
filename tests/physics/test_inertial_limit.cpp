// physics.md 3: the explicit `inertial` integrator converges to the inertialess eta_r as the density
// goes to zero, with dt shrunk in proportion (it is stable only below about m / a_sq(h_min)).
#include "tests/physics/shear_fixtures.hpp"

#include "engine/config/configuration.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

Json sphere_case(const std::string& integrator, double density, double dt) {
  ConfigurationRequest request;
  request.radius = 0.6;
  request.phi = 0.25;
  request.count = 60;
  request.seed = 4;
  const InitialConfiguration base = build_configuration(request);
  return {{"scene", "shear"},
          {"particles", {{"kind", "sphere"}, {"radius", 0.6}, {"positions", positions_json(base.positions)},
                         {"box", base.box_lengths.x()}}},
          {"model", {{"h_min", 0.03}}},
          {"flow", {{"viscosity", 1.5}, {"shear_rate", 1.0}}},
          {"run", {{"integrator", integrator}, {"density", density}, {"dt", dt}, {"strain", 0.05}}}};
}

// Mean eta_r over strain 0.02 to 0.05 (after the inertial start-up transient).
double windowed_eta_r(const Json& user) {
  const Case c = load_case(user);
  Dynamics d(c, box_of(c), c.particles.positions);
  double sum = 0;
  int count = 0;
  while (d.box().strain() < 0.05 - 1e-12) {
    const double strain = d.box().strain();
    d.step();
    if (strain >= 0.02) {
      sum += eta_r_of(d, c);
      ++count;
    }
  }
  return sum / count;
}

}  // namespace

TEST(InertialIntegrator, ConvergesToTheInertialessViscosityAsDensityVanishes) {
  const double reference = windowed_eta_r(sphere_case("euler", 1.0, 1e-4));
  const double heavy = windowed_eta_r(sphere_case("inertial", 0.1, 2e-4));
  const double light = windowed_eta_r(sphere_case("inertial", 0.01, 2e-5));
  const double heavy_error = std::abs(heavy - reference);
  const double light_error = std::abs(light - reference);
  EXPECT_LT(light_error, heavy_error);
  EXPECT_LT(light_error, 0.02 * (reference - 1));
}
