// Bubble `exact` (physics.md 4, the default): the two-bubble squeeze resistance per relative velocity,
// pi mu a [L + 2 (gamma_E + ln 2)], minus the two isolated drags the far field already applies
// (R0_dilute / 2 per relative velocity). Midpoint lever l = r/2 (frame invariant drive).
#include <cmath>
#include <memory>

#include "engine/case/case.hpp"
#include "engine/interactions/far_field.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {
namespace {

class BubbleExact final : public LubricationModel {
 public:
  BubbleExact(double radius, double viscosity, double dilute_drag)
      : inv_radius_(1.0 / radius),
        squeeze_scale_(pi * viscosity * radius),
        c0_(2.0 * (euler_gamma + std::log(2.0)) - dilute_drag / (2.0 * pi * viscosity * radius)) {}

  LubricationCoefficients coefficients(double r, double gap) const override {
    const double L = -std::log(gap * inv_radius_);
    return {.squeeze = squeeze_scale_ * (L + c0_), .slide = 0, .pump = 0, .twist = 0, .lever = 0.5 * r};
  }
  bool couples_rotation() const override { return false; }
  std::string name() const override { return "exact"; }

 private:
  double inv_radius_, squeeze_scale_, c0_;
};

}  // namespace

std::unique_ptr<LubricationModel> make_bubble_exact(const Case& c) {
  // The dilute (phi = 0) drag: c0 matches the two-body limit, where the phi corrections vanish.
  const double dilute_drag =
      far_field_coefficients(c.model.far_field, c.particles.radius, c.flow.viscosity, 0.0).drag;
  return std::make_unique<BubbleExact>(c.particles.radius, c.flow.viscosity, dilute_drag);
}

}  // namespace froth
