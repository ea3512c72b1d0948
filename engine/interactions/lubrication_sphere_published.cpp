// Sphere `published` (physics.md 4 and 9): the paper's modified LAMMPS code. Its slide coefficient
// carries (r/2)^2 with r in length units (right for the angular form of Eq. 3.1) but is applied per
// velocity at the contact point l = a: dimensionally inconsistent, kept to reproduce the paper. It has
// no two-radius reading (docs/polydispersity-laws.md), so mixed radii are refused.
#include <cmath>
#include <memory>
#include <stdexcept>

#include "engine/case/case.hpp"
#include "engine/interactions/lubrication.hpp"
#include "engine/interactions/sphere_squeeze.hpp"

namespace froth {
namespace {

class SpherePublished final : public LubricationModel {
 public:
  SpherePublished(double radius, double viscosity)
      : LubricationModel(radius), k_(radius, viscosity) {}

  LubricationCoefficients coefficients(const PairGeometry& pair) const override {
    if (!at_reference_radius(pair))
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
  bool couples_rotation() const override { return true; }
  std::string name() const override { return "published"; }
  std::optional<Refusal> mixed_radii_refusal() const override {
    return Refusal{"model.lubrication",
                   "published (the paper's sphere model, slide coefficient pi mu a L (r/2)^2 applied at the "
                   "contact point) is monodisperse and has no two-radius form; mixed radii take full | lammps"};
  }

 private:
  SphereScales k_;
};

}  // namespace

std::unique_ptr<LubricationModel> make_sphere_published(const Case& c) {
  return std::make_unique<SpherePublished>(c.particles.radius, c.flow.viscosity);
}

}  // namespace froth
