#pragma once
// Sphere `full` (physics.md 4, the default): Jeffrey-Onishi singular terms with their xi L parts and
// a midpoint lever (l_1 + l_2 = r), which makes the pair's relative velocities frame invariant. Equal
// radii: l_1 = l_2 = r/2. Unequal radii (docs/polydispersity-laws.md): the same terms for the radius
// ratio (jeffrey_onishi.hpp), and the lever split at which the slide and pump reproduce Jeffrey and
// Onishi's Y^B and Y^C as well as Y^A.
#include <cmath>

#include "engine/case/case.hpp"
#include "engine/interactions/jeffrey_onishi.hpp"
#include "engine/interactions/lubrication_model.hpp"
#include "engine/interactions/sphere_squeeze.hpp"

namespace froth {

class SphereFull {
 public:
  static constexpr ParticleKind kind = ParticleKind::sphere;
  static constexpr std::string_view name = "full";
  static constexpr bool couples_rotation = true;
  static constexpr bool midpoint_lever = true;

  explicit SphereFull(const Case& c) : k_(c.particles.radius, c.flow.viscosity) {}

  LubricationCoefficients coefficients(const PairGeometry& pair) const {
    if (!at_reference_radius(pair, k_.radius)) return unequal(pair);
    const double xi = pair.gap * k_.inv_radius;
    const double L = -std::log(xi);
    return {.squeeze = k_.squeeze * three_term_squeeze_factor(xi, L),
            .slide = k_.slide * L,
            .pump = k_.pump * ((3.0 / 40.0) * L + (63.0 / 1000.0) * xi * L),
            .twist = 0.0,
            .lever = 0.5 * pair.r};
  }
  std::optional<LubricationRefusal> mixed_radii_refusal() const { return std::nullopt; }
  // Every sphere coefficient carries L = ln(1/xi), which turns negative at xi = 1.
  static double coefficient_xi_limit(std::string_view /*far_field*/) { return 1.0; }
  // a_sq / (6 pi mu a) = 1/(4 xi) + (9/40) L + (3/112) xi L.
  static double squeeze_xi_limit(std::string_view /*far_field*/) {
    return first_root_above_one([](double xi) {
      const double L = -std::log(xi);
      return 1 / (4 * xi) + (9.0 / 40) * L + (3.0 / 112) * xi * L;
    });
  }

 private:
  LubricationCoefficients unequal(const PairGeometry& pair) const {
    const JeffreyOnishiPair jo(pair.radius_1, pair.radius_2);
    const double xi = jo.xi(pair.gap);
    const double L = -std::log(xi);
    return {.squeeze = k_.six_pi_mu * (jo.squeeze_singular(xi) + jo.squeeze_log(L) + jo.squeeze_xi_log(xi, L)),
            .slide = k_.six_pi_mu * (jo.slide_log(L) + jo.slide_xi_log(xi, L)),
            .pump = k_.pi_mu * (jo.pump_log(L) + jo.pump_xi_log(xi, L)),
            .twist = 0.0,
            .lever = 0.5 * pair.r,
            .lever_split = jo.lever_split(pair.r, pair.gap, pair.radius_1, pair.radius_2)};
  }

  SphereScales k_;
};

}  // namespace froth
