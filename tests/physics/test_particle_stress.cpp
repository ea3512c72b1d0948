// physics.md 7: the per-particle stresses (half of each pair's virial to each member, plus the far
// field's stresslet) add up, weighted by particle volume, to the bulk stress the viscosity comes from.
#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

TEST(ParticleStress, VolumeWeightedSumIsTheBulkStress) {
  for (const auto& [kind, integrator] :
       {std::pair{"bubble", "euler"}, std::pair{"sphere", "euler"}, std::pair{"sphere", "inertial"}}) {
    const Case c = built_shear_case(kind, integrator, 0.45, 120, 3);
    Dynamics d(c, box_of(c), c.particles.positions);
    for (int s = 0; s < 3; ++s) d.step(true);
    const std::vector<Mat3> sigma = d.particle_stress();
    Mat3 sum = Mat3::Zero();
    for (std::size_t i = 0; i < sigma.size(); ++i) sum += sphere_volume(d.radii()[i]) * sigma[i];
    const Mat3 bulk = d.stress().total() * d.box().volume();
    EXPECT_LT((sum - bulk).norm(), 1e-10 * bulk.norm()) << kind << " " << integrator;
    // Every part takes part: the direct laws (LJ and elastic for bubbles, repulsion for spheres)
    // and lubrication.
    EXPECT_GT(d.stress().direct.size(), 0u) << kind;
    EXPECT_GT(std::abs(d.stress().lubrication(0, 1)), 0.0) << kind << " " << integrator;
  }
}
