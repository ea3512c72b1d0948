#pragma once
// Pair search with Lees-Edwards-aware cell lists and a Verlet skin: the list holds every pair within
// `range + skin` and is rebuilt only when accumulated non-affine motion or shear could have brought a
// pair from outside the skin into range.
#include <cstdint>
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

  const std::vector<PairIndex>& pairs() const { return pairs_; }
  double range() const { return range_; }
  double skin() const { return skin_; }
  std::int64_t rebuild_count() const { return rebuilds_; }

 private:
  void build_all_pairs(const Positions& x, const LeesEdwardsBox& box);
  void build_cells(const Positions& x, const LeesEdwardsBox& box);

  double range_;
  double skin_;
  double strain_at_build_ = 0;
  bool built_ = false;
  std::int64_t rebuilds_ = 0;
  std::vector<PairIndex> pairs_;
};

}  // namespace froth
