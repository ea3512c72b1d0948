#include "sweep/fit.hpp"

#include <cmath>

namespace froth::sweep {

std::optional<FitWeighting> parse_fit_weighting(std::string_view name) {
  if (name == "none") return FitWeighting::none;
  if (name == "stderr") return FitWeighting::by_stderr;
  return std::nullopt;
}

std::string fit_weighting_name(FitWeighting weighting) {
  return weighting == FitWeighting::by_stderr ? "stderr" : "none";
}

std::optional<db::QuadraticFit> fit_quadratic_through_one(const std::vector<FitPoint>& points,
                                                           FitWeighting weighting) {
  bool weighted = weighting == FitWeighting::by_stderr && !points.empty();
  for (const FitPoint& point : points)
    weighted = weighted && point.eta_r_stderr && std::isfinite(*point.eta_r_stderr) && *point.eta_r_stderr > 0;
  // Normal equations of min sum w (u - c1 x - c2 x^2)^2 with u = eta_r - 1.
  double s11 = 0, s12 = 0, s22 = 0, b1 = 0, b2 = 0;
  for (const FitPoint& point : points) {
    const double w = weighted ? 1.0 / (*point.eta_r_stderr * *point.eta_r_stderr) : 1.0;
    const double x = point.x, x2 = x * x, u = point.eta_r - 1.0;
    s11 += w * x2;
    s12 += w * x2 * x;
    s22 += w * x2 * x2;
    b1 += w * x * u;
    b2 += w * x2 * u;
  }
  const double det = s11 * s22 - s12 * s12;
  // Singular (all x equal or zero): relative to the scale of the terms, not an absolute epsilon.
  if (!(std::abs(det) > 1e-12 * s11 * s22)) return std::nullopt;
  db::QuadraticFit fit;
  fit.c1 = (b1 * s22 - b2 * s12) / det;
  fit.c2 = (s11 * b2 - s12 * b1) / det;
  fit.weighted = weighted;
  fit.points = static_cast<int>(points.size());
  double squares = 0;
  for (const FitPoint& point : points) {
    const double residual = point.eta_r - (1.0 + fit.c1 * point.x + fit.c2 * point.x * point.x);
    squares += residual * residual;
  }
  fit.rms_residual = std::sqrt(squares / static_cast<double>(points.size()));
  return fit;
}

}  // namespace froth::sweep
