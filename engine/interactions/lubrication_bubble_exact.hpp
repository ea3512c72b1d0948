#pragma once
// Bubble `exact` (physics.md 4, the default): the two-bubble squeeze resistance per relative velocity,
// pi mu a [L + 2 (gamma_E + ln 2)], minus the two isolated drags the far field already applies
// (R0_dilute / 2 per relative velocity). Midpoint lever l_1 + l_2 = r (frame invariant drive).
// Unequal radii (docs/polydispersity-laws.md): the unequal shear-free squeeze 2 pi mu a* [ln(a*/h) +
// C(beta)] (bubble_squeeze.hpp) minus the isolated drags in series, R* = R0_1 R0_2 / (R0_1 + R0_2) =
// (R0_dilute / a) a*, with levers l_i = r a_i / (a_1 + a_2) (only their sum r acts: no slide).
#include <cmath>

#include "engine/case/case.hpp"
#include "engine/interactions/bubble_squeeze.hpp"
#include "engine/interactions/far_field.hpp"
#include "engine/interactions/lubrication_model.hpp"

namespace froth {

class BubbleExact {
 public:
  static constexpr ParticleKind kind = ParticleKind::bubble;
  static constexpr std::string_view name = "exact";
  static constexpr bool couples_rotation = false;
  static constexpr bool midpoint_lever = true;

  // The dilute (phi = 0) drag: c0 matches the two-body limit, where the phi corrections vanish.
  explicit BubbleExact(const Case& c)
      : BubbleExact(c.particles.radius, c.flow.viscosity,
                    far_field_coefficients(c.model.far_field, c.particles.radius, c.flow.viscosity, 0.0).drag) {}

  LubricationCoefficients coefficients(const PairGeometry& pair) const {
    if (!at_reference_radius(pair, radius_)) return unequal(pair);
    const double L = -std::log(pair.gap * inv_radius_);
    return {.squeeze = squeeze_scale_ * (L + c0_), .slide = 0, .pump = 0, .twist = 0, .lever = 0.5 * pair.r};
  }
  std::optional<LubricationRefusal> mixed_radii_refusal() const { return std::nullopt; }
  // exp(c0), c0 = 2 (gamma_E + ln 2) - R0_dilute / (2 pi mu a): the isolated drags the far field
  // already applies (bubble 2, rigid 3, none 0). The squeeze is its only coefficient.
  static double coefficient_xi_limit(std::string_view far_field) {
    const double exact_constant = 2 * (euler_gamma + std::log(2.0));
    const double far_field_share = far_field == "bubble" ? 2.0 : far_field == "rigid" ? 3.0 : 0.0;
    return std::exp(exact_constant - far_field_share);
  }
  static double squeeze_xi_limit(std::string_view far_field) { return coefficient_xi_limit(far_field); }

 private:
  BubbleExact(double radius, double viscosity, double dilute_drag)
      : radius_(radius),
        inv_radius_(1.0 / radius),
        squeeze_scale_(pi * viscosity * radius),
        c0_(2.0 * (euler_gamma + std::log(2.0)) - dilute_drag / (2.0 * pi * viscosity * radius)),
        two_pi_mu_(2.0 * pi * viscosity),
        drag_in_series_(dilute_drag / (2.0 * pi * viscosity * radius)) {}

  LubricationCoefficients unequal(const PairGeometry& pair) const {
    const double a_1 = pair.radius_1, a_2 = pair.radius_2;
    const double reduced_radius = a_1 * a_2 / (a_1 + a_2);
    // R_rel - R* with R* = 2 pi mu a* (R0_dilute / (2 pi mu a)).
    const double squeeze =
        two_pi_mu_ * reduced_radius * (bubble_squeeze_log_and_constant(a_1, a_2, pair.gap) - drag_in_series_);
    return {.squeeze = squeeze,
            .slide = 0,
            .pump = 0,
            .twist = 0,
            .lever = 0.5 * pair.r,
            .lever_split = 0.5 * pair.r * (a_1 - a_2) / (a_1 + a_2)};
  }

  double radius_, inv_radius_, squeeze_scale_, c0_, two_pi_mu_, drag_in_series_;
};

}  // namespace froth
