#pragma once
// What the sphere models share (physics.md 4): the three-term rigid-sphere squeeze factor of `full`
// and the paper's `published` one ("as full"), a_sq = 6 pi mu a [1/(4 xi) + (9/40) L + (3/112) xi L],
// and the scales every sphere model multiplies its coefficients by.

#include "engine/core/vec.hpp"

namespace froth {

inline double three_term_squeeze_factor(double xi, double L) {
  return 0.25 / xi + (9.0 / 40.0) * L + (3.0 / 112.0) * xi * L;
}

// For the reference radius a: 6 pi mu a (squeeze), pi mu a (slide), 8 pi mu a^3 (pump); for two radii
// (jeffrey_onishi.hpp): 6 pi mu and pi mu.
struct SphereScales {
  double radius, inv_radius, squeeze, slide, pump, six_pi_mu, pi_mu;
  SphereScales(double a, double viscosity)
      : radius(a),
        inv_radius(1.0 / a),
        squeeze(6.0 * pi * viscosity * a),
        slide(pi * viscosity * a),
        pump(8.0 * pi * viscosity * a * a * a),
        six_pi_mu(6.0 * pi * viscosity),
        pi_mu(pi * viscosity) {}
};

}  // namespace froth
