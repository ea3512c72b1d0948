#pragma once
// eta_r = 1 + c1 x + c2 x^2 by least squares through (0, 1) (physics.md 7).
#include <optional>
#include <vector>

#include "db/curve.hpp"

namespace froth::sweep {

struct FitPoint {
  double x = 0;
  double eta_r = 0;
  std::optional<double> eta_r_stderr;
};

// Weighted by 1/stderr^2 when every point has a positive finite stderr, else unweighted. None when the
// points do not determine c1 and c2 (fewer than two distinct non-zero x).
std::optional<db::QuadraticFit> fit_quadratic_through_one(const std::vector<FitPoint>& points);

}  // namespace froth::sweep
