// solver.preconditioner and solver.predictor (issue 18): each stays within the solver tolerance of
// the defaults, keeps results independent of the thread count, and a predictor's history restores
// so that a resumed run continues bit for bit.
#include "tests/physics/shear_fixtures.hpp"

#include <cstring>
#include <tuple>

#include "engine/core/parallel.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

bool same_bits(const Positions& a, const Positions& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

Case with_solver(Case c, const std::string& preconditioner, const std::string& predictor, double tolerance = 1e-6) {
  c.solver.preconditioner = preconditioner;
  c.solver.predictor = predictor;
  c.solver.tolerance = tolerance;
  return c;
}

struct Outcome {
  Positions positions;
  double eta_r = 0;
  double iterations = 0;  // mean per solve
};

Outcome run_steps(const Case& c, int steps) {
  Dynamics d(c, box_of(c), c.particles.positions);
  int solves = 0, iterations = 0;
  for (int s = 0; s < steps; ++s) {
    d.step(true);
    for (const SolveReport& r : d.step_solves()) {
      ++solves;
      iterations += r.iterations;
    }
  }
  return {d.positions(), eta_r_of(d, c), solves ? static_cast<double>(iterations) / solves : 0.0};
}

}  // namespace

// Uninterrupted 6 steps against 3 steps, state(), a fresh Dynamics restored from it, 3 more. Without
// the history the resumed run would differ: the test also shows that the predictor uses it.
TEST(SolverPredictor, HistoryInTheStateResumesBitForBit) {
  for (const auto& [integrator, predictor] : {std::pair{"midpoint", "latest"}, std::pair{"euler", "linear"},
                                              std::pair{"midpoint", "linear"}}) {
    const Case c = with_solver(built_shear_case("sphere", integrator, 0.4, 120, 3), "block_jacobi", predictor);
    const Outcome uninterrupted = run_steps(c, 6);
    Dynamics first(c, box_of(c), c.particles.positions);
    for (int s = 0; s < 3; ++s) first.step(true);
    const DynamicsState saved = first.state();
    ASSERT_FALSE(saved.solve_history.empty()) << integrator << " " << predictor;
    Dynamics resumed(c, box_of(c), c.particles.positions);
    resumed.restore(saved);
    for (int s = 0; s < 3; ++s) resumed.step(true);
    EXPECT_TRUE(same_bits(resumed.positions(), uninterrupted.positions)) << integrator << " " << predictor;
    DynamicsState forgetful = saved;
    forgetful.solve_history.clear();
    Dynamics without_history(c, box_of(c), c.particles.positions);
    without_history.restore(forgetful);
    for (int s = 0; s < 3; ++s) without_history.step(true);
    EXPECT_FALSE(same_bits(without_history.positions(), uninterrupted.positions)) << integrator << " " << predictor;
  }
}

// With euler the last solve's solution is the one in hand: `latest` starts every solve where
// `previous` does, so the runs agree bit for bit.
TEST(SolverPredictor, LatestIsPreviousForEuler) {
  const Case c = built_shear_case("bubble", "euler", 0.4, 120, 4);
  EXPECT_TRUE(same_bits(run_steps(with_solver(c, "block_jacobi", "latest"), 4).positions,
                        run_steps(with_solver(c, "block_jacobi", "previous"), 4).positions));
}

// Every choice solves the same system to the same tolerance: eta_r agrees to about the tolerance,
// and SSOR needs fewer iterations than block Jacobi.
TEST(SolverChoices, AgreeWithTheDefaultsWithinTheTolerance) {
  for (const auto& [kind, integrator] : {std::pair{"sphere", "euler"}, std::pair{"sphere", "midpoint"},
                                         std::pair{"bubble", "midpoint"}}) {
    const Case c = built_shear_case(kind, integrator, 0.4, 150, 5);
    const Outcome reference = run_steps(with_solver(c, "block_jacobi", "previous", 1e-8), 4);
    const Outcome jacobi = run_steps(with_solver(c, "block_jacobi", "previous", 1e-6), 4);
    const Outcome ssor = run_steps(with_solver(c, "ssor", "previous", 1e-6), 4);
    const Outcome latest = run_steps(with_solver(c, "ssor", "latest", 1e-6), 4);
    const double scale = std::abs(reference.eta_r);
    for (const Outcome* r : {&jacobi, &ssor, &latest})
      EXPECT_LE(std::abs(r->eta_r - reference.eta_r), 1e-5 * scale) << kind << " " << integrator;
    EXPECT_FALSE(same_bits(ssor.positions, jacobi.positions)) << "the SSOR path did not run";
    EXPECT_LT(ssor.iterations, 0.75 * jacobi.iterations) << kind << " " << integrator;
  }
}

TEST(SolverChoices, SsorGivesTheSameBitsOnOneAndTwoThreads) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#else
  const int previous = omp_get_max_threads();
  const Case c = with_solver(built_shear_case("sphere", "midpoint", 0.3, parallel_minimum_particles + 200, 8), "ssor",
                             "latest");
  omp_set_num_threads(1);
  const Outcome one = run_steps(c, 3);
  omp_set_num_threads(2);
  const Outcome two = run_steps(c, 3);
  omp_set_num_threads(previous);
  EXPECT_TRUE(same_bits(one.positions, two.positions));
  EXPECT_EQ(one.eta_r, two.eta_r);
#endif
}

// solver.block_precision float: the same run within the tolerance (eta_r, positions), on one and two
// threads bit for bit, with either preconditioner; below its tolerance range the dynamics refuses it.
namespace {

Case with_float_blocks(Case c) {
  c.solver.block_precision = "float";
  return c;
}

}  // namespace

TEST(SinglePrecisionBlocks, AgreeWithDoubleBlocksWithinTheTolerance) {
  for (const auto& [kind, integrator, preconditioner] :
       {std::tuple{"sphere", "euler", "block_jacobi"}, std::tuple{"sphere", "midpoint", "ssor"},
        std::tuple{"bubble", "midpoint", "block_jacobi"}, std::tuple{"bubble", "euler", "ssor"}}) {
    const Case c = built_shear_case(kind, integrator, 0.45, 150, 5);
    const Outcome reference = run_steps(with_solver(c, preconditioner, "previous", 1e-9), 4);
    const Outcome exact = run_steps(with_solver(c, preconditioner, "previous", 1e-6), 4);
    const Outcome single = run_steps(with_float_blocks(with_solver(c, preconditioner, "previous", 1e-6)), 4);
    const std::string what = std::string(kind) + " " + integrator + " " + preconditioner;
    EXPECT_FALSE(same_bits(single.positions, exact.positions)) << what << ": the float path did not run";
    const double scale = std::abs(reference.eta_r);
    EXPECT_LE(std::abs(single.eta_r - reference.eta_r), 1e-5 * scale) << what;
    EXPECT_LE(std::abs(exact.eta_r - reference.eta_r), 1e-5 * scale) << what;
    // Rounding the blocks moves no solve by more than the tolerance does: the iterations match within one.
    EXPECT_NEAR(single.iterations, exact.iterations, 1.0) << what;
  }
}

TEST(SinglePrecisionBlocks, GiveTheSameBitsOnOneAndTwoThreads) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#else
  const int previous = omp_get_max_threads();
  for (const char* preconditioner : {"block_jacobi", "ssor"}) {
    const Case c = with_float_blocks(with_solver(
        built_shear_case("sphere", "midpoint", 0.3, parallel_minimum_particles + 200, 8), preconditioner, "latest"));
    omp_set_num_threads(1);
    const Outcome one = run_steps(c, 3);
    omp_set_num_threads(2);
    const Outcome two = run_steps(c, 3);
    omp_set_num_threads(previous);
    EXPECT_TRUE(same_bits(one.positions, two.positions)) << preconditioner;
    EXPECT_EQ(one.eta_r, two.eta_r) << preconditioner;
  }
#endif
}

TEST(SinglePrecisionBlocks, TheDynamicsRefusesAToleranceBelowTheirRange) {
  const Case c = with_float_blocks(with_solver(built_shear_case("sphere", "euler", 0.3, 60, 2), "block_jacobi",
                                               "previous", 1e-7));
  try {
    Dynamics d(c, box_of(c), c.particles.positions);
    FAIL() << "accepted tolerance 1e-7 with float blocks";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "solver.block_precision");
    EXPECT_NE(std::string(e.what()).find("[1e-06, 1)"), std::string::npos) << e.what();
  }
}

// Float blocks hold nothing a checkpoint must carry: the matrix is assembled afresh from the state
// every step, so a resumed run continues the uninterrupted one bit for bit.
TEST(SinglePrecisionBlocks, ResumedRunsContinueBitForBit) {
  for (const char* preconditioner : {"block_jacobi", "ssor"}) {
    const Case c = with_float_blocks(with_solver(built_shear_case("sphere", "midpoint", 0.4, 120, 3), preconditioner,
                                                 "latest"));
    const Outcome uninterrupted = run_steps(c, 6);
    Dynamics first(c, box_of(c), c.particles.positions);
    for (int s = 0; s < 3; ++s) first.step(true);
    Dynamics resumed(c, box_of(c), c.particles.positions);
    resumed.restore(first.state());
    for (int s = 0; s < 3; ++s) resumed.step(true);
    EXPECT_TRUE(same_bits(resumed.positions(), uninterrupted.positions)) << preconditioner;
  }
}
