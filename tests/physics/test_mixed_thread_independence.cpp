// With mixed radii the pair loops still keep their summation order: a step gives the same bits on
// 1 and on 2 threads (as test_thread_independence.cpp checks at equal radii).
#include "tests/physics/shear_fixtures.hpp"

#include <cstring>

#include "engine/core/parallel.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

// Radii 0.85 a to a on a fixed pattern: no gap of the built configuration closes.
std::vector<double> shrunk_radii(const Case& c) {
  std::vector<double> radii(c.particles.positions.size());
  for (std::size_t i = 0; i < radii.size(); ++i)
    radii[i] = c.particles.radius * (0.85 + 0.15 * static_cast<double>((i * 37) % 100) / 100.0);
  return radii;
}

struct Snapshot {
  Positions positions;
  Mat3 stress;
};

Snapshot run_steps(const Case& c, int threads, int steps) {
#ifdef _OPENMP
  const int previous = omp_get_max_threads();
  omp_set_num_threads(threads);
#endif
  Dynamics d(c, box_of(c), c.particles.positions, shrunk_radii(c));
  for (int s = 0; s < steps; ++s) d.step(true);
  Snapshot out{d.positions(), d.stress().total()};
#ifdef _OPENMP
  omp_set_num_threads(previous);
#endif
  return out;
}

bool same_bits(const Snapshot& a, const Snapshot& b) {
  if (a.positions.size() != b.positions.size()) return false;
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    if (std::memcmp(a.positions[i].data(), b.positions[i].data(), sizeof(double) * 3) != 0) return false;
  return std::memcmp(a.stress.data(), b.stress.data(), sizeof(double) * 9) == 0;
}

}  // namespace

TEST(MixedRadiiThreads, OneAndTwoThreadsGiveTheSameBits) {
#ifndef _OPENMP
  FAIL() << "built without OpenMP: the threaded pair loops cannot be compared";
#endif
  for (const auto& [kind, integrator] : {std::pair{"sphere", "euler"}, std::pair{"bubble", "midpoint"},
                                         std::pair{"sphere", "inertial"}}) {
    const Case c = built_shear_case(kind, integrator, 0.3, parallel_minimum_particles + 200, 8);
    const Snapshot one = run_steps(c, 1, 3);
    const Snapshot two = run_steps(c, 2, 3);
    EXPECT_TRUE(same_bits(one, two)) << kind << " " << integrator;
    EXPECT_GT(std::abs(one.stress(0, 1)), 0.0) << kind << " " << integrator;
  }
}
