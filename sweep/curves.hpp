#pragma once
// A campaign's curves: cases grouped by every resolved key in which they differ except the abscissa
// and the seed; replicas of a point averaged; each curve fitted (sweep/fit.hpp).
#include <string>
#include <vector>

#include "db/curve.hpp"
#include "db/store.hpp"
#include "sweep/fit.hpp"
#include "sweep/resolver.hpp"
#include "sweep/steady_trend.hpp"

namespace froth::sweep {

// A point with a failed replica is shown but left out of its curve's fit: its finished replicas alone
// would be a biased sample (the seeds that happened not to fail).
// `trends` (by case_id, from steady_trends) marks the points whose replicas still drift; a drifting point
// stays in the fit (it is a finished measurement) but the table says so.
std::vector<db::Curve> build_curves(const std::vector<db::CaseOutcome>& outcomes, const std::string& x_path,
                                    const FitSpec& fit, const std::map<std::string, SteadyTrend>& trends = {});

// The cases whose resolved value at each condition's "dotted.path=value" matches (the value read as JSON,
// else as a string: model.preset=corrected, flow.shear_rate=0.05), so that curves built from them are
// labelled only by what still varies. Throws std::invalid_argument for a condition without '=' or a path
// that no case has.
std::vector<db::CaseOutcome> outcomes_where(std::vector<db::CaseOutcome> outcomes,
                                            const std::vector<std::string>& conditions);

// Dotted leaf path -> value (arrays and null are leaves).
std::vector<std::pair<std::string, Json>> flatten(const Json& value);

}  // namespace froth::sweep
