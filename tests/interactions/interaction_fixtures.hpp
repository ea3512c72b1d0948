#pragma once
// Small cases for the interaction tests: a != 1/2 and mu != 1 so unit slips show.
#include <string>

#include "engine/case/case.hpp"

namespace froth::testing {

inline constexpr double radius = 0.7;
inline constexpr double viscosity = 2.5;

inline Case sphere_case(const std::string& lubrication, double a = radius, double mu = viscosity) {
  Case c;
  c.particles.kind = ParticleKind::sphere;
  c.particles.radius = a;
  c.flow.viscosity = mu;
  c.model.lubrication = lubrication;
  c.model.far_field = "rigid";
  c.model.h_min = 0.01 * a;
  return c;
}

inline Case bubble_case(const std::string& squeeze, const std::string& far_field, double a = radius,
                        double mu = viscosity) {
  Case c;
  c.particles.kind = ParticleKind::bubble;
  c.particles.radius = a;
  c.flow.viscosity = mu;
  c.model.bubble_squeeze = squeeze;
  c.model.far_field = far_field;
  c.model.h_min = 0.01 * a;
  return c;
}

}  // namespace froth::testing
