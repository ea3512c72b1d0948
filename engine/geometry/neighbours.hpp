#pragma once
// Pair search with Lees-Edwards-aware cell lists and a Verlet skin: the list holds every pair within
// `range + skin` (or, with a pair range, within its own range + skin) and is rebuilt only when
// accumulated non-affine motion or shear could have brought a pair from outside the skin into range.
#include <cstdint>
#include <functional>
#include <vector>

#include "engine/core/vec.hpp"
#include "engine/geometry/box.hpp"

namespace froth {

struct PairIndex {
  int i;
  int j;  // i < j
};

class NeighbourList {
 public:
  NeighbourList(double range, double skin) : range_(range), skin_(skin) {}

  // Rebuilds when needed; `disturbance_displacement` is each particle's motion relative to the
  // imposed flow since the last call's rebuild (the caller accumulates U' dt and resets on rebuild).
  // Returns whether it rebuilt.
  bool update(const Positions& x, const LeesEdwardsBox& box, const Positions& disturbance_displacement);
  void rebuild(const Positions& x, const LeesEdwardsBox& box);

  // Mixed radii: the range of pair (i, j), at most `range`. The list then keeps a pair only within its
  // own range + skin (as LAMMPS's `neigh_modify multi`): the cells still span `range`, but the pair
  // pass no longer visits the small pairs that only the largest pair's range reaches. Unset: `range`.
  using PairRange = std::function<double(int i, int j)>;
  void set_pair_range(PairRange pair_range) { pair_range_ = std::move(pair_range); }

  const std::vector<PairIndex>& pairs() const { return pairs_; }
  double range() const { return range_; }
  double skin() const { return skin_; }
  std::int64_t rebuild_count() const { return rebuilds_; }

 private:
  void build_all_pairs(const Positions& x, const LeesEdwardsBox& box);
  void build_cells(const Positions& x, const LeesEdwardsBox& box);
  void partners_of(int i, const std::vector<int>& cells, const std::vector<int>& start, const std::vector<int>& members,
                   const Positions& x, const LeesEdwardsBox& box, std::vector<int>& partners) const;
  // Whether a pair at squared distance d2 (already within range + skin) belongs in the list.
  bool within_pair_range(int i, int j, double d2) const {
    if (!pair_range_) return true;
    const double reach = pair_range_(i, j) + skin_;
    return d2 < reach * reach;
  }

  double range_;
  double skin_;
  double strain_at_build_ = 0;
  bool built_ = false;
  std::int64_t rebuilds_ = 0;
  std::vector<PairIndex> pairs_;
  PairRange pair_range_;
};

}  // namespace froth
