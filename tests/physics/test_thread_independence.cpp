// Above parallel_minimum_particles the pair loops, the assembly and the solver run on threads, and
// on one thread they take cheaper serial forms (scatter product, blocks written in place). Every
// sum keeps its order, so a step gives the same bits on 1 and on 2 threads, at equal and at mixed radii.
#include "tests/physics/shear_fixtures.hpp"

#include <cstring>

#include "engine/core/parallel.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

struct Snapshot {
  Positions positions;
  Mat3 stress;
};

// Radii 0.85 a to a on a fixed pattern: no gap of the built configuration closes.
std::vector<double> shrunk_radii(const Case& c) {
  std::vector<double> radii(c.particles.positions.size());
  for (std::size_t i = 0; i < radii.size(); ++i)
    radii[i] = c.particles.radius * (0.85 + 0.15 * static_cast<double>((i * 37) % 100) / 100.0);
  return radii;
}

// `radii` empty: every particle at particles.radius.
Snapshot run_steps(const Case& c, int threads, int steps, std::vector<double> radii = {}) {
#ifdef _OPENMP
  const int previous = omp_get_max_threads();
  omp_set_num_threads(threads);
#endif
  Dynamics d(c, box_of(c), c.particles.positions, std::move(radii));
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

TEST(ThreadIndependence, OneAndTwoThreadsGiveTheSameBits) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#endif
  for (const auto& [kind, integrator] : {std::pair{"sphere", "euler"}, std::pair{"bubble", "midpoint"},
                                         std::pair{"sphere", "inertial"}}) {
    const Case c = built_shear_case(kind, integrator, 0.3, parallel_minimum_particles + 200, 8);
    const Snapshot one = run_steps(c, 1, 4);
    const Snapshot two = run_steps(c, 2, 4);
    EXPECT_TRUE(same_bits(one, two)) << kind << " " << integrator;
    EXPECT_GT(std::abs(one.stress(0, 1)), 0.0) << kind << " " << integrator;
  }
}

TEST(MixedRadiiThreads, OneAndTwoThreadsGiveTheSameBits) {
#ifndef _OPENMP
  FAIL() << "built without OpenMP: the threaded pair loops cannot be compared";
#endif
  for (const auto& [kind, integrator] : {std::pair{"sphere", "euler"}, std::pair{"bubble", "midpoint"},
                                         std::pair{"sphere", "inertial"}}) {
    const Case c = built_shear_case(kind, integrator, 0.3, parallel_minimum_particles + 200, 8);
    const Snapshot one = run_steps(c, 1, 3, shrunk_radii(c));
    const Snapshot two = run_steps(c, 2, 3, shrunk_radii(c));
    EXPECT_TRUE(same_bits(one, two)) << kind << " " << integrator;
    EXPECT_GT(std::abs(one.stress(0, 1)), 0.0) << kind << " " << integrator;
  }
}
