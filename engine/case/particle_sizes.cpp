#include "engine/case/particle_sizes.hpp"

#include <cmath>
#include <utility>

#include "engine/case/presets.hpp"
#include "engine/case/schema_reader.hpp"

namespace froth {
namespace {

using schema::fail;
using schema::Section;

std::string item(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::array<double, 2> read_pair(const Json& value, const std::string& path, const std::string& what) {
  if (!value.is_array() || value.size() != 2) fail(path, "must be [" + what + "1, " + what + "2]", value);
  return {schema::number(value[0], item(path, 0)), schema::number(value[1], item(path, 1))};
}

std::array<double, 2> read_fractions(const Json& value, const std::string& path) {
  const std::array<double, 2> x = read_pair(value, path, "x");
  for (std::size_t k = 0; k < 2; ++k)
    if (!(x[k] >= 0 && x[k] <= 1)) fail(item(path, k), "must be in [0, 1]", value[k]);
  if (std::abs(x[0] + x[1] - 1) > 1e-9) fail(path, "must sum to 1", value);
  return x;
}

Json resolve_lognormal(const Section& s, const std::string& path) {
  if (!s.has("mean")) fail(path + ".mean", "required (the mean radius, > 0)");
  if (!s.has("sd")) fail(path + ".sd", "required (the standard deviation of the radius, >= 0; 0 = monodisperse)");
  const double mean = schema::positive(s.user("mean"), s.path("mean"));
  const double sd = schema::non_negative(s.user("sd"), s.path("sd"));
  if (!(sd <= max_lognormal_spread * mean))
    fail(s.path("sd"),
         "must be <= " + schema::format_number(max_lognormal_spread) +
             " mean (beyond it the smallest radii fall below the length defaults, multiples of the mean radius; "
             "docs/polydispersity.md)",
         s.user("sd"));
  if (sd == 0) return mean;
  return {{"distribution", "lognormal"}, {"mean", mean}, {"sd", sd}};
}

Json resolve_bidisperse(const Section& s, const std::string& path) {
  if (!s.has("radii")) fail(path + ".radii", "required ([a1, a2], each > 0)");
  std::array<double, 2> radii = read_pair(s.user("radii"), s.path("radii"), "a");
  for (std::size_t k = 0; k < 2; ++k)
    if (!(radii[k] > 0)) fail(item(s.path("radii"), k), "must be > 0", s.user("radii")[k]);
  if (s.has("number_fractions") == s.has("volume_fractions"))
    fail(path, "give exactly one of number_fractions or volume_fractions ([x1, x2], summing to 1)");
  std::array<double, 2> x{};
  if (s.has("number_fractions")) {
    x = read_fractions(s.user("number_fractions"), s.path("number_fractions"));
  } else {
    // Volume fraction v_k of species k holds v_k / a_k^3 particles per unit volume (up to 4 pi / 3).
    const std::array<double, 2> v = read_fractions(s.user("volume_fractions"), s.path("volume_fractions"));
    const double n1 = v[0] / std::pow(radii[0], 3), n2 = v[1] / std::pow(radii[1], 3);
    x = {tidy_default(n1 / (n1 + n2)), tidy_default(n2 / (n1 + n2))};
  }
  if (radii[0] > radii[1]) {  // one order: [a1, a2] and [a2, a1] are one mix
    std::swap(radii[0], radii[1]);
    std::swap(x[0], x[1]);
  }
  if (radii[1] > max_bidisperse_ratio * radii[0])
    fail(s.path("radii"),
         "the larger radius must be at most " + schema::format_number(max_bidisperse_ratio) +
             " times the smaller (docs/polydispersity.md)",
         s.user("radii"));
  if (radii[0] == radii[1] || x[0] == 0) return radii[1];
  if (x[1] == 0) return radii[0];
  return {{"distribution", "bidisperse"}, {"radii", radii}, {"number_fractions", x}};
}

}  // namespace

Json resolve_radius(const Json& value, const std::string& path) {
  if (!value.is_object()) {
    if (!value.is_number())
      fail(path, "must be a number (> 0) or a size distribution object (lognormal or bidisperse)", value);
    return schema::positive(value, path);
  }
  if (!value.contains("distribution"))
    fail(path + ".distribution", "required in a size distribution (one of lognormal, bidisperse)");
  const std::string kind = schema::choice(value.at("distribution"), path + ".distribution", {"lognormal", "bidisperse"});
  if (kind == "lognormal") return resolve_lognormal(Section(&value, path, {"distribution", "mean", "sd"}), path);
  return resolve_bidisperse(
      Section(&value, path, {"distribution", "radii", "number_fractions", "volume_fractions"}), path);
}

SizeDistribution size_distribution_from_resolved(const Json& resolved_radius) {
  SizeDistribution d;
  if (resolved_radius.is_number()) {
    d.mean = resolved_radius.get<double>();
    return d;
  }
  if (resolved_radius.at("distribution") == "lognormal") {
    d.kind = SizeDistributionKind::lognormal;
    d.mean = resolved_radius.at("mean");
    d.sd = resolved_radius.at("sd");
    return d;
  }
  d.kind = SizeDistributionKind::bidisperse;
  d.radii = resolved_radius.at("radii").get<std::array<double, 2>>();
  d.number_fractions = resolved_radius.at("number_fractions").get<std::array<double, 2>>();
  d.mean = d.number_mean_radius();
  return d;
}

double reference_radius(const Json& resolved_radius) {
  if (resolved_radius.is_number()) return resolved_radius.get<double>();
  return tidy_default(size_distribution_from_resolved(resolved_radius).number_mean_radius());
}

}  // namespace froth
