// Sphere `lammps` (physics.md 4): stock LAMMPS `pair lubricate` with flaglog 1. No xi L terms, a
// quarter of the Jeffrey-Onishi pump log term, contact-point lever l = a.
#include <cmath>
#include <memory>

#include "engine/case/case.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {
namespace {

class SphereLammps final : public LubricationModel {
 public:
  SphereLammps(double radius, double viscosity)
      : radius_(radius),
        inv_radius_(1.0 / radius),
        squeeze_scale_(6.0 * pi * viscosity * radius),
        slide_scale_(pi * viscosity * radius),
        pump_scale_(8.0 * pi * viscosity * radius * radius * radius) {}

  LubricationCoefficients coefficients(double /*r*/, double gap) const override {
    const double xi = gap * inv_radius_;
    const double L = -std::log(xi);
    return {.squeeze = squeeze_scale_ * (0.25 / xi + (9.0 / 40.0) * L),
            .slide = slide_scale_ * L,
            .pump = pump_scale_ * (3.0 / 160.0) * L,
            .twist = 0.0,
            .lever = radius_};
  }
  bool couples_rotation() const override { return true; }
  std::string name() const override { return "lammps"; }

 private:
  double radius_, inv_radius_, squeeze_scale_, slide_scale_, pump_scale_;
};

}  // namespace

std::unique_ptr<LubricationModel> make_sphere_lammps(const Case& c) {
  return std::make_unique<SphereLammps>(c.particles.radius, c.flow.viscosity);
}

}  // namespace froth
