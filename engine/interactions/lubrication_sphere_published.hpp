#pragma once
// Sphere `published` (physics.md 4 and 9): the paper's modified LAMMPS code. Its slide coefficient
// carries (r/2)^2 with r in length units (right for the angular form of Eq. 3.1) but is applied per
// velocity at the contact point l = a: dimensionally inconsistent, kept to reproduce the paper. It has
// no two-radius reading (docs/polydispersity-laws.md), so mixed radii are refused.
#include <cmath>
#include <stdexcept>

#include "engine/case/case.hpp"
#include "engine/interactions/lubrication_model.hpp"
#include "engine/interactions/lubrication_sphere_full.hpp"
#include "engine/interactions/sphere_squeeze.hpp"

namespace froth {

class SpherePublished {
 public:
  static constexpr ParticleKind kind = ParticleKind::sphere;
  static constexpr std::string_view name = "published";
  static constexpr bool couples_rotation = true;
  static constexpr bool midpoint_lever = false;

  explicit SpherePublished(const Case& c) : k_(c.particles.radius, c.flow.viscosity) {}

  LubricationCoefficients coefficients(const PairGeometry& pair) const {
    if (!at_reference_radius(pair, k_.radius))
      throw std::logic_error("sphere lubrication published evaluated at unequal radii (refused at set-up)");
    const double xi = pair.gap * k_.inv_radius;
    const double L = -std::log(xi);
    const double half_r = 0.5 * pair.r;
    return {.squeeze = k_.squeeze * three_term_squeeze_factor(xi, L),
            .slide = k_.slide * L * half_r * half_r,
            .pump = k_.pump * ((3.0 / 160.0) * L + (63.0 / 4000.0) * xi * L),
            .twist = 0.0,
            .lever = k_.radius};
  }
  // Every sphere coefficient carries L = ln(1/xi), which turns negative at xi = 1.
  static double coefficient_xi_limit(std::string_view /*far_field*/) { return 1.0; }
  // It shares the `full` squeeze.
  static double squeeze_xi_limit(std::string_view far_field) { return SphereFull::squeeze_xi_limit(far_field); }
  std::optional<LubricationRefusal> mixed_radii_refusal() const {
    return LubricationRefusal{"model.lubrication",
                              "published (the paper's sphere model, slide coefficient pi mu a L (r/2)^2 applied at the "
                              "contact point) is monodisperse and has no two-radius form; mixed radii take full | lammps"};
  }

 private:
  SphereScales k_;
};

}  // namespace froth
