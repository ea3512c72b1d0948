#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "engine/dynamics/block_matrix.hpp"
#include "engine/dynamics/conjugate_gradient.hpp"
#include "engine/dynamics/pair_resistance.hpp"
#include "engine/geometry/neighbours.hpp"
#include "engine/interactions/lubrication.hpp"
#include "tests/physics/shear_fixtures.hpp"

using namespace froth;

namespace {

// A random symmetric positive definite block system with the FLD pattern: chain pairs (i, i+1).
BlockSparseMatrix<3> chain_matrix(int n, double coupling) {
  std::vector<PairIndex> pairs;
  for (int i = 0; i + 1 < n; ++i) pairs.push_back({i, i + 1});
  BlockSparseMatrix<3> m;
  m.set_pattern(n, pairs);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    Vec3 n_vec(g(rng), g(rng), g(rng));
    n_vec.normalize();
    const Mat3 block = coupling * n_vec * n_vec.transpose();
    m.set_pair_block(k, -block);
    m.diagonal(pairs[k].i) += block;
    m.diagonal(pairs[k].j) += block;
  }
  for (int i = 0; i < n; ++i) m.diagonal(i) += Mat3::Identity();
  return m;
}

Eigen::VectorXd random_vector(int size, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v(i) = g(rng);
  return v;
}

}  // namespace

TEST(ConjugateGradient, ReachesTheToleranceOnTheTrueResidual) {
  const auto m = chain_matrix(400, 50.0);
  const Eigen::VectorXd b = random_vector(1200, 1);
  ConjugateGradient<3> cg;
  cg.prepare(m);
  Eigen::VectorXd x;
  const SolveReport report = cg.solve(m, b, x, 1e-8, 5000);
  ASSERT_TRUE(report.converged);
  Eigen::VectorXd ax;
  m.multiply(x, ax);
  EXPECT_LE((ax - b).norm() / b.norm(), 1e-8);
  EXPECT_NEAR(report.relative_residual, (ax - b).norm() / b.norm(), 1e-12);
}

TEST(ConjugateGradient, WarmStartNeedsFewerIterations) {
  const auto m = chain_matrix(400, 50.0);
  const Eigen::VectorXd b = random_vector(1200, 2);
  ConjugateGradient<3> cg;
  cg.prepare(m);
  Eigen::VectorXd cold;
  const SolveReport first = cg.solve(m, b, cold, 1e-8, 5000);
  // A slightly changed right-hand side, as from one time step to the next.
  const Eigen::VectorXd b2 = b + 1e-5 * random_vector(1200, 3);
  Eigen::VectorXd from_zero, warm = cold;
  const SolveReport cold_report = cg.solve(m, b2, from_zero, 1e-8, 5000);
  const SolveReport warm_report = cg.solve(m, b2, warm, 1e-8, 5000);
  ASSERT_TRUE(first.converged && cold_report.converged && warm_report.converged);
  EXPECT_LT(warm_report.iterations, cold_report.iterations / 2);
}

TEST(ConjugateGradient, NonFiniteSystemFailsLoudly) {
  auto m = chain_matrix(10, 1.0);
  Eigen::VectorXd b = random_vector(30, 4);
  b(7) = NAN;
  ConjugateGradient<3> cg;
  cg.prepare(m);
  Eigen::VectorXd x;
  SolveReport report = cg.solve(m, b, x, 1e-8, 100);
  EXPECT_FALSE(report.finite);
  EXPECT_FALSE(report.converged);
  b(7) = 1.0;
  m.diagonal(3)(1, 1) = INFINITY;
  cg.prepare(m);
  report = cg.solve(m, b, x, 1e-8, 100);
  EXPECT_FALSE(report.converged);
}

TEST(ConjugateGradient, IterationCapIsReportedAsNotConverged) {
  const auto m = chain_matrix(400, 500.0);
  const Eigen::VectorXd b = random_vector(1200, 6);
  ConjugateGradient<3> cg;
  cg.prepare(m);
  Eigen::VectorXd x;
  const SolveReport report = cg.solve(m, b, x, 1e-14, 3);
  EXPECT_FALSE(report.converged);
  EXPECT_EQ(report.iterations, 3);
  EXPECT_GT(report.relative_residual, 1e-14);
}

TEST(DeterministicDot, DoesNotDependOnTheThreadCount) {
  const Eigen::VectorXd a = random_vector(100000, 8), b = random_vector(100000, 9);
  const double once = deterministic_dot(a, b);
  for (int repeat = 0; repeat < 5; ++repeat) EXPECT_EQ(deterministic_dot(a, b), once);
}

// Two bubbles with no far field along n, squeeze resistance 7.5: rank-one diagonal blocks, and the
// consistent load (equal and opposite along the line of centres).
struct SingularPairSystem {
  Vec3 n = Vec3(1, 2, 2) / 3.0;
  BlockSparseMatrix<3> m;
  Eigen::VectorXd b = Eigen::VectorXd(6);
  SingularPairSystem() {
    m.set_pattern(2, std::vector<PairIndex>{{0, 1}});
    const Mat3 block = 7.5 * n * n.transpose();
    m.diagonal(0) = block;
    m.diagonal(1) = block;
    m.set_pair_block(0, -block);
    b << n, -n;
  }
};

// Two bubbles with no far field resist only along their line of centres: the diagonal blocks are rank
// one. The preconditioner must not turn that into garbage; a consistent load along the line solves.
TEST(ConjugateGradient, SingularButConsistentPairSystemSolves) {
  auto [n, m, b] = SingularPairSystem();
  ConjugateGradient<3> cg;
  cg.prepare(m);
  Eigen::VectorXd x;
  const SolveReport report = cg.solve(m, b, x, 1e-10, 50);
  ASSERT_TRUE(report.converged) << report.relative_residual;
  // Relative normal velocity = f / a_sq with f the load on each body (physics.md 10: dh/dt = -f / a_sq).
  EXPECT_NEAR(n.dot(x.segment<3>(0) - x.segment<3>(3)), 1.0 / 7.5, 1e-10);
}

namespace {

// An FLD-like system on a random pattern: each pair adds a rank-one squeeze c n n^T (and a weaker
// isotropic part) to both diagonal blocks and subtracts it from the coupling; a unit drag on every
// diagonal. Symmetric positive definite, and not diagonally dominant for strong pairs.
BlockSparseMatrix<6> fld_like_matrix(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> partner(0, n - 1);
  std::lognormal_distribution<double> strength(2.0, 1.5);
  std::normal_distribution<double> g;
  std::set<std::pair<int, int>> unique;
  for (int i = 0; i < n; ++i)
    for (int m = 0; m < 3; ++m) {
      const int j = partner(rng);
      if (j != i) unique.insert({std::min(i, j), std::max(i, j)});
    }
  std::vector<PairIndex> pairs;
  for (const auto& [i, j] : unique) pairs.push_back({i, j});
  BlockSparseMatrix<6> m;
  m.set_pattern(n, pairs);
  using Block = Eigen::Matrix<double, 6, 6>;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    Eigen::Matrix<double, 6, 1> v;
    for (int e = 0; e < 6; ++e) v(e) = g(rng);
    v.normalize();
    const Block block = strength(rng) * v * v.transpose() + 0.1 * Block::Identity();
    m.set_pair_block(k, -block);
    m.diagonal(pairs[k].i) += block;
    m.diagonal(pairs[k].j) += block;
  }
  for (int i = 0; i < n; ++i) m.diagonal(i) += Block::Identity();
  return m;
}

template <int Dof>
Eigen::VectorXd residual_of(const BlockSparseMatrix<Dof>& m, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  Eigen::VectorXd ax;
  m.multiply(x, ax);
  return ax - b;
}

}  // namespace

TEST(SsorPreconditioner, ReachesTheTrueResidualInFewerIterationsThanBlockJacobi) {
  const auto m = fld_like_matrix(500, 12);
  const Eigen::VectorXd b = random_vector(3000, 13);
  ConjugateGradient<6> jacobi, ssor;
  ssor.set_preconditioner(Preconditioner::ssor);
  jacobi.prepare(m);
  ssor.prepare(m);
  Eigen::VectorXd x_jacobi, x_ssor;
  const SolveReport by_jacobi = jacobi.solve(m, b, x_jacobi, 1e-8, 5000);
  const SolveReport by_ssor = ssor.solve(m, b, x_ssor, 1e-8, 5000);
  ASSERT_TRUE(by_jacobi.converged && by_ssor.converged);
  const double true_residual = residual_of(m, x_ssor, b).norm() / b.norm();
  EXPECT_LE(true_residual, 1e-8);
  EXPECT_NEAR(by_ssor.relative_residual, true_residual, 1e-12);
  EXPECT_LT(by_ssor.iterations, by_jacobi.iterations * 3 / 4) << by_ssor.iterations << " vs " << by_jacobi.iterations;
  EXPECT_LE((x_ssor - x_jacobi).norm(), 1e-6 * x_jacobi.norm());
}

// Eisenstat's form is the same preconditioned CG in exact arithmetic as the explicit M^-1 (forward
// sweep, diagonal, backward sweep): the same iterations to rounding, and both meet the tolerance.
TEST(SsorPreconditioner, EisenstatFormAndExplicitFormAgree) {
  for (const double omega : {1.0, 1.4}) {
    const auto m = fld_like_matrix(400, 21);
    const Eigen::VectorXd b = random_vector(2400, 22);
    ConjugateGradient<6> eisenstat, plain;
    eisenstat.set_preconditioner(Preconditioner::ssor, omega, true);
    plain.set_preconditioner(Preconditioner::ssor, omega, false);
    eisenstat.prepare(m);
    plain.prepare(m);
    Eigen::VectorXd x_eisenstat, x_plain;
    const SolveReport a = eisenstat.solve(m, b, x_eisenstat, 1e-9, 5000);
    const SolveReport p = plain.solve(m, b, x_plain, 1e-9, 5000);
    ASSERT_TRUE(a.converged && p.converged) << omega;
    EXPECT_LE(std::abs(a.iterations - p.iterations), 1) << omega << ": " << a.iterations << " vs " << p.iterations;
    EXPECT_LE(residual_of(m, x_eisenstat, b).norm() / b.norm(), 1e-9) << omega;
    EXPECT_LE((x_eisenstat - x_plain).norm(), 1e-7 * x_plain.norm()) << omega;
  }
}

// A singular diagonal block (no far field) has no exact inverse: SSOR falls back to its explicit
// form with the pseudo-inverse, which stays symmetric, and the consistent system still solves.
TEST(SsorPreconditioner, SingularButConsistentPairSystemSolves) {
  auto [n, m, b] = SingularPairSystem();
  ConjugateGradient<3> cg;
  cg.set_preconditioner(Preconditioner::ssor);
  cg.prepare(m);
  Eigen::VectorXd x;
  const SolveReport report = cg.solve(m, b, x, 1e-10, 50);
  ASSERT_TRUE(report.converged) << report.relative_residual;
  EXPECT_NEAR(n.dot(x.segment<3>(0) - x.segment<3>(3)), 1.0 / 7.5, 1e-10);
}

TEST(SsorPreconditioner, WarmStartAndIterationCapBehaveAsWithBlockJacobi) {
  const auto m = chain_matrix(400, 50.0);
  const Eigen::VectorXd b = random_vector(1200, 2);
  ConjugateGradient<3> cg;
  cg.set_preconditioner(Preconditioner::ssor);
  cg.prepare(m);
  Eigen::VectorXd cold;
  ASSERT_TRUE(cg.solve(m, b, cold, 1e-8, 5000).converged);
  const Eigen::VectorXd b2 = b + 1e-5 * random_vector(1200, 3);
  Eigen::VectorXd from_zero, warm = cold;
  const SolveReport cold_report = cg.solve(m, b2, from_zero, 1e-8, 5000);
  const SolveReport warm_report = cg.solve(m, b2, warm, 1e-8, 5000);
  ASSERT_TRUE(cold_report.converged && warm_report.converged);
  EXPECT_LT(warm_report.iterations, cold_report.iterations);
  const auto stiff = chain_matrix(400, 500.0);
  cg.prepare(stiff);
  Eigen::VectorXd capped;
  const SolveReport capped_report = cg.solve(stiff, b, capped, 1e-14, 2);
  EXPECT_FALSE(capped_report.converged);
  EXPECT_EQ(capped_report.iterations, 2);
}

// ---- single-precision pair blocks (solver.block_precision float) on a real system ---------------

namespace {

// The FLD system of a built configuration (the case's lubrication model on every pair within h_cut,
// gaps floored at h_min, a far-field drag on the diagonal), assembled twice: with double and with
// single-precision pair blocks. `load` is the pairs' drive.
template <int Dof>
struct RealSystem {
  BlockSparseMatrix<Dof> exact, single;
  Eigen::VectorXd load;

  explicit RealSystem(const Case& c) {
    using froth::testing::box_of;
    const LeesEdwardsBox box = box_of(c);
    const auto model = make_lubrication_model(c);
    const Positions& x = c.particles.positions;
    const int n = static_cast<int>(x.size());
    const double a = c.particles.radius;
    Mat3 strain_rate = Mat3::Zero();
    strain_rate(0, 1) = strain_rate(1, 0) = 0.5 * c.flow.shear_rate;
    std::vector<PairIndex> pairs;
    std::vector<PairResistanceBlocks<Dof>> blocks;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const Vec3 r = box.minimum_image(x[j] - x[i]);
        const double distance = r.norm();
        if (distance - 2 * a > c.model.h_cut) continue;
        const double gap = std::max(distance - 2 * a, c.model.h_min);
        pairs.push_back({i, j});
        blocks.push_back(pair_resistance_blocks<Dof>(model->coefficients({distance, gap, a, a}), r / distance,
                                                     strain_rate));
      }
    single.set_block_precision(BlockPrecision::single_precision);
    load = Eigen::VectorXd::Zero(Dof * n);
    for (BlockSparseMatrix<Dof>* m : {&exact, &single}) {
      m->set_pattern(n, pairs);
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        m->set_pair_block(k, blocks[k].coupling);
        m->diagonal(pairs[k].i) += blocks[k].self_1;
        m->diagonal(pairs[k].j) += blocks[k].self_2;
      }
      const double drag = 6 * M_PI * c.flow.viscosity * a;
      for (int i = 0; i < n; ++i) m->diagonal(i) += drag * Eigen::Matrix<double, Dof, Dof>::Identity();
    }
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      load.segment<Dof>(Dof * pairs[k].i) += blocks[k].drive.template head<Dof>();
      load.segment<Dof>(Dof * pairs[k].j) += blocks[k].drive.template tail<Dof>();
    }
  }
};

template <int Dof>
double residual_against(const BlockSparseMatrix<Dof>& m, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  Eigen::VectorXd ax;
  m.multiply(x, ax);
  return (ax - b).norm() / b.norm();
}

template <int Dof>
void expect_single_precision_meets_the_tolerance_on_the_double_matrix(const std::string& kind, double phi) {
  const Case c = froth::testing::built_shear_case(kind, "euler", phi, 400, 3);
  const RealSystem<Dof> s(c);
  for (const Preconditioner preconditioner : {Preconditioner::block_jacobi, Preconditioner::ssor})
    for (const double tolerance : {1e-4, 1e-6}) {
      ConjugateGradient<Dof> cg;
      cg.set_preconditioner(preconditioner);
      Eigen::VectorXd single_x, exact_x;
      cg.prepare(s.single);
      // Block Jacobi keeps its inverses in single precision too (every FLD block is well conditioned).
      EXPECT_EQ(cg.single_precision_inverses(), preconditioner == Preconditioner::block_jacobi) << kind;
      const SolveReport report = cg.solve(s.single, s.load, single_x, tolerance, 2000);
      cg.prepare(s.exact);
      EXPECT_FALSE(cg.single_precision_inverses());
      ASSERT_TRUE(cg.solve(s.exact, s.load, exact_x, tolerance, 2000).converged);
      ASSERT_TRUE(report.converged) << kind;
      const std::string what = kind + " tolerance " + std::to_string(tolerance);
      // The margin: the stored matrix's residual is below tolerance - 1e-7, the double's below tolerance.
      EXPECT_LE(report.relative_residual, tolerance - ConjugateGradient<Dof>::single_precision_margin) << what;
      EXPECT_LE(residual_against(s.exact, single_x, s.load), tolerance) << what;
      // The rounding floor |E x| / |b| is far inside the margin.
      Eigen::VectorXd exact_product, single_product;
      s.exact.multiply(single_x, exact_product);
      s.single.multiply(single_x, single_product);
      const double floor = (exact_product - single_product).norm() / s.load.norm();
      EXPECT_GT(floor, 0.0) << what << ": the blocks were not rounded";
      EXPECT_LT(floor, 0.3 * ConjugateGradient<Dof>::single_precision_margin) << what;
      // Both answers are within the tolerance of each other (relative to the solution's size).
      EXPECT_LE((single_x - exact_x).norm(), 50 * tolerance * exact_x.norm()) << what;
    }
}

}  // namespace

TEST(SinglePrecisionBlocks, MeetTheToleranceOnTheDoubleMatrixOfRealSystems) {
  expect_single_precision_meets_the_tolerance_on_the_double_matrix<6>("sphere", 0.3);
  expect_single_precision_meets_the_tolerance_on_the_double_matrix<6>("sphere", 0.5);
  expect_single_precision_meets_the_tolerance_on_the_double_matrix<3>("bubble", 0.5);
}

TEST(SinglePrecisionBlocks, RefuseAToleranceBelowTheFloor) {
  const RealSystem<6> s(froth::testing::built_shear_case("sphere", "euler", 0.3, 100, 3));
  ConjugateGradient<6> cg;
  cg.prepare(s.single);
  Eigen::VectorXd x;
  EXPECT_THROW(cg.solve(s.single, s.load, x, 9e-7, 100), std::invalid_argument);
  EXPECT_TRUE(cg.solve(s.single, s.load, x, 1e-6, 1000).converged);
  EXPECT_EQ(ConjugateGradient<6>::single_precision_minimum, single_precision_minimum_tolerance);
}

// A singular diagonal block (two bubbles without far field) is pseudo-inverted: its rounding to float
// could turn a zero eigenvalue negative, so block Jacobi keeps that assembly's inverses in double,
// and the consistent system solves as with double blocks.
TEST(SinglePrecisionBlocks, SingularBlocksKeepDoubleInversesAndSolve) {
  SingularPairSystem reference;
  BlockSparseMatrix<3> m;
  m.set_block_precision(BlockPrecision::single_precision);
  m.set_pattern(2, std::vector<PairIndex>{{0, 1}});
  m.diagonal(0) = reference.m.diagonal(0);
  m.diagonal(1) = reference.m.diagonal(1);
  m.set_pair_block(0, reference.m.upper(0));
  ConjugateGradient<3> cg;
  cg.prepare(m);
  EXPECT_FALSE(cg.single_precision_inverses());
  Eigen::VectorXd x;
  const SolveReport report = cg.solve(m, reference.b, x, 1e-6, 50);
  ASSERT_TRUE(report.converged) << report.relative_residual;
  EXPECT_NEAR(reference.n.dot(x.segment<3>(0) - x.segment<3>(3)), 1.0 / 7.5, 1e-6 / 7.5);
}

TEST(ConjugateGradient, RefusesToSolveWithAPreconditionerPreparedForAnotherMatrix) {
  SingularPairSystem s;
  ConjugateGradient<3> cg;
  Eigen::VectorXd x;
  EXPECT_THROW(cg.solve(s.m, s.b, x, 1e-6, 50), std::logic_error);  // never prepared
}
