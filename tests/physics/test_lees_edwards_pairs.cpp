// A pair straddling the y boundary must feel exactly what the same pair feels in the interior.
#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

Case two_body_case(const std::string& kind, const Positions& x, double edge) {
  Json model = kind == "sphere" ? Json{{"h_min", 0.01}} : Json{{"h_min", 0.01}};
  return load_case({{"scene", "shear"},
                    {"particles", {{"kind", kind}, {"radius", 0.6}, {"positions", positions_json(x)},
                                   {"box", edge}}},
                    {"model", model},
                    {"flow", {{"viscosity", 1.7}, {"shear_rate", 0.9}}},
                    {"run", {{"strain", 0.01}}}});
}

void expect_same_pair_physics(const std::string& kind) {
  const double edge = 12.0;
  const Vec3 r(0.9, 0.75, 0.3);  // surface gap about 0.02
  const Positions interior = {Vec3(6, 6, 6), Vec3(6, 6, 6) + r};
  // Particle 1 just below the top; 2 lies across the boundary, at its Lees-Edwards image position.
  LeesEdwardsBox box(Vec3::Constant(edge), 0.9);
  box.set_strain(0.37);
  const Vec3 top(3.0, 11.7, 6.0);
  Vec3 across = top + r - Vec3(box.lees_edwards_offset(), edge, 0);
  const Positions straddling = {top, across};
  ASSERT_NEAR((box.minimum_image(across - top) - r).norm(), 0, 1e-12);

  const Case c = two_body_case(kind, interior, edge);
  LeesEdwardsBox interior_box(Vec3::Constant(edge), 0.9);
  interior_box.set_strain(0.37);
  Dynamics a(c, interior_box, interior);
  Dynamics b(c, box, straddling);
  a.step();
  b.step();
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR((a.velocities()[i] - b.velocities()[i]).norm(), 0, 1e-12 * a.velocities()[i].norm()) << kind;
    EXPECT_NEAR((a.spins()[i] - b.spins()[i]).norm(), 0, 1e-12 * (1 + a.spins()[i].norm())) << kind;
  }
  EXPECT_GT(a.velocities()[0].norm(), 1e-3);  // the pair really interacts
  EXPECT_NEAR((a.stress().total() - b.stress().total()).norm(), 0, 1e-12 * a.stress().total().norm());
}

}  // namespace

TEST(LeesEdwards, PairAcrossTheBoundaryFeelsWhatAnInteriorPairFeels) {
  expect_same_pair_physics("sphere");
  expect_same_pair_physics("bubble");
}
