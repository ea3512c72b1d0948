// The symmetric block matrix's product against a block-by-block reference, and its bitwise
// guarantees: the serial scatter and the row-parallel gathers give the same bits, and so do the
// baseline and AVX2 builds of the kernels (on CPUs that have AVX2).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <set>

#include "engine/dynamics/block_kernels.hpp"
#include "engine/dynamics/block_matrix.hpp"
#include "engine/dynamics/conjugate_gradient.hpp"
#include "engine/geometry/neighbours.hpp"

using namespace froth;

namespace {

// A random pattern (sorted pairs i < j, each row with a few partners anywhere) and random blocks:
// the pair blocks are not symmetric, so a product that used (i, j) where (j, i) belongs shows.
// `reference` is A x summed block by block with Eigen, independently of the kernels.
template <int Dof>
struct RandomSystem {
  std::vector<PairIndex> pairs;
  BlockSparseMatrix<Dof> matrix;
  Eigen::VectorXd x, reference;

  RandomSystem(int n, unsigned seed, BlockPrecision precision = BlockPrecision::double_precision) {
    matrix.set_block_precision(precision);
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> partner(0, n - 1);
    std::normal_distribution<double> g;
    std::set<std::pair<int, int>> unique;
    for (int i = 0; i < n; ++i)
      for (int m = 0; m < 3; ++m) {
        const int j = partner(rng);
        if (j != i) unique.insert({std::min(i, j), std::max(i, j)});
      }
    for (const auto& [i, j] : unique) pairs.push_back({i, j});
    matrix.set_pattern(n, pairs);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      Eigen::Matrix<double, Dof, Dof> block;
      for (int e = 0; e < Dof * Dof; ++e) block.data()[e] = g(rng);
      matrix.set_pair_block(k, block);
    }
    for (int i = 0; i < n; ++i) {
      auto& block = matrix.diagonal(i);
      for (int e = 0; e < Dof * Dof; ++e) block.data()[e] = g(rng);
    }
    x.resize(Dof * n);
    for (int e = 0; e < Dof * n; ++e) x(e) = g(rng);
    reference = Eigen::VectorXd::Zero(Dof * n);
    for (int i = 0; i < n; ++i)
      reference.segment<Dof>(Dof * i) += matrix.diagonal(i) * x.segment<Dof>(Dof * i);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto [i, j] = pairs[k];
      reference.segment<Dof>(Dof * i) += matrix.upper(k) * x.segment<Dof>(Dof * j);
      reference.segment<Dof>(Dof * j) += matrix.upper(k).transpose() * x.segment<Dof>(Dof * i);
    }
  }
};

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

template <int Dof>
void expect_product_matches_reference(int n) {
  const RandomSystem<Dof> s(n, 17 + n);
  Eigen::VectorXd y;
  s.matrix.multiply(s.x, y);
  EXPECT_LE((y - s.reference).norm(), 1e-12 * s.reference.norm()) << "N " << n << ", Dof " << Dof;
}

}  // namespace

TEST(BlockSparseMatrix, ProductMatchesABlockByBlockSumSerialAndParallel) {
  // Below parallel_minimum_particles the scatter runs; above it (with threads) the row gather.
  for (int n : {1, 2, 50, parallel_minimum_particles + 300}) {
    expect_product_matches_reference<3>(n);
    expect_product_matches_reference<6>(n);
  }
}

#ifdef _OPENMP
// The three products: one thread scatters over the upper blocks; threads gather from the stored
// row copies (pattern set with threads) or from the upper blocks of other rows (pattern set with one).
template <int Dof>
void expect_every_product_gives_the_same_bits() {
  const int threads = omp_get_max_threads();
  const int n = parallel_minimum_particles + 500;
  omp_set_num_threads(2);
  const RandomSystem<Dof> mirrored(n, 11);
  omp_set_num_threads(1);
  const RandomSystem<Dof> upper_only(n, 11);
  Eigen::VectorXd scattered, gathered_from_copies, gathered_from_upper;
  mirrored.matrix.multiply(mirrored.x, scattered);
  omp_set_num_threads(2);
  mirrored.matrix.multiply(mirrored.x, gathered_from_copies);
  upper_only.matrix.multiply(upper_only.x, gathered_from_upper);
  omp_set_num_threads(threads);
  EXPECT_TRUE(same_bits(scattered, gathered_from_copies)) << "Dof " << Dof;
  EXPECT_TRUE(same_bits(scattered, gathered_from_upper)) << "Dof " << Dof;
  EXPECT_LE((scattered - mirrored.reference).norm(), 1e-12 * mirrored.reference.norm());
}
#endif

TEST(BlockSparseMatrix, ScatterAndBothRowGathersGiveTheSameBits) {
#ifdef _OPENMP
  expect_every_product_gives_the_same_bits<3>();
  expect_every_product_gives_the_same_bits<6>();
#else
  GTEST_SKIP() << "built without OpenMP: only the scatter product exists";
#endif
}

namespace {

// The AVX2 and the baseline kernels' products of random systems (spheres and bubbles, serial and
// parallel sizes) with pair blocks stored at `precision`, bit for bit.
void expect_both_kernel_builds_multiply_alike(BlockPrecision precision) {
  for (int n : {37, parallel_minimum_particles + 100}) {
    const RandomSystem<6> spheres(n, 23, precision);
    const RandomSystem<3> bubbles(n, 29, precision);
    Eigen::VectorXd fast6, fast3, slow6, slow3;
    block_kernels::use_baseline(false);
    ASSERT_STREQ(block_kernels::instruction_set(), "avx2");
    spheres.matrix.multiply(spheres.x, fast6);
    bubbles.matrix.multiply(bubbles.x, fast3);
    block_kernels::use_baseline(true);
    ASSERT_STREQ(block_kernels::instruction_set(), "baseline");
    spheres.matrix.multiply(spheres.x, slow6);
    bubbles.matrix.multiply(bubbles.x, slow3);
    block_kernels::use_baseline(false);
    EXPECT_TRUE(same_bits(fast6, slow6)) << "N " << n;
    EXPECT_TRUE(same_bits(fast3, slow3)) << "N " << n;
  }
}

}  // namespace

TEST(BlockSparseMatrix, BaselineAndAvx2KernelsGiveTheSameBits) {
  if (!block_kernels::avx2_available()) GTEST_SKIP() << "this CPU has no AVX2";
  expect_both_kernel_builds_multiply_alike(BlockPrecision::double_precision);
}

TEST(BlockSparseMatrix, BaselineAndAvx2PreconditionersGiveTheSameSolve) {
  if (!block_kernels::avx2_available()) GTEST_SKIP() << "this CPU has no AVX2";
  // A positive definite system: the random system's pattern with diagonally dominant blocks.
  RandomSystem<6> s(300, 31);
  for (int i = 0; i < 300; ++i) s.matrix.diagonal(i) = 40.0 * Eigen::Matrix<double, 6, 6>::Identity();
  for (std::size_t k = 0; k < s.pairs.size(); ++k) s.matrix.set_pair_block(k, 0.5 * s.matrix.upper(k));
  // Block Jacobi, SSOR by Eisenstat's form and SSOR by its explicit sweeps.
  for (const auto& [kind, eisenstat] : {std::pair{Preconditioner::block_jacobi, true},
                                        std::pair{Preconditioner::ssor, true}, std::pair{Preconditioner::ssor, false}}) {
    Eigen::VectorXd fast, slow;
    for (bool baseline : {false, true}) {
      block_kernels::use_baseline(baseline);
      ConjugateGradient<6> cg;
      cg.set_preconditioner(kind, 1.0, eisenstat);
      cg.prepare(s.matrix);
      Eigen::VectorXd x;
      const SolveReport report = cg.solve(s.matrix, s.x, x, 1e-10, 500);
      ASSERT_TRUE(report.converged);
      (baseline ? slow : fast) = x;
    }
    block_kernels::use_baseline(false);
    EXPECT_TRUE(same_bits(fast, slow)) << (kind == Preconditioner::ssor) << eisenstat;
  }
}

template <int Dof>
void expect_block_inverses_match_eigen() {
  using Block = Eigen::Matrix<double, Dof, Dof>;
  std::mt19937_64 rng(41);
  std::normal_distribution<double> g;
  const int n = 11;  // not a multiple of the 4 lanes
  std::vector<Block> blocks(n), inverses(n), baseline_inverses(n);
  for (int i = 0; i < n; ++i) {
    Block a;
    for (int e = 0; e < Dof * Dof; ++e) a.data()[e] = g(rng);
    blocks[i] = a * a.transpose() + 0.1 * Block::Identity();
  }
  Block rank_one = Block::Zero();  // singular: Cholesky must refuse it
  rank_one(0, 0) = 2.0;
  blocks[5] = rank_one;
  blocks[9] = -Block::Identity();  // not positive definite
  std::vector<unsigned char> ok(n), baseline_ok(n);
  block_kernels::invert_blocks<Dof>(blocks[0].data(), inverses[0].data(), ok.data(), 0, n);
  for (int i = 0; i < n; ++i) {
    if (i == 5 || i == 9) {
      EXPECT_EQ(ok[i], 0) << "block " << i;
      continue;
    }
    ASSERT_EQ(ok[i], 1) << "block " << i;
    EXPECT_LE((inverses[i] * blocks[i] - Block::Identity()).norm(), 1e-9) << "block " << i;
    EXPECT_EQ(inverses[i], inverses[i].transpose()) << "block " << i;
  }
  if (!block_kernels::avx2_available()) return;
  block_kernels::use_baseline(true);
  block_kernels::invert_blocks<Dof>(blocks[0].data(), baseline_inverses[0].data(), baseline_ok.data(), 0, n);
  block_kernels::use_baseline(false);
  EXPECT_EQ(ok, baseline_ok);
  for (int i = 0; i < n; ++i) {
    if (!ok[i]) continue;
    EXPECT_EQ(std::memcmp(inverses[i].data(), baseline_inverses[i].data(), sizeof(Block)), 0) << i;
  }
}

TEST(BlockKernels, InvertsBlocksLikeEigenAndRefusesSingularOnes) {
  expect_block_inverses_match_eigen<3>();
  expect_block_inverses_match_eigen<6>();
}

// ---- single-precision pair blocks -----------------------------------------------------------------

namespace {

// The same random system with its pair blocks stored in single precision, and the double-precision
// system whose pair blocks are those floats widened back: both hold the same numbers, and the
// kernels compute in double either way, so every product and solve must give the same bits.
template <int Dof>
struct RoundedPair {
  RandomSystem<Dof> single, rounded;
  RoundedPair(int n, unsigned seed)
      : single(n, seed, BlockPrecision::single_precision), rounded(n, seed) {
    for (std::size_t k = 0; k < rounded.pairs.size(); ++k) rounded.matrix.set_pair_block(k, single.matrix.upper(k));
  }
};

template <int Dof>
void expect_single_precision_products_match_their_rounded_doubles(int n) {
  const RoundedPair<Dof> s(n, 43 + n);
  ASSERT_FALSE(s.single.pairs.empty());
  // The stored blocks are the doubles rounded to nearest float.
  for (std::size_t k = 0; k < s.single.pairs.size(); ++k)
    for (int e = 0; e < Dof * Dof; ++e) {
      const double stored = s.single.matrix.upper(k).data()[e];
      ASSERT_EQ(stored, static_cast<double>(static_cast<float>(stored)));
    }
  Eigen::VectorXd single_y, rounded_y;
  s.single.matrix.multiply(s.single.x, single_y);
  s.rounded.matrix.multiply(s.rounded.x, rounded_y);
  EXPECT_TRUE(same_bits(single_y, rounded_y)) << "N " << n << ", Dof " << Dof;
  // And the product is the double matrix's within the float rounding.
  EXPECT_LE((single_y - s.single.reference).norm(), 1e-12 * s.single.reference.norm());
  Eigen::VectorXd exact;
  const RandomSystem<Dof> original(n, 43 + n);
  original.matrix.multiply(original.x, exact);
  EXPECT_LE((single_y - exact).norm(), 1e-6 * exact.norm());
  EXPECT_GT((single_y - exact).norm(), 0.0) << "the blocks were not rounded";
}

}  // namespace

TEST(SinglePrecisionBlocks, MultiplyAsTheirRoundedDoublesSerialAndParallel) {
  for (int n : {1, 2, 50, parallel_minimum_particles + 300}) {
    if (n < 3) continue;  // no pairs to round
    expect_single_precision_products_match_their_rounded_doubles<3>(n);
    expect_single_precision_products_match_their_rounded_doubles<6>(n);
  }
#ifdef _OPENMP
  // Row gathers from the single-precision row copies (pattern set with threads) and the scatter.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  const RandomSystem<6> mirrored(parallel_minimum_particles + 500, 11, BlockPrecision::single_precision);
  Eigen::VectorXd gathered, scattered;
  mirrored.matrix.multiply(mirrored.x, gathered);
  omp_set_num_threads(1);
  mirrored.matrix.multiply(mirrored.x, scattered);
  omp_set_num_threads(threads);
  EXPECT_TRUE(same_bits(gathered, scattered));
#endif
}

TEST(SinglePrecisionBlocks, BaselineAndAvx2KernelsGiveTheSameBits) {
  if (!block_kernels::avx2_available()) GTEST_SKIP() << "this CPU has no AVX2";
  expect_both_kernel_builds_multiply_alike(BlockPrecision::single_precision);
}

// Every preconditioner's solve on single-precision blocks gives the same bits on both kernel builds.
// SSOR's (double inverses) are also those of the solve on the rounded doubles (at the tolerance less
// the margin the single-precision solve keeps); block Jacobi's store the inverses in single precision
// too, so its solve differs from that one (within the tolerance).
TEST(SinglePrecisionBlocks, SolvesMatchTheirRoundedDoublesOnBothKernelBuilds) {
  RoundedPair<6> s(300, 31);
  for (RandomSystem<6>* system : {&s.single, &s.rounded}) {
    for (int i = 0; i < 300; ++i) system->matrix.diagonal(i) = 40.0 * Eigen::Matrix<double, 6, 6>::Identity();
  }
  for (std::size_t k = 0; k < s.single.pairs.size(); ++k) {
    s.single.matrix.set_pair_block(k, 0.5 * s.single.matrix.upper(k));
    s.rounded.matrix.set_pair_block(k, s.single.matrix.upper(k));
  }
  const double tolerance = 1e-6;
  for (const auto& [kind, eisenstat] : {std::pair{Preconditioner::block_jacobi, true},
                                        std::pair{Preconditioner::ssor, true}, std::pair{Preconditioner::ssor, false}}) {
    const bool jacobi = kind == Preconditioner::block_jacobi;
    std::vector<Eigen::VectorXd> single_answers, rounded_answers;
    for (bool baseline : {false, true}) {
      if (baseline && !block_kernels::avx2_available()) continue;
      block_kernels::use_baseline(baseline);
      for (const RandomSystem<6>* system : {&s.single, &s.rounded}) {
        const bool single = system == &s.single;
        ConjugateGradient<6> cg;
        cg.set_preconditioner(kind, 1.0, eisenstat);
        cg.prepare(system->matrix);
        EXPECT_EQ(cg.single_precision_inverses(), single && jacobi);
        Eigen::VectorXd x;
        const double asked = single ? tolerance : tolerance - ConjugateGradient<6>::single_precision_margin;
        ASSERT_TRUE(cg.solve(system->matrix, system->x, x, asked, 500).converged);
        (single ? single_answers : rounded_answers).push_back(x);
      }
    }
    block_kernels::use_baseline(false);
    for (const Eigen::VectorXd& x : single_answers)
      EXPECT_TRUE(same_bits(x, single_answers.front())) << !jacobi << eisenstat;
    for (const Eigen::VectorXd& x : rounded_answers) EXPECT_TRUE(same_bits(x, rounded_answers.front()));
    EXPECT_EQ(same_bits(single_answers.front(), rounded_answers.front()), !jacobi) << !jacobi << eisenstat;
    EXPECT_LE((single_answers.front() - rounded_answers.front()).norm(), 1e-5 * rounded_answers.front().norm());
  }
}

// Inverses in single precision are the double inverses rounded to nearest, on both builds.
TEST(BlockKernels, SinglePrecisionInversesAreTheDoubleInversesRounded) {
  using Block = Eigen::Matrix<double, 6, 6>;
  std::mt19937_64 rng(43);
  std::normal_distribution<double> g;
  const int n = 9;
  std::vector<Block> blocks(n), inverses(n);
  std::vector<Eigen::Matrix<float, 6, 6>> single(n), single_baseline(n);
  for (Block& b : blocks) {
    Block a;
    for (int e = 0; e < 36; ++e) a.data()[e] = g(rng);
    b = a * a.transpose() + 0.1 * Block::Identity();
  }
  std::vector<unsigned char> ok(n), single_ok(n), baseline_ok(n);
  block_kernels::invert_blocks<6>(blocks[0].data(), inverses[0].data(), ok.data(), 0, n);
  block_kernels::invert_blocks<6>(blocks[0].data(), single[0].data(), single_ok.data(), 0, n);
  EXPECT_EQ(ok, single_ok);
  for (int i = 0; i < n; ++i) EXPECT_EQ(single[i], inverses[i].cast<float>()) << i;
  if (!block_kernels::avx2_available()) return;
  block_kernels::use_baseline(true);
  block_kernels::invert_blocks<6>(blocks[0].data(), single_baseline[0].data(), baseline_ok.data(), 0, n);
  block_kernels::use_baseline(false);
  for (int i = 0; i < n; ++i) EXPECT_EQ(single[i], single_baseline[i]) << i;
}

// One matrix re-patterned as a run's pair list grows and shrinks (its arrays are reused, grown
// without copying): every product still matches the block-by-block reference, in both precisions.
TEST(BlockSparseMatrix, RepatternedMatrixMatchesTheReferenceAsThePairsGrowAndShrink) {
  for (const BlockPrecision precision : {BlockPrecision::double_precision, BlockPrecision::single_precision}) {
    BlockSparseMatrix<6> matrix;
    matrix.set_block_precision(precision);
    for (const int partners : {1, 3, 2, 6, 1}) {
      const int n = 200;
      std::mt19937_64 rng(7 + partners);
      std::uniform_int_distribution<int> partner(0, n - 1);
      std::normal_distribution<double> g;
      std::set<std::pair<int, int>> unique;
      for (int i = 0; i < n; ++i)
        for (int m = 0; m < partners; ++m)
          if (const int j = partner(rng); j != i) unique.insert({std::min(i, j), std::max(i, j)});
      std::vector<PairIndex> pairs;
      for (const auto& [i, j] : unique) pairs.push_back({i, j});
      matrix.set_pattern(n, pairs);
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        Eigen::Matrix<double, 6, 6> block;
        for (int e = 0; e < 36; ++e) block.data()[e] = g(rng);
        matrix.set_pair_block(k, block);
      }
      Eigen::VectorXd x(6 * n), y, reference = Eigen::VectorXd::Zero(6 * n);
      for (int e = 0; e < 6 * n; ++e) x(e) = g(rng);
      for (int i = 0; i < n; ++i) {
        for (int e = 0; e < 36; ++e) matrix.diagonal(i).data()[e] = g(rng);
        reference.segment<6>(6 * i) += matrix.diagonal(i) * x.segment<6>(6 * i);
      }
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        reference.segment<6>(6 * pairs[k].i) += matrix.upper(k) * x.segment<6>(6 * pairs[k].j);
        reference.segment<6>(6 * pairs[k].j) += matrix.upper(k).transpose() * x.segment<6>(6 * pairs[k].i);
      }
      matrix.multiply(x, y);
      EXPECT_EQ(matrix.stored_blocks(), static_cast<std::size_t>(n) + pairs.size());
      EXPECT_LE((y - reference).norm(), 1e-12 * reference.norm()) << partners << " partners";
    }
  }
}

TEST(BlockSparseMatrix, ArraysGrowWithHeadroomAndKeepTheirCapacityWhenTheyShrink) {
  std::vector<int> v(10, 1);
  resize_for_overwrite(v, 80);
  EXPECT_EQ(v.size(), 80u);
  EXPECT_EQ(v.capacity(), 90u);  // 80 + 80 / 8, not 2 x 10 or a copy's doubling
  resize_for_overwrite(v, 85);
  EXPECT_EQ(v.capacity(), 90u);
  resize_for_overwrite(v, 20);
  EXPECT_EQ(v.size(), 20u);
  EXPECT_EQ(v.capacity(), 90u);
}
