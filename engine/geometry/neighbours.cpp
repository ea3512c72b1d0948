#include "engine/geometry/neighbours.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace froth {

bool NeighbourList::update(const Positions& x, const LeesEdwardsBox& box,
                           const Positions& disturbance_displacement) {
  if (!built_) {
    rebuild(x, box);
    return true;
  }
  double max_displacement = 0;
  for (const Vec3& d : disturbance_displacement) max_displacement = std::max(max_displacement, d.norm());
  // Each member moves non-affinely by at most max_displacement; the affine shear changes a pair
  // vector by at most d_strain * |r_y| with |r_y| < range + skin.
  const double d_strain = std::abs(box.strain() - strain_at_build_);
  const double worst = 2 * max_displacement * (1 + d_strain) + d_strain * (range_ + skin_);
  if (worst < skin_) return false;
  rebuild(x, box);
  return true;
}

void NeighbourList::rebuild(const Positions& x, const LeesEdwardsBox& box) {
  pairs_.clear();
  const double reach = range_ + skin_;
  if (box.periodic()) {
    const Vec3& L = box.lengths();
    if (L.minCoeff() < 2 * reach) {
      // At a fixed phi the edge grows as N^(1/3): this factor on the particle count is the least that fits.
      const double count_factor = std::pow(2 * reach / L.minCoeff(), 3);
      char factor[32];
      std::snprintf(factor, sizeof factor, "%.2f", count_factor);
      throw std::invalid_argument("box edge " + std::to_string(L.minCoeff()) +
                                  " is shorter than twice the interaction reach " + std::to_string(reach) +
                                  ": a pair would meet more than one image; at this phi use at least " + factor +
                                  " times as many particles (more where a larger sample draws larger radii)");
    }
  }
  const bool cells_pay = box.periodic() && (box.lengths() / reach).minCoeff() >= 4;
  if (cells_pay)
    build_cells(x, box);  // sorted by (i, j) as it goes
  else
    build_all_pairs(x, box);  // in (i, j) order by construction
  strain_at_build_ = box.strain();
  built_ = true;
  ++rebuilds_;
}

void NeighbourList::build_all_pairs(const Positions& x, const LeesEdwardsBox& box) {
  const double reach2 = std::pow(range_ + skin_, 2);
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (const double d2 = box.minimum_image(x[j] - x[i]).squaredNorm(); d2 < reach2 && within_pair_range(i, j, d2))
        pairs_.push_back({i, j});
}

void NeighbourList::build_cells(const Positions& x, const LeesEdwardsBox& box) {
  const double reach = range_ + skin_;
  const Vec3& L = box.lengths();
  std::array<int, 3> cells{};
  for (int d = 0; d < 3; ++d) cells[d] = std::max(1, static_cast<int>(std::floor(L[d] / reach)));
  const Vec3 cell_size(L.x() / cells[0], L.y() / cells[1], L.z() / cells[2]);
  const int n = static_cast<int>(x.size());
  auto cell_of = [&](const Vec3& p, int d) {
    int c = static_cast<int>(std::floor(p[d] / cell_size[d]));
    return ((c % cells[d]) + cells[d]) % cells[d];
  };
  auto flat = [&](int cx, int cy, int cz) { return (cz * cells[1] + cy) * cells[0] + cx; };
  // Counting sort of particles into cells: deterministic order within a cell.
  std::vector<int> start(cells[0] * cells[1] * cells[2] + 1, 0), members(n);
  std::vector<int> cell_index(n);
  for (int i = 0; i < n; ++i) {
    cell_index[i] = flat(cell_of(x[i], 0), cell_of(x[i], 1), cell_of(x[i], 2));
    ++start[cell_index[i] + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int i = 0; i < n; ++i) members[fill[cell_index[i]]++] = i;

  const double reach2 = reach * reach;
  const double offset_cells = box.lees_edwards_offset() / cell_size.x();
  std::vector<std::vector<PairIndex>> found(cells[1]);
  std::vector<int> row_of(n), row_start(n), partner_count(n);
#pragma omp parallel for schedule(dynamic)
  for (int cy = 0; cy < cells[1]; ++cy) {
    std::vector<int> neighbour_cells, partners;
    for (int cz = 0; cz < cells[2]; ++cz)
      for (int cx = 0; cx < cells[0]; ++cx) {
        neighbour_cells.clear();
        for (int dy = -1; dy <= 1; ++dy) {
          const int ny = cy + dy;
          // Across the y boundary the image row is shifted in x by the Lees-Edwards offset.
          int shift_lo = 0, shift_hi = 0;
          if (ny >= cells[1]) {
            shift_lo = static_cast<int>(std::floor(-offset_cells));
            shift_hi = shift_lo + 1;
          } else if (ny < 0) {
            shift_lo = static_cast<int>(std::floor(offset_cells));
            shift_hi = shift_lo + 1;
          }
          const int wy = (ny + cells[1]) % cells[1];
          for (int dz = -1; dz <= 1; ++dz) {
            const int wz = (cz + dz + cells[2]) % cells[2];
            for (int dx = -1 + shift_lo; dx <= 1 + shift_hi; ++dx) {
              const int wx = ((cx + dx) % cells[0] + cells[0]) % cells[0];
              neighbour_cells.push_back(flat(wx, wy, wz));
            }
          }
        }
        std::sort(neighbour_cells.begin(), neighbour_cells.end());
        neighbour_cells.erase(std::unique(neighbour_cells.begin(), neighbour_cells.end()), neighbour_cells.end());
        const int here = flat(cx, cy, cz);
        for (int a = start[here]; a < start[here + 1]; ++a) {
          const int i = members[a];
          partners.clear();
          for (int c : neighbour_cells)
            for (int b = start[c]; b < start[c + 1]; ++b) partners.push_back(members[b]);
          // Every candidate is measured and kept without a branch on the outcome (about one in six is
          // kept, at random: the test mispredicted), then the kept ones sorted: i's row in j order.
          std::size_t kept = 0;
          for (const int j : partners) {
            const double d2 = box.minimum_image(x[j] - x[i]).squaredNorm();
            partners[kept] = j;
            kept += (j > i) & (d2 < reach2) ? 1 : 0;
          }
          partners.resize(kept);
          if (pair_range_)
            std::erase_if(partners, [&](int j) { return !within_pair_range(i, j, box.minimum_image(x[j] - x[i]).squaredNorm()); });
          std::sort(partners.begin(), partners.end());
          row_of[i] = cy;
          row_start[i] = static_cast<int>(found[cy].size());
          partner_count[i] = static_cast<int>(partners.size());
          for (const int j : partners) found[cy].push_back({i, j});
        }
      }
  }
  // Each particle's pairs are one run of its row: placed in i order, the list is sorted by (i, j)
  // without sorting it whole.
  std::size_t total = 0;
  for (int i = 0; i < n; ++i) total += partner_count[i];
  pairs_.resize(total);
  std::size_t next = 0;
  for (int i = 0; i < n; ++i) {
    const auto run = found[row_of[i]].begin() + row_start[i];
    std::copy(run, run + partner_count[i], pairs_.begin() + next);
    next += partner_count[i];
  }
}

}  // namespace froth
