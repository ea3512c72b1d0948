// The pair pass (Dynamics' chunked two-pass loop over the neighbour list) against a brute-force sum
// over every pair and every periodic image: the direct forces in the load, the closest pair and the
// lubricated-pair count. Enough bubbles that the list spans many chunks, so a particle's pairs cross
// chunk boundaries while its force is summed in a register; a sheared box, so the Lees-Edwards image
// is in play. Lubrication is kept out (h_cut below every gap): with the far field alone each particle's
// disturbance velocity is its direct force over its drag.
//
// Above parallel_minimum_particles on two threads the pass runs on threads (chunks evaluated apart,
// every sum gathered afterwards in the serial order) on the steps that do not measure stress: the
// direct forces, the statistics and the lubricated pairs must be the one-thread bits.
#include <cstring>
#include <random>
#include <tuple>

#include "engine/core/parallel.hpp"
#include "engine/config/configuration.hpp"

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

namespace {

// A built configuration (phi, count) at radius 0.7 with the case at `case_radius`: above 0.7 the
// closest pairs overlap. The overlap rule is off (0) so such a step runs.
Case dense_case(const std::string& kind, const std::string& integrator, double phi, int count, double case_radius,
                const Json& model = Json::object()) {
  ConfigurationRequest request;
  request.radius = 0.7;
  request.phi = phi;
  request.count = count;
  request.seed = 11;
  const InitialConfiguration base = build_configuration(request);
  const Json particles = {{"kind", kind},
                           {"radius", case_radius},
                           {"positions", positions_json(base.positions)},
                           {"box", base.box_lengths.x()}};
  const Json run = {{"integrator", integrator}, {"dt", 1e-4}, {"strain", 0.01}, {"max_overlap_distance", 0}};
  return load_case({{"scene", "shear"},
                    {"particles", particles},
                    {"model", model},
                    {"flow", {{"viscosity", viscosity}, {"shear_rate", shear_rate}}},
                    {"run", run}});
}

LeesEdwardsBox box_of_case(const Case& c) {
  const auto& L = c.particles.box_lengths;
  return LeesEdwardsBox(Vec3(L[0], L[1], L[2]), c.flow.shear_rate);
}

// What the first step's pair pass leads to, the stress of the second, and the positions after a few
// more (with list rebuilds).
struct PassOutput {
  // The first step's (no stress measured: the pass on threads) disturbance velocities, which carry the
  // direct forces and, through the resistance matrix, the lubricated pairs in their order.
  Positions velocities;
  PairStatistics statistics;
  StressParts stress;  // the second step's: the direct laws' and the lubricated pairs' virials
  std::vector<Mat3> particle_stress;
  Positions positions;
  std::int64_t rebuilds = 0;
};

PassOutput run_on(const Case& c, int threads, std::vector<double> radii = {}) {
#ifdef _OPENMP
  const int previous = omp_get_max_threads();
  omp_set_num_threads(threads);
#endif
  EXPECT_EQ(runs_parallel(static_cast<int>(c.particles.positions.size())), threads > 1)
      << "the threaded pair pass must be the one under test";
  Dynamics d(c, box_of_case(c), c.particles.positions, std::move(radii));
  d.step(/*measure_stress=*/false);
  PassOutput out{d.velocities(), d.pair_statistics(), {}, {}, {}, 0};
  d.step(/*measure_stress=*/true);
  out.stress = d.stress();
  out.particle_stress = d.particle_stress();
  for (int s = 0; s < 11; ++s) d.step(s % 4 == 0);
  out.positions = d.positions();
  out.rebuilds = d.neighbour_rebuilds();
#ifdef _OPENMP
  omp_set_num_threads(previous);
#endif
  return out;
}

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool same_bits(const Positions& a, const Positions& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

void expect_same_bits(const PassOutput& one, const PassOutput& two, const std::string& label) {
  EXPECT_TRUE(same_bits(one.velocities, two.velocities)) << label << ": direct forces (velocities)";
  const PairStatistics &s1 = one.statistics, &s2 = two.statistics;
  EXPECT_TRUE(same_bits(s1.min_centre_distance, s2.min_centre_distance)) << label;
  EXPECT_EQ(s1.closest_i, s2.closest_i) << label;
  EXPECT_EQ(s1.closest_j, s2.closest_j) << label;
  EXPECT_TRUE(same_bits(s1.min_contact_ratio, s2.min_contact_ratio)) << label;
  EXPECT_EQ(s1.contact_closest_i, s2.contact_closest_i) << label;
  EXPECT_EQ(s1.contact_closest_j, s2.contact_closest_j) << label;
  EXPECT_EQ(s1.overlapping_pairs, s2.overlapping_pairs) << label;
  EXPECT_TRUE(same_bits(s1.deepest_overlap, s2.deepest_overlap)) << label;
  EXPECT_EQ(s1.pairs_at_cap, s2.pairs_at_cap) << label;
  EXPECT_EQ(s1.pairs_with_zeroed_coefficient, s2.pairs_with_zeroed_coefficient) << label;
  EXPECT_TRUE(same_bits(one.stress.lubrication, two.stress.lubrication)) << label << ": lubricated pairs' virial";
  ASSERT_EQ(one.stress.direct.size(), two.stress.direct.size()) << label;
  for (const auto& [law, virial] : one.stress.direct)
    EXPECT_TRUE(same_bits(virial, two.stress.direct.at(law))) << label << ": virial of " << law;
  ASSERT_EQ(one.particle_stress.size(), two.particle_stress.size()) << label;
  int differing = 0;
  for (std::size_t i = 0; i < one.particle_stress.size(); ++i)
    differing += same_bits(one.particle_stress[i], two.particle_stress[i]) ? 0 : 1;
  EXPECT_EQ(differing, 0) << label << ": particle stresses";
  EXPECT_TRUE(same_bits(one.positions, two.positions)) << label << ": positions after 13 steps";
  EXPECT_EQ(one.rebuilds, two.rebuilds) << label;
}

// Radii 0.85 a to 1.05 a on a fixed pattern.
std::vector<double> mixed_radii(const Case& c) {
  std::vector<double> radii(c.particles.positions.size());
  for (std::size_t i = 0; i < radii.size(); ++i)
    radii[i] = c.particles.radius * (0.85 + 0.2 * static_cast<double>((i * 37) % 100) / 100.0);
  return radii;
}

}  // namespace

TEST(PairPassThreads, TwoThreadsGiveTheOneThreadForcesStatisticsLubricatedPairsAndVirials) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#endif
  const int count = parallel_minimum_particles + 300;
  // LJ, elastic (a small delta_max: some pairs at the cap) and repulsion on dense overlapping bubbles
  // over hundreds of chunks; midpoint's half step measures nothing; spheres (repulsion only) have six
  // unknowns per particle.
  const Json all_laws = {{"repulsion", {{"strength", 5}}}, {"elastic", {{"delta_max", 0.002}}}};
  const Case bubbles = dense_case("bubble", "midpoint", 0.5, count, 0.72, all_laws);
  const Case spheres = dense_case("sphere", "euler", 0.4, count, 0.7);
  const Case inertial = dense_case("bubble", "inertial", 0.4, count, 0.7);
  const std::vector<double> equal;  // every particle at particles.radius
  for (const auto& [label, c, radii] :
       {std::tuple{"bubbles", bubbles, equal}, std::tuple{"mixed bubbles", bubbles, mixed_radii(bubbles)},
        std::tuple{"spheres", spheres, equal}, std::tuple{"inertial bubbles", inertial, equal}}) {
    const PassOutput one = run_on(c, 1, radii);
    const PassOutput two = run_on(c, 2, radii);
    expect_same_bits(one, two, label);
    if (std::string(label) == "bubbles") {
      // The statistics and laws the comparison is about must be in play.
      EXPECT_GT(one.statistics.overlapping_pairs, 0);
      EXPECT_GT(one.statistics.pairs_at_cap, 0);
      EXPECT_EQ(one.stress.direct.size(), 3u);
      EXPECT_NE(one.stress.lubrication(0, 1), 0.0);
    }
  }
}

// The serial pass throws at the first coincident pair in list order; on threads the same pair is named.
TEST(PairPassThreads, CoincidentCentresAreReportedForTheFirstPairOnAnyThreadCount) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#endif
  Case c = dense_case("bubble", "euler", 0.3, parallel_minimum_particles + 300, 0.7);
  Positions x = c.particles.positions;
  x[2301] = x[2300];  // in the second half of the list: the second thread's block
  x[11] = x[10];
  auto message_on = [&](int threads) {
#ifdef _OPENMP
    const int previous = omp_get_max_threads();
    omp_set_num_threads(threads);
#endif
    std::string message = "no failure";
    try {
      Dynamics d(c, box_of_case(c), x);
      d.step();
    } catch (const SimulationFailure& failure) {
      message = failure.what();
    }
#ifdef _OPENMP
    omp_set_num_threads(previous);
#endif
    return message;
  };
  const std::string one = message_on(1);
  EXPECT_NE(one.find("particles 10 and 11 coincide"), std::string::npos) << one;
  EXPECT_EQ(message_on(2), one);
}
