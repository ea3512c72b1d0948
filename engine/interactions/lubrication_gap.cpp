// The gap floor of physics.md 4, shared by every lubrication model.
#include <algorithm>
#include <stdexcept>

#include "engine/interactions/lubrication.hpp"

namespace froth {

double floored_gap(double r, double radius, double h_min, const std::string& gap_floor) {
  const double h = r - 2.0 * radius;
  if (gap_floor == "always") return std::max(h, h_min);
  // The paper's code: the true gap, however small, until the surfaces overlap.
  if (gap_floor == "overlap") return h > 0.0 ? h : h_min;
  throw std::invalid_argument("gap_floor must be always | overlap, not '" + gap_floor + "'");
}

}  // namespace froth
