#pragma once
// `particles.radius` as a number or a size distribution (issue 17, docs/case-reference.md), shared by
// resolve_case and `froth config --radius`.
#include <string>

#include "engine/case/case.hpp"
#include "engine/config/size_distribution.hpp"

namespace froth {

// The resolved form of a `particles.radius` value: a positive number (monodisperse), or a
// normalised distribution object
//   {"distribution": "lognormal", "mean": m, "sd": s}  (0 < s <= 0.5 m),
//   {"distribution": "bidisperse", "radii": [a1, a2], "number_fractions": [x1, x2]}
// (radii ascending, volume_fractions converted to number fractions). A distribution without spread
// (sd 0; equal radii or a fraction 0) resolves to the plain number, so it is one case with the
// monodisperse one. Throws CaseError naming `path` (or a key below it) and the accepted range.
Json resolve_radius(const Json& value, const std::string& path);

// The typed form of a resolved radius value.
SizeDistribution size_distribution_from_resolved(const Json& resolved_radius);

// The reference radius a of a resolved radius value: the number, or the distribution's number mean
// (rounded as computed defaults are, tidy_default).
double reference_radius(const Json& resolved_radius);

}  // namespace froth
