// The pair pass (Dynamics' chunked two-pass loop over the neighbour list) against a brute-force sum
// over every pair and every periodic image: the direct forces in the load, the closest pair and the
// lubricated-pair count. Enough bubbles that the list spans many chunks, so a particle's pairs cross
// chunk boundaries while its force is summed in a register; a sheared box, so the Lees-Edwards image
// is in play. Lubrication is kept out (h_cut below every gap): with the far field alone each particle's
// disturbance velocity is its direct force over its drag.
#include <random>

#include "engine/interactions/direct_force.hpp"
#include "engine/interactions/far_field.hpp"
#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

constexpr double radius = 0.7;
constexpr double viscosity = 1.3;
constexpr double shear_rate = 0.8;

// Random positions in `box` no closer than `min_distance` to each other's images.
Positions random_positions(int count, const LeesEdwardsBox& box, double min_distance, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, box.lengths().x());
  Positions x;
  while (static_cast<int>(x.size()) < count) {
    const Vec3 candidate(uniform(rng), uniform(rng), uniform(rng));
    bool clear = true;
    for (const Vec3& p : x) clear = clear && box.minimum_image(candidate - p).norm() >= min_distance;
    if (clear) x.push_back(candidate);
  }
  return x;
}

// The shortest of x_j - x_i over images n_y (offset, L, 0) + n_x (L, 0, 0) + n_z (0, 0, L), searched
// outright rather than rounded.
Vec3 shortest_image(const Vec3& dx, double edge, double offset) {
  Vec3 best = dx;
  for (int ny = -1; ny <= 1; ++ny)
    for (int nx = -2; nx <= 2; ++nx)
      for (int nz = -1; nz <= 1; ++nz) {
        const Vec3 image = dx - Vec3(ny * offset + nx * edge, ny * edge, nz * edge);
        if (image.squaredNorm() < best.squaredNorm()) best = image;
      }
  return best;
}

struct BruteForce {
  Positions force;  // on each particle, from every direct law
  double min_distance = INFINITY;
  int closest_i = -1, closest_j = -1;
};

BruteForce brute_force(const Case& c, const Positions& x, double edge, double offset) {
  const auto laws = make_direct_forces(c);
  BruteForce out;
  out.force.assign(x.size(), Vec3::Zero());
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const Vec3 r = shortest_image(x[j] - x[i], edge, offset);
      const double distance = r.norm();
      if (distance < out.min_distance) {
        out.min_distance = distance;
        out.closest_i = static_cast<int>(i);
        out.closest_j = static_cast<int>(j);
      }
      double magnitude = 0;
      for (const auto& law : laws)
        if (distance < law->cutoff()) magnitude += law->normal_force(distance);
      out.force[i] -= magnitude * r / distance;
      out.force[j] += magnitude * r / distance;
    }
  return out;
}

}  // namespace

TEST(PairPass, DirectForcesAndClosestPairOverManyChunksAreTheBruteForceSums) {
  const int count = 300;
  const double edge = 11.5;
  LeesEdwardsBox box(Vec3::Constant(edge), shear_rate);
  box.set_strain(0.37);  // an offset that is not a multiple of anything
  const Positions x = random_positions(count, box, 2 * radius * 1.05, 7);
  const Case c = load_case({{"scene", "shear"},
                            {"particles", {{"kind", "bubble"}, {"radius", radius}, {"positions", positions_json(x)},
                                           {"box", edge}}},
                            {"model", {{"h_min", 1e-5}, {"h_cut", 2e-5}}},
                            {"flow", {{"viscosity", viscosity}, {"shear_rate", shear_rate}}},
                            {"run", {{"strain", 0.01}}}});
  ASSERT_FALSE(make_direct_forces(c).empty()) << "bubbles carry LJ by default";
  Dynamics dynamics(c, box, x);
  dynamics.step();

  const BruteForce expected = brute_force(c, x, edge, box.lees_edwards_offset());
  const double phi = count * sphere_volume(radius) / std::pow(edge, 3);
  const double drag = far_field_coefficients(c.model.far_field, radius, viscosity, phi).drag;
  double largest_force = 0;
  for (const Vec3& f : expected.force) largest_force = std::max(largest_force, f.norm());
  ASSERT_GT(largest_force, 1e-3) << "the laws must act for the test to mean anything";
  for (int i = 0; i < count; ++i)
    EXPECT_NEAR((dynamics.velocities()[i] * drag - expected.force[i]).norm(), 0, 1e-9 * largest_force)
        << "particle " << i;

  const PairStatistics& s = dynamics.pair_statistics();
  EXPECT_EQ(s.closest_i, expected.closest_i);
  EXPECT_EQ(s.closest_j, expected.closest_j);
  EXPECT_NEAR(s.min_centre_distance, expected.min_distance, 1e-12);
  EXPECT_EQ(s.overlapping_pairs, 0);
}
