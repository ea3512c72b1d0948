#pragma once
// Sphere `lammps` (physics.md 4): stock LAMMPS `pair lubricate` with flaglog 1. No xi L terms, a
// quarter of the Jeffrey-Onishi pump log term, contact-point levers l_i = a_i.
// Unequal radii (docs/polydispersity-laws.md): the same terms, each with its Jeffrey-Onishi radius
// dependence (jeffrey_onishi.hpp), as LAMMPS's `pair lubricate/poly` writes the 1/xi squeeze and the
// slide log; lubricate/poly itself differs from lubricate at equal radii and is not reciprocal at
// unequal ones, so froth reduces to lubricate instead.
#include <cmath>

#include "engine/case/case.hpp"
#include "engine/interactions/jeffrey_onishi.hpp"
#include "engine/interactions/lubrication_model.hpp"
#include "engine/interactions/sphere_squeeze.hpp"

namespace froth {

class SphereLammps {
 public:
  static constexpr ParticleKind kind = ParticleKind::sphere;
  static constexpr std::string_view name = "lammps";
  static constexpr bool couples_rotation = true;
  static constexpr bool midpoint_lever = false;

  explicit SphereLammps(const Case& c) : k_(c.particles.radius, c.flow.viscosity) {}

  LubricationCoefficients coefficients(const PairGeometry& pair) const {
    if (!at_reference_radius(pair, k_.radius)) return unequal(pair);
    const double xi = pair.gap * k_.inv_radius;
    const double L = -std::log(xi);
    return {.squeeze = k_.squeeze * (0.25 / xi + (9.0 / 40.0) * L),
            .slide = k_.slide * L,
            .pump = k_.pump * (3.0 / 160.0) * L,
            .twist = 0.0,
            .lever = k_.radius};
  }
  std::optional<LubricationRefusal> mixed_radii_refusal() const { return std::nullopt; }
  // Every sphere coefficient carries L = ln(1/xi), which turns negative at xi = 1.
  static double coefficient_xi_limit(std::string_view /*far_field*/) { return 1.0; }
  // a_sq / (6 pi mu a) = 1/(4 xi) + (9/40) L.
  static double squeeze_xi_limit(std::string_view /*far_field*/) {
    return first_root_above_one([](double xi) { return 1 / (4 * xi) - (9.0 / 40) * std::log(xi); });
  }

 private:
  LubricationCoefficients unequal(const PairGeometry& pair) const {
    const JeffreyOnishiPair jo(pair.radius_1, pair.radius_2);
    const double xi = jo.xi(pair.gap);
    const double L = -std::log(xi);
    return {.squeeze = k_.six_pi_mu * (jo.squeeze_singular(xi) + jo.squeeze_log(L)),
            .slide = k_.six_pi_mu * jo.slide_log(L),
            .pump = 0.25 * k_.pi_mu * jo.pump_log(L),
            .twist = 0.0,
            .lever = 0.5 * (pair.radius_1 + pair.radius_2),
            .lever_split = 0.5 * (pair.radius_1 - pair.radius_2)};
  }

  SphereScales k_;
};

}  // namespace froth
