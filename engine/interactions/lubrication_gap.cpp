// The gap floor of physics.md 4, shared by every lubrication model.
#include <algorithm>
#include <stdexcept>

#include "engine/interactions/lubrication.hpp"

namespace froth {
namespace {

double floor_gap(double h, double h_min, const std::string& gap_floor) {
  if (gap_floor == "always") return std::max(h, h_min);
  // The paper's code: the true gap, however small, until the surfaces overlap.
  if (gap_floor == "overlap") return h > 0.0 ? h : h_min;
  throw std::invalid_argument("gap_floor must be always | overlap, not '" + gap_floor + "'");
}

}  // namespace

double floored_gap(double r, double radius, double h_min, const std::string& gap_floor) {
  return floor_gap(r - 2.0 * radius, h_min, gap_floor);
}

// a_1 + a_2 is 2a exactly at equal radii, so this gives the one-radius form's bits.
double floored_gap(double r, double radius_1, double radius_2, double h_min, const std::string& gap_floor) {
  return floor_gap(r - (radius_1 + radius_2), h_min, gap_floor);
}

}  // namespace froth
