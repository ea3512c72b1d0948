#pragma once
// Bubble `published` (paper Eq. 3.8 as coded, physics.md 4 and 9): twice the exact two-bubble squeeze
// resistance per relative velocity (Eq. 3.6 is per each bubble's speed), contact-point lever l = a
// because it ran inside LAMMPS. Unequal radii (docs/polydispersity-laws.md): the same misreading of
// the unequal exact resistance, 2 x 2 pi mu a* [ln(a*/h) + C(beta)], levers l_i = a_i.
#include <cmath>

#include "engine/case/case.hpp"
#include "engine/interactions/bubble_squeeze.hpp"
#include "engine/interactions/lubrication_model.hpp"

namespace froth {

class BubblePublished {
 public:
  static constexpr ParticleKind kind = ParticleKind::bubble;
  static constexpr std::string_view name = "published";
  static constexpr bool couples_rotation = false;
  static constexpr bool midpoint_lever = false;

  explicit BubblePublished(const Case& c)
      : radius_(c.particles.radius),
        inv_radius_(1.0 / radius_),
        squeeze_scale_(pi * c.flow.viscosity * radius_),
        constant_(4.0 * (euler_gamma + std::log(2.0))),
        four_pi_mu_(4.0 * pi * c.flow.viscosity) {}

  LubricationCoefficients coefficients(const PairGeometry& pair) const {
    if (!at_reference_radius(pair, radius_)) return unequal(pair);
    const double L = -std::log(pair.gap * inv_radius_);
    return {.squeeze = squeeze_scale_ * (2.0 * L + constant_),
            .slide = 0,
            .pump = 0,
            .twist = 0,
            .lever = radius_};
  }
  std::optional<LubricationRefusal> mixed_radii_refusal() const { return std::nullopt; }
  // exp(2 (gamma_E + ln 2)): nothing is subtracted for the far field.
  static double coefficient_xi_limit(std::string_view /*far_field*/) { return std::exp(2 * (euler_gamma + std::log(2.0))); }
  static double squeeze_xi_limit(std::string_view far_field) { return coefficient_xi_limit(far_field); }

 private:
  LubricationCoefficients unequal(const PairGeometry& pair) const {
    const double a_1 = pair.radius_1, a_2 = pair.radius_2;
    const double reduced_radius = a_1 * a_2 / (a_1 + a_2);
    return {.squeeze = four_pi_mu_ * reduced_radius * bubble_squeeze_log_and_constant(a_1, a_2, pair.gap),
            .slide = 0,
            .pump = 0,
            .twist = 0,
            .lever = 0.5 * (a_1 + a_2),
            .lever_split = 0.5 * (a_1 - a_2)};
  }

  double radius_, inv_radius_, squeeze_scale_, constant_, four_pi_mu_;
};

}  // namespace froth
