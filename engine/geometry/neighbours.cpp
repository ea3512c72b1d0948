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

namespace {

// Particles sorted into cells of at least the list's reach (a counting sort: members in index order
// within a cell, so the build is deterministic).
struct CellLists {
  std::array<int, 3> cells{};
  Vec3 cell_size;
  std::vector<int> start, members;  // cell c holds members[start[c] .. start[c + 1])

  int flat(int cx, int cy, int cz) const { return (cz * cells[1] + cy) * cells[0] + cx; }
  std::size_t count() const { return start.size() - 1; }
};

CellLists sort_into_cells(const Positions& x, const Vec3& L, double reach) {
  CellLists g;
  for (int d = 0; d < 3; ++d) g.cells[d] = std::max(1, static_cast<int>(std::floor(L[d] / reach)));
  g.cell_size = Vec3(L.x() / g.cells[0], L.y() / g.cells[1], L.z() / g.cells[2]);
  const auto cell_of = [&](const Vec3& p, int d) {
    const int c = static_cast<int>(std::floor(p[d] / g.cell_size[d]));
    return ((c % g.cells[d]) + g.cells[d]) % g.cells[d];
  };
  const int n = static_cast<int>(x.size());
  g.start.assign(g.cells[0] * g.cells[1] * g.cells[2] + 1, 0);
  g.members.resize(n);
  std::vector<int> cell_index(n);
  for (int i = 0; i < n; ++i) {
    cell_index[i] = g.flat(cell_of(x[i], 0), cell_of(x[i], 1), cell_of(x[i], 2));
    ++g.start[cell_index[i] + 1];
  }
  for (std::size_t c = 1; c < g.start.size(); ++c) g.start[c] += g.start[c - 1];
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (int i = 0; i < n; ++i) g.members[fill[cell_index[i]]++] = i;
  return g;
}

// The cells whose members can lie within reach of cell (cx, cy, cz), each once, in increasing order.
// Across the y boundary the image row is shifted in x by the Lees-Edwards offset (in cells).
void neighbour_cells_of(const CellLists& g, int cx, int cy, int cz, double offset_cells, std::vector<int>& out) {
  out.clear();
  for (int dy = -1; dy <= 1; ++dy) {
    const int ny = cy + dy;
    int shift_lo = 0, shift_hi = 0;
    if (ny >= g.cells[1]) {
      shift_lo = static_cast<int>(std::floor(-offset_cells));
      shift_hi = shift_lo + 1;
    } else if (ny < 0) {
      shift_lo = static_cast<int>(std::floor(offset_cells));
      shift_hi = shift_lo + 1;
    }
    const int wy = (ny + g.cells[1]) % g.cells[1];
    for (int dz = -1; dz <= 1; ++dz) {
      const int wz = (cz + dz + g.cells[2]) % g.cells[2];
      for (int dx = -1 + shift_lo; dx <= 1 + shift_hi; ++dx)
        out.push_back(g.flat(((cx + dx) % g.cells[0] + g.cells[0]) % g.cells[0], wy, wz));
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

}  // namespace

// Particle i's partners j > i within reach among the members of `cells`, in increasing j.
void NeighbourList::partners_of(int i, const std::vector<int>& cells, const std::vector<int>& start,
                                const std::vector<int>& members, const Positions& x, const LeesEdwardsBox& box,
                                std::vector<int>& partners) const {
  const double reach2 = std::pow(range_ + skin_, 2);
  partners.clear();
  for (const int c : cells)
    for (int b = start[c]; b < start[c + 1]; ++b) partners.push_back(members[b]);
  // Every candidate is measured and kept without a branch on the outcome (about one in six is kept,
  // at random: the test mispredicted), then the kept ones sorted.
  std::size_t kept = 0;
  for (const int j : partners) {
    const double d2 = box.minimum_image(x[j] - x[i]).squaredNorm();
    partners[kept] = j;  // kept <= the position read: only read entries are overwritten
    kept += (j > i) & (d2 < reach2) ? 1 : 0;
  }
  partners.resize(kept);
  if (pair_range_)
    std::erase_if(partners, [&](int j) {
      return !within_pair_range(i, j, box.minimum_image(x[j] - x[i]).squaredNorm());
    });
  std::sort(partners.begin(), partners.end());
}

void NeighbourList::build_cells(const Positions& x, const LeesEdwardsBox& box) {
  const CellLists g = sort_into_cells(x, box.lengths(), range_ + skin_);
  const double offset_cells = box.lees_edwards_offset() / g.cell_size.x();
  const int n = static_cast<int>(x.size());
  // Rows of cells (by cy) are searched in parallel; each particle's pairs are one run of its row.
  std::vector<std::vector<PairIndex>> found(g.cells[1]);
  std::vector<int> row_of(n), row_start(n), partner_count(n);
#pragma omp parallel for schedule(dynamic)
  for (int cy = 0; cy < g.cells[1]; ++cy) {
    std::vector<int> cells, partners;
    for (int cz = 0; cz < g.cells[2]; ++cz)
      for (int cx = 0; cx < g.cells[0]; ++cx) {
        neighbour_cells_of(g, cx, cy, cz, offset_cells, cells);
        const int here = g.flat(cx, cy, cz);
        for (int a = g.start[here]; a < g.start[here + 1]; ++a) {
          const int i = g.members[a];
          partners_of(i, cells, g.start, g.members, x, box, partners);
          row_of[i] = cy;
          row_start[i] = static_cast<int>(found[cy].size());
          partner_count[i] = static_cast<int>(partners.size());
          for (const int j : partners) found[cy].push_back({i, j});
        }
      }
  }
  // Placed in i order, the runs give the list sorted by (i, j) without sorting it whole.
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
