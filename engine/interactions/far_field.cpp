// Isotropic FLD far field (physics.md 5) with LAMMPS FLD's flagVF volume-fraction corrections. The
// bubble field borrows the rigid-sphere phi fits: an assumption the result states.
#include <stdexcept>

#include "engine/core/vec.hpp"
#include "engine/interactions/far_field.hpp"

namespace froth {
namespace {

struct PhiFactors {
  double drag, spin, stresslet;
};

PhiFactors phi_factors(double phi) {
  return {.drag = 1.0 + 2.725 * phi - 6.583 * phi * phi,
          .spin = 1.0 + 0.749 * phi - 2.469 * phi * phi,
          .stresslet = 1.0 + 3.64 * phi - 6.95 * phi * phi};
}

}  // namespace

FarFieldCoefficients far_field_coefficients(const std::string& name, double radius, double viscosity,
                                            double phi) {
  const double a3 = radius * radius * radius;
  const PhiFactors f = phi_factors(phi);
  if (name == "rigid") {
    // Stokes drag, rotlet, Einstein stresslet.
    return {.drag = 6.0 * pi * viscosity * radius * f.drag,
            .spin = 8.0 * pi * viscosity * a3 * f.spin,
            .stresslet = (20.0 / 3.0) * pi * viscosity * a3 * f.stresslet};
  }
  if (name == "bubble") {
    // Hadamard-Rybczynski drag, no torque on a shear-free surface, Taylor's inviscid-drop stresslet.
    return {.drag = 4.0 * pi * viscosity * radius * f.drag,
            .spin = 0.0,
            .stresslet = (8.0 / 3.0) * pi * viscosity * a3 * f.stresslet};
  }
  if (name == "none") return {};
  throw std::invalid_argument("far_field must be rigid | bubble | none, not '" + name + "'");
}

}  // namespace froth
