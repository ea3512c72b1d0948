#pragma once
// Sphere contact repulsion, LAMMPS yukawa/colloid: F = A exp(-kappa h), h = r - (a_1 + a_2) the
// surface gap, for h < range; on overlap (h < 0) the same formula grows as exp(kappa |h|). Energy
// (A/kappa) exp(-kappa h), unshifted as in LAMMPS's default; force = -d energy / dr inside the range.
// Unequal radii (docs/polydispersity-laws.md): the same law on the pair's gap, strength, kappa and
// range unchanged (as yukawa/colloid does with per-particle radii).
// Case schema (model.repulsion): strength >= 0 (0: off), kappa > 0, range > 0 (a surface gap). On for
// spheres in the corrected preset (the LAMMPS cross-check's A = 50, kappa = 100, cut at 1.06 d at
// d = 1), off for bubbles and for the published spheres (the paper relied on the gap floor alone).
#include <cmath>

#include "engine/case/case.hpp"
#include "engine/case/presets.hpp"
#include "engine/case/schema_reader.hpp"
#include "engine/interactions/direct_law.hpp"

namespace froth {

class ContactRepulsion {
 public:
  static constexpr std::string_view name = "repulsion";

  static DirectLawSchema schema() {
    return {.name = std::string(name),
            .keys = {"strength", "kappa", "range"},
            .strength_key = "strength",
            .switched_on = [](const DirectLawContext& c) -> Json {
              return {{"strength", 50.0}, {"kappa", tidy_default(50.0 / c.radius)}, {"range", tidy_default(0.12 * c.radius)}};
            },
            .on_by_default =
                [](const DirectLawContext& c) { return c.kind == ParticleKind::sphere && c.preset != "published"; },
            .resolve = resolve,
            .known_defects = nullptr};
  }

  static ContactRepulsion from_params(const Json& p, const Case& c) {
    if (p.at("kappa").get<double>() <= 0.0) throw CaseError("model.repulsion.kappa", "must be > 0");
    return ContactRepulsion(p.at("strength"), p.at("kappa"), p.at("range"), c.particles.radius);
  }

  ContactRepulsion(double strength, double kappa, double range, double radius)
      : strength_(strength), kappa_(kappa), range_(range), radius_(radius) {}

  double normal_force(double r, double radius_1, double radius_2) const {
    const double contact = radius_1 + radius_2;
    if (r >= contact + range_) return 0.0;
    return strength_ * std::exp(-kappa_ * (r - contact));
  }
  double energy(double r, double radius_1, double radius_2) const {
    const double contact = radius_1 + radius_2;
    if (r >= contact + range_) return 0.0;
    return strength_ / kappa_ * std::exp(-kappa_ * (r - contact));
  }
  double cutoff(double radius_1, double radius_2) const { return radius_1 + radius_2 + range_; }
  DirectLawReach reach() const { return {.per_contact_distance = 1.0, .beyond_contact = range_}; }
  bool at_cap(double /*r*/, double /*radius_1*/, double /*radius_2*/) const { return false; }
  double reference_radius() const { return radius_; }

 private:
  static Json resolve(const Json& o, const std::string& path, const DirectLawContext&) {
    const double strength = schema::non_negative(o["strength"], path + ".strength");
    const double kappa = schema::positive(o["kappa"], path + ".kappa");
    const double range = schema::positive(o["range"], path + ".range");
    if (strength == 0) return nullptr;
    return {{"strength", strength}, {"kappa", kappa}, {"range", range}};
  }

  double strength_, kappa_, range_, radius_;
};

}  // namespace froth
