// physics.md 7: the per-particle stresses (half of each pair's virial to each member, plus the far
// field's stresslet) add up, weighted by particle volume, to the bulk stress the viscosity comes from.
#include "tests/physics/shear_fixtures.hpp"

#include "engine/config/configuration.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

Case dense_case(const std::string& kind, const std::string& integrator) {
  ConfigurationRequest request;
  request.radius = 0.7;
  request.phi = 0.45;
  request.count = 120;
  request.seed = 3;
  const InitialConfiguration base = build_configuration(request);
  return load_case({{"scene", "shear"},
                    {"particles", {{"kind", kind}, {"radius", 0.7}, {"positions", positions_json(base.positions)},
                                   {"box", base.box_lengths.x()}}},
                    {"flow", {{"viscosity", 1.3}, {"shear_rate", 0.8}}},
                    {"run", {{"integrator", integrator}, {"dt", 1e-3}, {"strain", 0.01}}}});
}

}  // namespace

TEST(ParticleStress, VolumeWeightedSumIsTheBulkStress) {
  for (const auto& [kind, integrator] :
       {std::pair{"bubble", "euler"}, std::pair{"sphere", "euler"}, std::pair{"sphere", "inertial"}}) {
    const Case c = dense_case(kind, integrator);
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
