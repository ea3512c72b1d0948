// The radius is stored per particle; mixed radii take the two-radius laws.
#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

Case pair_case() {
  const Positions x = {Vec3(3, 3, 3), Vec3(4.3, 3, 3)};
  return load_case({{"scene", "shear"},
                    {"particles", {{"kind", "sphere"}, {"radius", 0.6}, {"positions", positions_json(x)}, {"box", 8}}},
                    {"run", {{"strain", 0.01}}}});
}

}  // namespace

TEST(Radii, EveryParticleCarriesTheCaseRadius) {
  const Case c = pair_case();
  Dynamics d(c, box_of(c), c.particles.positions);
  ASSERT_EQ(d.radii().size(), 2u);
  EXPECT_EQ(d.radii()[0], 0.6);
  EXPECT_EQ(d.radii()[1], 0.6);
}

// Mixed radii are accepted (docs/polydispersity-laws.md; test_mixed_radii.cpp checks the physics);
// a radius list of the wrong length or a radius <= 0 is not.
TEST(Radii, MixedRadiiAreAcceptedAndABadListIsRefused) {
  const Case c = pair_case();
  Dynamics d(c, box_of(c), c.particles.positions, {0.6, 0.7});
  EXPECT_EQ(d.radii()[1], 0.7);
  EXPECT_NO_THROW(d.step());
  EXPECT_THROW(Dynamics(c, box_of(c), c.particles.positions, {0.6}), std::invalid_argument);
  EXPECT_THROW(Dynamics(c, box_of(c), c.particles.positions, {0.6, 0.0}), std::invalid_argument);
  EXPECT_THROW(Dynamics(c, box_of(c), c.particles.positions, {0.6, -0.7}), std::invalid_argument);
}
