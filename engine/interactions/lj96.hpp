#pragma once
// Lennard-Jones 9-6 (paper Eq. 3.15, LAMMPS lj96/cut). Energy unshifted as in LAMMPS's default, so
// it is zero at r = sigma and jumps to 0 at the cutoff; inside, force = -d energy / dr.
// Unequal radii (docs/polydispersity-laws.md): sigma and the cutoff scale with the pair's mean
// diameter, sigma_12 = sigma (a_1 + a_2) / (2a), cutoff_12 = cutoff (a_1 + a_2) / (2a); epsilon is
// unchanged.
// Case schema (model.lj): epsilon >= 0 (0: off), sigma > 0, cutoff > 0 (default 2.5 sigma; in scene
// push at most 1.8 d, so that a pair meets one image of the 4 d box). On for bubbles in both presets
// with the paper's chosen pair (epsilon 0.008, sigma 0.9 d), off for spheres.
#include <algorithm>

#include "engine/case/case.hpp"
#include "engine/case/presets.hpp"
#include "engine/case/schema_reader.hpp"
#include "engine/interactions/direct_law.hpp"

namespace froth {

class LennardJones96 {
 public:
  static constexpr std::string_view name = "lj";

  static DirectLawSchema schema() {
    return {.name = std::string(name),
            .keys = {"epsilon", "sigma", "cutoff"},
            .strength_key = "epsilon",
            .switched_on = [](const DirectLawContext& c) -> Json {
              return {{"epsilon", 0.008}, {"sigma", tidy_default(1.8 * c.radius)}};
            },
            .on_by_default = [](const DirectLawContext& c) { return c.kind == ParticleKind::bubble; },
            .resolve = resolve,
            .known_defects = nullptr};
  }

  static LennardJones96 from_params(const Json& p, const Case& c) {
    return LennardJones96(p.at("epsilon"), p.at("sigma"), p.at("cutoff"), c.particles.radius);
  }

  LennardJones96(double epsilon, double sigma, double cutoff, double radius)
      : four_epsilon_(4.0 * epsilon), sigma_(sigma), cutoff_(cutoff), radius_(radius) {}

  double normal_force(double r, double radius_1, double radius_2) const {
    const double scale = direct_pair_scale(radius_1, radius_2, radius_);
    if (r >= cutoff_ * scale) return 0.0;
    const double s3 = cube(sigma_ * scale / r);
    const double s6 = s3 * s3;
    return four_epsilon_ / r * (9.0 * s6 * s3 - 6.0 * s6);
  }
  double energy(double r, double radius_1, double radius_2) const {
    const double scale = direct_pair_scale(radius_1, radius_2, radius_);
    if (r >= cutoff_ * scale) return 0.0;
    const double s3 = cube(sigma_ * scale / r);
    const double s6 = s3 * s3;
    return four_epsilon_ * (s6 * s3 - s6);
  }
  double cutoff(double radius_1, double radius_2) const { return cutoff_ * direct_pair_scale(radius_1, radius_2, radius_); }
  DirectLawReach reach() const { return {.per_contact_distance = cutoff_ / (2.0 * radius_)}; }
  bool at_cap(double /*r*/, double /*radius_1*/, double /*radius_2*/) const { return false; }
  double reference_radius() const { return radius_; }

 private:
  static Json resolve(const Json& o, const std::string& path, const DirectLawContext& c) {
    const double epsilon = schema::non_negative(o["epsilon"], path + ".epsilon");
    const double sigma = schema::positive(o["sigma"], path + ".sigma");
    // The push box is 4 d across: a pair must meet one image only, so there the default range stops at
    // 1.8 d (the LJ force at 1.8 d is below 0.2 epsilon / d at the paper's sigmas).
    double default_cutoff = 2.5 * sigma;
    if (c.scene == "push") default_cutoff = std::min(default_cutoff, 1.8 * 2 * c.radius);
    const double cutoff =
        o.contains("cutoff") ? schema::positive(o["cutoff"], path + ".cutoff") : tidy_default(default_cutoff);
    if (epsilon == 0) return nullptr;  // no force: one case however it is written
    return {{"epsilon", epsilon}, {"sigma", sigma}, {"cutoff", cutoff}};
  }
  static double cube(double x) { return x * x * x; }

  double four_epsilon_, sigma_, cutoff_, radius_;
};

}  // namespace froth
