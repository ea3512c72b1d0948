#pragma once
// Symmetric block-sparse matrix with Dof x Dof blocks, built from a pair list: the FLD resistance
// matrix R_iso + R_lub. Each pair's block is stored once (as (i, j), i < j) and read transposed for
// row j: half the bytes of storing both, which the product streams on every CG iteration. Products
// are deterministic and do not depend on the thread count (block_kernels.hpp). The pair blocks may be
// stored in single precision (solver.block_precision float): half their bytes, computed in double.
#include <Eigen/Core>
#include <initializer_list>
#include <vector>

#include "engine/core/parallel.hpp"
#include "engine/dynamics/block_kernels.hpp"

namespace froth {

// v.resize(n) for arrays that are rewritten in full after it. Growing past the capacity frees the old
// array before allocating the new one, with 1/8 headroom: std::vector's resize would copy the old
// contents across (both arrays resident at once: a run's peak memory) and double the capacity. The
// pair count creeps up as a shear run starts, so a few such growths happen early; pages of the
// headroom are not touched until used.
template <class T>
void resize_for_overwrite(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) {
    std::vector<T>().swap(v);
    v.reserve(n + n / 8);
  }
  v.resize(n);
}

// How the off-diagonal (pair) blocks are stored; the diagonal blocks are always double.
enum class BlockPrecision { double_precision, single_precision };

template <int Dof>
class BlockSparseMatrix {
 public:
  using Block = Eigen::Matrix<double, Dof, Dof>;
  using SingleBlock = Eigen::Matrix<float, Dof, Dof>;
  using Vector = Eigen::VectorXd;

  // Takes effect at the next set_pattern. Single precision rounds each pair block's entries to the
  // nearest float (relative error <= 2^-24): the matrix is then A + E, and a solve's residual measured
  // against the double A has a floor of about 3e-8 (bench/README.md "Single-precision pair blocks").
  void set_block_precision(BlockPrecision precision) { precision_ = precision; }
  BlockPrecision block_precision() const { return precision_; }
  bool single_precision() const { return precision_ == BlockPrecision::single_precision; }

  // Sets the pattern: one diagonal block per particle and one block (i, j) per pair. `pairs` must be
  // sorted by (i, j) with i < j. Diagonal blocks start at zero; the pair blocks are left unset
  // (zeroing them showed in profiles), so every pair's must be written with set_pair_block. When the
  // products will run on several threads, each block is also copied into its lower row's order.
  template <class PairRange>
  void set_pattern(int block_rows, const PairRange& pairs) {
    rows_ = block_rows;
    diagonal_.assign(rows_, Block::Zero());
    if (single_precision()) {
      std::vector<Block>().swap(upper_);
      resize_for_overwrite(upper_single_, pairs.size());
    } else {
      std::vector<SingleBlock>().swap(upper_single_);
      resize_for_overwrite(upper_, pairs.size());
    }
    upper_start_.assign(rows_ + 1, 0);
    lower_start_.assign(rows_ + 1, 0);
    for (const auto& p : pairs) {
      ++upper_start_[p.i + 1];
      ++lower_start_[p.j + 1];
    }
    for (int r = 0; r < rows_; ++r) {
      upper_start_[r + 1] += upper_start_[r];
      lower_start_[r + 1] += lower_start_[r];
    }
    for (std::vector<int>* index : {&upper_column_, &lower_block_, &lower_column_, &lower_slot_})
      resize_for_overwrite(*index, pairs.size());
    fill_.assign(lower_start_.begin(), lower_start_.end() - 1);
    int k = 0;
    // Sorted pairs give each row's lower blocks in increasing i.
    for (const auto& p : pairs) {
      upper_column_[k] = p.j;
      const int slot = fill_[p.j]++;
      lower_block_[slot] = k;
      lower_column_[slot] = p.i;
      lower_slot_[k] = slot;
      ++k;
    }
    mirrored_ = runs_parallel(rows_);
    std::vector<Block>().swap(lower_);
    std::vector<SingleBlock>().swap(lower_single_);
    if (mirrored_ && single_precision()) resize_for_overwrite(lower_single_, pairs.size());
    if (mirrored_ && !single_precision()) resize_for_overwrite(lower_, pairs.size());
  }

  // Pair k's (i, j) block (as ordered in set_pattern); (j, i) is its transpose.
  void set_pair_block(std::size_t k, const Block& block) {
    if (single_precision()) {
      upper_single_[k] = block.template cast<float>();  // round to nearest
      if (mirrored_) lower_single_[lower_slot_[k]] = upper_single_[k];
      return;
    }
    upper_[k] = block;
    if (mirrored_) lower_[lower_slot_[k]] = block;
  }

  // Calls visit(k, first) for the pairs k of row i in the order a pass over the sorted pairs reaches
  // them: the pairs (c, i) (first = false), then the pairs (i, j) (first = true). A sum gathered per
  // row this way has the bits of the serial pass, and rows can be summed in parallel.
  template <class Visit>
  void for_each_pair_of_row(int i, Visit&& visit) const {
    for (int slot = lower_start_[i]; slot < lower_start_[i + 1]; ++slot) visit(lower_block_[slot], false);
    for (int k = upper_start_[i]; k < upper_start_[i + 1]; ++k) visit(k, true);
  }

  int block_rows() const { return rows_; }
  Block& diagonal(int i) { return diagonal_[i]; }
  const Block& diagonal(int i) const { return diagonal_[i]; }
  // Pair k's block as stored (a single-precision one widened back to double, exactly).
  Block upper(std::size_t k) const {
    return single_precision() ? Block(upper_single_[k].template cast<double>()) : upper_[k];
  }

  // y = A x
  void multiply(const Vector& x, Vector& y) const {
    y.resize(x.size());
    const block_kernels::SymmetricRows rows = layout();
    if (!runs_parallel(rows_)) {
      block_kernels::symmetric_product_scatter<Dof>(rows, x.data(), y.data());
      return;
    }
    // Each chunk of rows gathers its own sums, so threads never write the same entry.
    for_each_chunk(rows_, 256, [&](int, int begin, int end) {
      block_kernels::symmetric_product_rows<Dof>(rows, x.data(), y.data(), begin, end);
    });
  }

  std::size_t stored_blocks() const { return diagonal_.size() + upper_.size() + upper_single_.size(); }

  // The raw layout the kernels read (valid until the next set_pattern).
  block_kernels::SymmetricRows layout() const {
    return {rows_,
            diagonal_.empty() ? nullptr : diagonal_.front().data(),
            upper_.empty() ? nullptr : upper_.front().data(),
            upper_start_.data(),
            upper_column_.data(),
            lower_start_.data(),
            lower_block_.data(),
            lower_column_.data(),
            mirrored_ && !lower_.empty() ? lower_.front().data() : nullptr,
            upper_single_.empty() ? nullptr : upper_single_.front().data(),
            mirrored_ && !lower_single_.empty() ? lower_single_.front().data() : nullptr};
  }

 private:
  int rows_ = 0;
  std::vector<Block> diagonal_;
  std::vector<Block> upper_;
  std::vector<int> upper_start_, upper_column_;
  std::vector<int> lower_start_, lower_block_, lower_column_, lower_slot_;
  bool mirrored_ = false;     // lower_ holds copies of the upper blocks
  std::vector<Block> lower_;  // in row order of the (j, i) blocks, read transposed
  BlockPrecision precision_ = BlockPrecision::double_precision;
  std::vector<SingleBlock> upper_single_, lower_single_;  // single precision: instead of upper_, lower_
  std::vector<int> fill_;  // set_pattern's scratch, kept to avoid an allocation per step
};

}  // namespace froth
