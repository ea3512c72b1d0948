#pragma once
// A campaign's curves: cases grouped by every resolved key in which they differ except the abscissa
// and the seed; replicas of a point averaged; each curve fitted (sweep/fit.hpp).
#include <string>
#include <vector>

#include "db/curve.hpp"
#include "db/store.hpp"
#include "sweep/fit.hpp"
#include "sweep/resolver.hpp"

namespace froth::sweep {

// A point with a failed replica is shown but left out of its curve's fit: its finished replicas alone
// would be a biased sample (the seeds that happened not to fail).
std::vector<db::Curve> build_curves(const std::vector<db::CaseOutcome>& outcomes, const std::string& x_path,
                                    const FitSpec& fit);

// Dotted leaf path -> value (arrays and null are leaves).
std::vector<std::pair<std::string, Json>> flatten(const Json& value);

}  // namespace froth::sweep
