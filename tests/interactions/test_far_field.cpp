#include <gtest/gtest.h>

#include <stdexcept>

#include "engine/core/vec.hpp"
#include "engine/interactions/far_field.hpp"

namespace froth {
namespace {

TEST(FarField, RigidCoefficientsWithPhiCorrections) {
  const double a = 0.7, mu = 2.5, a3 = a * a * a;
  for (const double phi : {0.0, 0.1, 0.3, 0.5}) {
    const auto f = far_field_coefficients("rigid", a, mu, phi);
    EXPECT_NEAR(f.drag, 6 * pi * mu * a * (1 + 2.725 * phi - 6.583 * phi * phi), 1e-12);
    EXPECT_NEAR(f.spin, 8 * pi * mu * a3 * (1 + 0.749 * phi - 2.469 * phi * phi), 1e-12);
    EXPECT_NEAR(f.stresslet, 20.0 / 3 * pi * mu * a3 * (1 + 3.64 * phi - 6.95 * phi * phi), 1e-12);
  }
}

TEST(FarField, BubbleCoefficientsBorrowTheRigidPhiFactors) {
  const double a = 1.3, mu = 2.5, a3 = a * a * a;
  for (const double phi : {0.0, 0.2, 0.45}) {
    const auto f = far_field_coefficients("bubble", a, mu, phi);
    EXPECT_NEAR(f.drag, 4 * pi * mu * a * (1 + 2.725 * phi - 6.583 * phi * phi), 1e-12);
    EXPECT_EQ(f.spin, 0.0);
    EXPECT_NEAR(f.stresslet, 8.0 / 3 * pi * mu * a3 * (1 + 3.64 * phi - 6.95 * phi * phi), 1e-12);
  }
}

TEST(FarField, NoneIsZeroAndUnknownNamesThrow) {
  const auto f = far_field_coefficients("none", 0.7, 2.5, 0.3);
  EXPECT_EQ(f.drag, 0.0);
  EXPECT_EQ(f.spin, 0.0);
  EXPECT_EQ(f.stresslet, 0.0);
  EXPECT_THROW(far_field_coefficients("stokes", 0.7, 2.5, 0.3), std::invalid_argument);
}

// Sigma_xy = n RS0 E_xy with E_xy = gdot/2: Einstein 2.5 phi, Taylor 1.0 phi, in units of mu gdot.
double dilute_stress_per_phi(const std::string& name, double a, double mu, double gdot, double phi) {
  const double number_density = phi / sphere_volume(a);
  const double sigma_xy = number_density * far_field_coefficients(name, a, mu, phi).stresslet * gdot / 2;
  return sigma_xy / (mu * gdot) / phi;
}

TEST(FarField, DiluteStressletGivesEinsteinAndTaylor) {
  const double phi = 1e-6;  // first order: the phi^2 terms are 3.64 phi relative
  for (const double a : {0.7, 1.3}) {
    EXPECT_NEAR(dilute_stress_per_phi("rigid", a, 2.5, 0.3, phi), 2.5, 2.5 * 1e-5);
    EXPECT_NEAR(dilute_stress_per_phi("bubble", a, 2.5, 0.3, phi), 1.0, 1e-5);
  }
}

}  // namespace
}  // namespace froth
