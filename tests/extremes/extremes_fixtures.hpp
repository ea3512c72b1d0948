#pragma once
// Small versions of campaigns/extremes.json run in-process through the shear scene, and the two
// verdicts: a finite, physically bounded eta_r, or `status: failed` with a reason that names where it
// failed (particles, step or strain). Each test states which one the physics gives, and checks the
// outcome against a value or a comparison derived from the model (issue 15). Radius and viscosity differ from 1/2 and 1 so a
// unit slip changes the verdicts.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include "engine/case/case.hpp"
#include "engine/core/vec.hpp"
#include "engine/scenes/scene.hpp"

namespace froth::extremes {

inline constexpr double radius = 0.6;     // a
inline constexpr double diameter = 2 * radius;
inline constexpr double viscosity = 2.0;  // mu

// Each reason the engine gives for a physics failure, as a full-string pattern. Every one names the
// step or strain where it happened, and the overlap and coincidence reasons the particle pair.
inline const char* const number = R"([-+0-9.eE]+)";
inline std::regex reason_pattern(const std::string& body) { return std::regex("^" + body + "$"); }
inline const std::regex overlap_reason = reason_pattern(std::string("centre distance ") + number +
                                                        R"( d between particles \d+ and \d+ at strain )" + number +
                                                        R"( \(limit run\.max_overlap_distance = )" + number + R"( d\))");
inline const std::regex coincide_reason = reason_pattern(
    std::string(R"(particles \d+ and \d+ coincide \(centre distance below 1e-9 a\) at step \d+, strain )") + number);
inline const std::regex solver_reason = reason_pattern(std::string(R"(solver did not converge in \d+ iterations at step \d+, strain )") +
                                                       number + ", residual " + number);
inline const std::regex nonfinite_system_reason =
    reason_pattern(std::string(R"(non-finite values in the hydrodynamic system at step \d+, strain )") + number);
inline const std::regex nonfinite_forces_reason =
    reason_pattern(std::string(R"(non-finite force on particle \d+ at step \d+, strain )") + number);
// The explicit integrator's certain instability: names the step, strain, the limit and the pair.
inline const std::regex unstable_step_reason = reason_pattern(
    std::string(R"(inertial step unstable at step \d+, strain )") + number + ": run\\.dt " + number +
    " exceeds the limit 2 m / k = " + number + R"( of the squeeze mode of particles \d+ and \d+ \(gap )" + number +
    R"( a\); reduce run\.dt or raise model\.h_min)");
inline const std::regex nonfinite_stress_reason = reason_pattern(std::string("non-finite stress at strain ") + number);

inline bool is_precise_reason(const std::string& reason) {
  for (const std::regex* pattern : {&overlap_reason, &coincide_reason, &solver_reason, &nonfinite_system_reason,
                                    &nonfinite_forces_reason, &nonfinite_stress_reason, &unstable_step_reason})
    if (std::regex_match(reason, *pattern)) return true;
  return false;
}

// A case of N particles at phi built by the engine (a = 0.6, mu = 2), strain 0.2, blocks of 0.04 so
// the short run still has a standard error. `changes` is merged on top (objects merge, as a sweep does).
inline Json small_case(const std::string& kind, double phi, int count, const Json& changes = Json::object()) {
  Json user = {{"scene", "shear"},
               {"seed", 3},
               {"particles", {{"kind", kind}, {"radius", radius}, {"phi", phi}, {"count", count}}},
               {"flow", {{"viscosity", viscosity}}},
               {"run", {{"strain", 0.2}, {"block_strain", 0.04}, {"sample_every", 5}}}};
  user.merge_patch(changes);
  return user;
}

inline Json run_case(const Json& user_case) {
  const Case c = load_case(user_case);
  RunContext context;
  return run_shear_scene(c, context);
}

// Far-field stresslet of N particles in V: the part of eta_r no configuration can lower (physics.md 5).
inline double stresslet_floor(const std::string& kind, double phi) {
  const double per_phi = kind == "bubble" ? 1.0 : 2.5;
  return per_phi * phi * (1 + 3.64 * phi - 6.95 * phi * phi);
}

// The sensible range of a sheared suspension's eta_r: above the solvent plus the far-field stresslet
// (lubrication dissipates, so its time average only adds; the short runs here also carry direct-force
// transients, hence a 10 % margin on the stresslet), and below 100: the Krieger-Dougherty estimate at
// phi = 0.55 with random close packing 0.64 is (1 - phi/0.64)^(-1.6) = 23, so 100 is a blow-up, not
// a dense suspension.
struct Range {
  double low, high;
};
inline Range suspension_range(const std::string& kind, double phi) {
  return {1 + 0.9 * stresslet_floor(kind, phi), 100.0};
}

// Verdict 1: status ok, eta_r finite inside the range, every part finite and the parts add up to it.
inline ::testing::AssertionResult ran_to_sensible_viscosity(const Json& result, Range range) {
  if (result.value("status", "") != "ok")
    return ::testing::AssertionFailure() << "status " << result.value("status", "?") << ": "
                                         << result["reason"].dump();
  if (!result["eta_r"].is_number()) return ::testing::AssertionFailure() << "eta_r is " << result["eta_r"].dump();
  const double eta_r = result["eta_r"].get<double>();
  if (!std::isfinite(eta_r) || eta_r < range.low || eta_r > range.high)
    return ::testing::AssertionFailure() << "eta_r " << eta_r << " outside [" << range.low << ", " << range.high << "]";
  double sum = 0;
  for (const auto& [name, part] : result["eta_r_parts"].items()) {
    if (!part.is_number() || !std::isfinite(part.get<double>()))
      return ::testing::AssertionFailure() << "eta_r_parts." << name << " is " << part.dump();
    sum += part.get<double>();
  }
  if (std::abs(sum - eta_r) > 1e-9 * std::abs(eta_r))
    return ::testing::AssertionFailure() << "parts add up to " << sum << ", eta_r " << eta_r;
  return ::testing::AssertionSuccess() << "eta_r " << eta_r;
}

// Verdict 2: status failed, no eta_r, and a reason in one of the precise forms.
inline ::testing::AssertionResult failed_precisely(const Json& result) {
  if (result.value("status", "") != "failed")
    return ::testing::AssertionFailure() << "status " << result.value("status", "?") << ", eta_r "
                                         << result["eta_r"].dump();
  if (!result["eta_r"].is_null()) return ::testing::AssertionFailure() << "a failed run reports eta_r " << result["eta_r"];
  const std::string reason = result["reason"].is_string() ? result["reason"].get<std::string>() : "";
  if (!is_precise_reason(reason)) return ::testing::AssertionFailure() << "vague reason: '" << reason << "'";
  return ::testing::AssertionSuccess() << reason;
}

// Mass and the squeeze coefficient at the gap floor for the inertial stability estimate (physics.md 3):
// a_sq of sphere `full` at xi = h_min / a.
inline double particle_mass(double density) { return density * sphere_volume(radius); }
inline double sphere_squeeze_at(double xi) {
  const double L = std::log(1 / xi);
  return 6 * pi * viscosity * radius * (1 / (4 * xi) + 0.225 * L + 3.0 / 112.0 * xi * L);
}

}  // namespace froth::extremes
