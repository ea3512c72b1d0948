// Bubble `published` (paper Eq. 3.8 as coded, physics.md 4 and 9): twice the exact two-bubble squeeze
// resistance per relative velocity (Eq. 3.6 is per each bubble's speed), contact-point lever l = a
// because it ran inside LAMMPS. Unequal radii (docs/polydispersity-laws.md): the same misreading of
// the unequal exact resistance, 2 x 2 pi mu a* [ln(a*/h) + C(beta)], levers l_i = a_i.
#include <cmath>
#include <memory>

#include "engine/case/case.hpp"
#include "engine/interactions/bubble_squeeze.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {
namespace {

class BubblePublished final : public LubricationModel {
 public:
  BubblePublished(double radius, double viscosity)
      : LubricationModel(radius),
        radius_(radius),
        inv_radius_(1.0 / radius),
        squeeze_scale_(pi * viscosity * radius),
        constant_(4.0 * (euler_gamma + std::log(2.0))),
        four_pi_mu_(4.0 * pi * viscosity) {}

  LubricationCoefficients coefficients(const PairGeometry& pair) const override {
    if (!at_reference_radius(pair)) return unequal(pair);
    const double L = -std::log(pair.gap * inv_radius_);
    return {.squeeze = squeeze_scale_ * (2.0 * L + constant_),
            .slide = 0,
            .pump = 0,
            .twist = 0,
            .lever = radius_};
  }
  bool couples_rotation() const override { return false; }
  std::string name() const override { return "published"; }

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

}  // namespace

std::unique_ptr<LubricationModel> make_bubble_published(const Case& c) {
  return std::make_unique<BubblePublished>(c.particles.radius, c.flow.viscosity);
}

}  // namespace froth
