// Sphere `full` (physics.md 4, the default): Jeffrey-Onishi singular terms with their xi L parts and
// the midpoint lever l = r/2, which makes the pair's relative velocities frame invariant.
#include <cmath>
#include <memory>

#include "engine/case/case.hpp"
#include "engine/interactions/lubrication.hpp"
#include "engine/interactions/sphere_squeeze.hpp"

namespace froth {
namespace {

class SphereFull final : public LubricationModel {
 public:
  SphereFull(double radius, double viscosity)
      : inv_radius_(1.0 / radius),
        squeeze_scale_(6.0 * pi * viscosity * radius),
        slide_scale_(pi * viscosity * radius),
        pump_scale_(8.0 * pi * viscosity * radius * radius * radius) {}

  LubricationCoefficients coefficients(double r, double gap) const override {
    const double xi = gap * inv_radius_;
    const double L = -std::log(xi);
    return {.squeeze = squeeze_scale_ * three_term_squeeze_factor(xi, L),
            .slide = slide_scale_ * L,
            .pump = pump_scale_ * ((3.0 / 40.0) * L + (63.0 / 1000.0) * xi * L),
            .twist = 0.0,
            .lever = 0.5 * r};
  }
  bool couples_rotation() const override { return true; }
  std::string name() const override { return "full"; }

 private:
  double inv_radius_, squeeze_scale_, slide_scale_, pump_scale_;
};

}  // namespace

std::unique_ptr<LubricationModel> make_sphere_full(const Case& c) {
  return std::make_unique<SphereFull>(c.particles.radius, c.flow.viscosity);
}

}  // namespace froth
