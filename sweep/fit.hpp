#pragma once
// eta_r = 1 + c1 x + c2 x^2 by least squares through (0, 1) (physics.md 7).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "db/curve.hpp"

namespace froth::sweep {

struct FitPoint {
  double x = 0;
  double eta_r = 0;
  std::optional<double> eta_r_stderr;
};

// How a fit weighs its points. `none` is ordinary least squares, as the paper fits Figure 10; `stderr`
// weighs by 1/stderr^2, which lets the small error bars at low x decide a diverging curve.
enum class FitWeighting { none, by_stderr };

// What a curve is fitted with: the quadratic through (0, 1) of physics.md 7, or nothing (an abscissa
// such as the elastic modulus E, swept over decades, has no quadratic law to fit).
enum class FitForm { quadratic, none };

struct FitSpec {
  FitForm form = FitForm::quadratic;
  FitWeighting weighting = FitWeighting::none;
};

// "none" | "stderr"; nullopt for anything else.
std::optional<FitWeighting> parse_fit_weighting(std::string_view name);
std::string fit_weighting_name(FitWeighting weighting);

// With `by_stderr`, weighted only when every point has a positive finite stderr (else unweighted, and
// the fit says so). None when the points do not determine c1 and c2 (fewer than two distinct non-zero x).
std::optional<db::QuadraticFit> fit_quadratic_through_one(const std::vector<FitPoint>& points,
                                                           FitWeighting weighting);

}  // namespace froth::sweep
