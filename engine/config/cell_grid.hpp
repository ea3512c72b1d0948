#pragma once
// A small cell grid for fixed-cutoff neighbour queries, private to the configuration builder and the
// structure measures (the engine's main neighbour list lives in engine/geometry/neighbours.*).
//
// Queries are per point ("every particle within `cutoff` of x"), so each particle gathers its own
// neighbours: loops over particles stay independent and their results do not depend on visiting
// order. Lees-Edwards images are honoured: a row of cells seen across the y boundary is searched at
// the x range shifted by the box's current offset, and every pair vector comes from
// LeesEdwardsBox::minimum_image. Each box edge must exceed 2 * cutoff so that at most one image of a
// particle lies within the cutoff.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/vec.hpp"
#include "engine/geometry/box.hpp"

namespace froth::detail {

class CellGrid {
 public:
  CellGrid(const LeesEdwardsBox& box, double cutoff) : box_(box), cutoff_(cutoff) {
    if (!box.periodic()) throw std::invalid_argument("cell grid: needs a periodic box");
    if (!(cutoff > 0)) throw std::invalid_argument("cell grid: cutoff must be positive");
    for (int d = 0; d < 3; ++d) {
      if (!(box.lengths()[d] > 2 * cutoff))
        throw std::invalid_argument("cell grid: box edge " + std::to_string(box.lengths()[d]) +
                                    " must exceed twice the neighbour cutoff " +
                                    std::to_string(cutoff));
      cells_per_side_[d] = std::max(1, static_cast<int>(std::floor(box.lengths()[d] / cutoff)));
      cell_width_[d] = box.lengths()[d] / cells_per_side_[d];
    }
    // With three or more cells per side the cells of a 3x3x3 block are distinct; otherwise one cell
    // can be reached twice and the gathered list must be deduplicated.
    needs_dedup_ = cells_per_side_[0] < 3 || cells_per_side_[1] < 3 || cells_per_side_[2] < 3;
    members_.resize(static_cast<std::size_t>(cells_per_side_[0]) * cells_per_side_[1] *
                    cells_per_side_[2]);
  }

  double cutoff() const { return cutoff_; }

  // Puts every particle in its cell (positions need not be wrapped).
  void assign(const Positions& positions) {
    for (auto& cell : members_) cell.clear();
    positions_ = positions;
    for (auto& x : positions_) wrap(x);
    cell_of_.resize(positions_.size());
    for (std::size_t i = 0; i < positions_.size(); ++i) {
      cell_of_[i] = cell_index(positions_[i]);
      members_[cell_of_[i]].push_back(static_cast<int>(i));
    }
  }

  // Moves particle i to x, keeping its cell membership current.
  void move(int i, Vec3 x) {
    wrap(x);
    positions_[i] = x;
    const int cell = cell_index(x);
    if (cell == cell_of_[i]) return;
    auto& old_cell = members_[cell_of_[i]];
    *std::find(old_cell.begin(), old_cell.end(), i) = old_cell.back();
    old_cell.pop_back();
    members_[cell].push_back(i);
    cell_of_[i] = cell;
  }

  const Vec3& position(int i) const { return positions_[i]; }

  // Calls f(j, dr, r2) for every particle j != self with r = |dr| < cutoff, dr = x_j - point (minimum
  // image). Stops early and returns false as soon as f returns false.
  template <class F>
  bool for_each_neighbour(Vec3 point, int self, F&& f) const {
    wrap(point);
    const double cut2 = cutoff_ * cutoff_;
    const auto cells = nearby_cells(point);
    for (int cell : cells) {
      if (cell < 0) continue;
      for (int j : members_[cell]) {
        if (j == self) continue;
        const Vec3 dr = box_.minimum_image(positions_[j] - point);
        const double r2 = dr.squaredNorm();
        if (r2 < cut2 && !f(j, dr, r2)) return false;
      }
    }
    return true;
  }

 private:
  static constexpr int max_nearby = 27;

  void wrap(Vec3& x) const {
    Eigen::Vector3i image = Eigen::Vector3i::Zero();
    double shift = 0;
    box_.wrap(x, image, shift);
  }

  int wrapped(int c, int d) const {
    const int n = cells_per_side_[d];
    return ((c % n) + n) % n;
  }

  int cell_index(const Vec3& x) const {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d) c[d] = wrapped(static_cast<int>(std::floor(x[d] / cell_width_[d])), d);
    return (c[2] * cells_per_side_[1] + c[1]) * cells_per_side_[0] + c[0];
  }

  // Cells that can hold a particle within the cutoff of `point` (wrapped); unused slots are -1.
  std::array<int, max_nearby> nearby_cells(const Vec3& point) const {
    std::array<int, max_nearby> cells;
    cells.fill(-1);
    int count = 0;
    const int y_low = static_cast<int>(std::floor((point.y() - cutoff_) / cell_width_[1]));
    const int z_low = static_cast<int>(std::floor((point.z() - cutoff_) / cell_width_[2]));
    for (int dy = 0; dy < 3; ++dy) {
      const int row = y_low + dy;
      if (row * cell_width_[1] >= point.y() + cutoff_) break;
      // A row reached across +y holds images displaced by +offset in x: look there at x - offset.
      const int crossings = static_cast<int>(std::floor(static_cast<double>(row) / cells_per_side_[1]));
      const double x_centre = point.x() - crossings * box_.lees_edwards_offset();
      const int x_low = static_cast<int>(std::floor((x_centre - cutoff_) / cell_width_[0]));
      for (int dx = 0; dx < 3; ++dx) {
        const int column = x_low + dx;
        if (column * cell_width_[0] >= x_centre + cutoff_) break;
        for (int dz = 0; dz < 3; ++dz) {
          const int layer = z_low + dz;
          if (layer * cell_width_[2] >= point.z() + cutoff_) break;
          cells[count++] = (wrapped(layer, 2) * cells_per_side_[1] + wrapped(row, 1)) *
                               cells_per_side_[0] +
                           wrapped(column, 0);
        }
      }
    }
    if (needs_dedup_) {
      std::sort(cells.begin(), cells.begin() + count);
      const auto end = std::unique(cells.begin(), cells.begin() + count);
      std::fill(end, cells.end(), -1);
    }
    return cells;
  }

  LeesEdwardsBox box_;
  double cutoff_;
  std::array<int, 3> cells_per_side_{};
  Vec3 cell_width_ = Vec3::Zero();
  bool needs_dedup_ = false;
  Positions positions_;
  std::vector<int> cell_of_;
  std::vector<std::vector<int>> members_;
};

}  // namespace froth::detail
