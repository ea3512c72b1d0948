// Bubble `published` (paper Eq. 3.8 as coded, physics.md 4 and 9): twice the exact two-bubble squeeze
// resistance per relative velocity (Eq. 3.6 is per each bubble's speed), contact-point lever l = a
// because it ran inside LAMMPS.
#include <cmath>
#include <memory>

#include "engine/case/case.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {
namespace {

class BubblePublished final : public LubricationModel {
 public:
  BubblePublished(double radius, double viscosity)
      : radius_(radius),
        inv_radius_(1.0 / radius),
        squeeze_scale_(pi * viscosity * radius),
        constant_(4.0 * (euler_gamma + std::log(2.0))) {}

  LubricationCoefficients coefficients(double /*r*/, double gap) const override {
    const double L = -std::log(gap * inv_radius_);
    return {.squeeze = squeeze_scale_ * (2.0 * L + constant_),
            .slide = 0,
            .pump = 0,
            .twist = 0,
            .lever = radius_};
  }
  bool couples_rotation() const override { return false; }
  std::string name() const override { return "published"; }

 private:
  double radius_, inv_radius_, squeeze_scale_, constant_;
};

}  // namespace

std::unique_ptr<LubricationModel> make_bubble_published(const Case& c) {
  return std::make_unique<BubblePublished>(c.particles.radius, c.flow.viscosity);
}

}  // namespace froth
