#pragma once
// Isotropic FLD far field (physics.md 5): per-particle drag, spin resistance and stresslet.
#include <string>

namespace froth {

struct FarFieldCoefficients {
  double drag = 0;       // R0: force per disturbance velocity
  double spin = 0;       // RT0: torque per disturbance spin
  double stresslet = 0;  // RS0: S_i = RS0 E_inf
};

// name: rigid | bubble | none; phi the suspension's volume fraction (0 without a box).
FarFieldCoefficients far_field_coefficients(const std::string& name, double radius, double viscosity,
                                            double phi);

}  // namespace froth
