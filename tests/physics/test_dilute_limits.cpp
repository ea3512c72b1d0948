// Far-apart particles feel only the far field: eta_r = 1 + 2.5 phi f (rigid) or 1 + phi f (bubble),
// f the stresslet's phi factor (physics.md 5), whatever the radius and viscosity.
#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

Case dilute_case(const std::string& kind, double radius, double viscosity, double shear_rate) {
  Positions x;
  const double spacing = 12 * radius;  // gaps of 10 a: beyond every cutoff
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) x.emplace_back((i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing);
  Json model = {{"lj", nullptr}, {"elastic", nullptr}};
  if (kind == "sphere") model = {{"repulsion", nullptr}};
  return load_case({{"scene", "shear"},
                    {"particles", {{"kind", kind}, {"radius", radius}, {"positions", positions_json(x)},
                                   {"box", 2 * spacing}}},
                    {"model", model},
                    {"flow", {{"viscosity", viscosity}, {"shear_rate", shear_rate}}},
                    {"run", {{"strain", 0.01}}}});
}

double stresslet_factor(double phi) { return 1 + 3.64 * phi - 6.95 * phi * phi; }

}  // namespace

TEST(DiluteLimit, RigidSpheresGiveEinsteinWithThePhiFactor) {
  const Case c = dilute_case("sphere", 0.7, 2.5, 0.3);
  const double phi = 8 * sphere_volume(0.7) / std::pow(2 * 12 * 0.7, 3);
  EXPECT_NEAR(c.particles.phi, phi, 1e-12);
  Dynamics d(c, box_of(c), c.particles.positions);
  d.step();
  EXPECT_NEAR(eta_r_of(d, c), 1 + 2.5 * phi * stresslet_factor(phi), 1e-12);
  EXPECT_EQ(d.stress().lubrication.norm(), 0.0);
}

TEST(DiluteLimit, BubblesGiveTaylorWithThePhiFactor) {
  const Case c = dilute_case("bubble", 1.3, 0.4, 2.0);
  ASSERT_EQ(c.model.far_field, "bubble");
  const double phi = 8 * sphere_volume(1.3) / std::pow(2 * 12 * 1.3, 3);
  Dynamics d(c, box_of(c), c.particles.positions);
  d.step();
  EXPECT_NEAR(eta_r_of(d, c), 1 + 1.0 * phi * stresslet_factor(phi), 1e-12);
}

TEST(DiluteLimit, IsolatedParticlesMoveWithTheFlow) {
  const Case c = dilute_case("sphere", 0.7, 2.5, 0.3);
  Dynamics d(c, box_of(c), c.particles.positions);
  d.step();
  for (const Vec3& u : d.velocities()) EXPECT_LT(u.norm(), 1e-14);
  for (const Vec3& w : d.spins()) EXPECT_LT(w.norm(), 1e-14);
}
