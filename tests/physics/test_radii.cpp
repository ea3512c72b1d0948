// The radius is stored per particle; the monodisperse formulas refuse mixed radii loudly.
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

TEST(Radii, MixedRadiiAreRefused) {
  const Case c = pair_case();
  try {
    Dynamics d(c, box_of(c), c.particles.positions, {0.6, 0.7});
    FAIL() << "mixed radii accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mixed radii"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Dynamics(c, box_of(c), c.particles.positions, {0.6}), std::invalid_argument);
}
