#pragma once
// Symmetric block-sparse matrix with Dof x Dof blocks laid out by block row (BSR), built from a
// pair list: the FLD resistance matrix R_iso + R_lub. Row-parallel products are deterministic.
#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <vector>

#include "engine/core/parallel.hpp"

namespace froth {

template <int Dof>
class BlockSparseMatrix {
 public:
  using Block = Eigen::Matrix<double, Dof, Dof>;
  using Vector = Eigen::VectorXd;

  // Sets the pattern: one diagonal block per particle and blocks (i, j), (j, i) for every pair.
  // `pairs` must be sorted by (i, j) with i < j. Diagonal blocks start at zero; the off-diagonal ones
  // are left unset (zeroing them showed in profiles), so every pair's upper() and lower() must be written.
  template <class PairRange>
  void set_pattern(int block_rows, const PairRange& pairs) {
    rows_ = block_rows;
    diagonal_.assign(rows_, Block::Zero());
    std::vector<int> count(rows_ + 1, 0);
    for (const auto& p : pairs) {
      ++count[p.i + 1];
      ++count[p.j + 1];
    }
    for (int r = 0; r < rows_; ++r) count[r + 1] += count[r];
    row_start_ = count;
    column_.assign(row_start_[rows_], 0);
    off_diagonal_.resize(row_start_[rows_]);
    pair_slot_.assign(pairs.size(), {0, 0});
    std::vector<int> fill(row_start_.begin(), row_start_.end() - 1);
    std::size_t k = 0;
    // Row i gets j's in increasing order because pairs are sorted; row j gets i's likewise.
    for (const auto& p : pairs) {
      pair_slot_[k].first = fill[p.i];
      column_[fill[p.i]++] = p.j;
      ++k;
    }
    k = 0;
    for (const auto& p : pairs) {
      pair_slot_[k].second = fill[p.j];
      column_[fill[p.j]++] = p.i;
      ++k;
    }
  }

  int block_rows() const { return rows_; }
  Block& diagonal(int i) { return diagonal_[i]; }
  const Block& diagonal(int i) const { return diagonal_[i]; }
  // The (i, j) and (j, i) blocks of pair k (as ordered in set_pattern).
  Block& upper(std::size_t k) { return off_diagonal_[pair_slot_[k].first]; }
  Block& lower(std::size_t k) { return off_diagonal_[pair_slot_[k].second]; }

  void zero() {
    for (auto& b : diagonal_) b.setZero();
    for (auto& b : off_diagonal_) b.setZero();
  }

  // y = A x
  void multiply(const Vector& x, Vector& y) const {
    y.resize(x.size());
#pragma omp parallel for schedule(static) if (rows_ >= parallel_minimum_particles)
    for (int i = 0; i < rows_; ++i) {
      Eigen::Matrix<double, Dof, 1> sum = diagonal_[i] * x.template segment<Dof>(Dof * i);
      for (int k = row_start_[i]; k < row_start_[i + 1]; ++k)
        sum.noalias() += off_diagonal_[k] * x.template segment<Dof>(Dof * column_[k]);
      y.template segment<Dof>(Dof * i) = sum;
    }
  }

  std::size_t stored_blocks() const { return diagonal_.size() + off_diagonal_.size(); }

 private:
  int rows_ = 0;
  std::vector<Block> diagonal_;
  std::vector<int> row_start_;
  std::vector<int> column_;
  std::vector<Block> off_diagonal_;
  std::vector<std::pair<int, int>> pair_slot_;
};

}  // namespace froth
