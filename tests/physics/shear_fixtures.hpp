#pragma once
// Helpers for physics tests of the whole FLD step: cases from JSON, short runs, eta_r of one solve.
#include <gtest/gtest.h>

#include "engine/case/case.hpp"
#include "engine/dynamics/dynamics.hpp"

namespace froth::testing {

inline Json positions_json(const Positions& x) {
  Json list = Json::array();
  for (const Vec3& p : x) list.push_back({p.x(), p.y(), p.z()});
  return list;
}

inline LeesEdwardsBox box_of(const Case& c) {
  const auto& L = c.particles.box_lengths;
  return LeesEdwardsBox(Vec3(L[0], L[1], L[2]), c.flow.shear_rate);
}

// eta_r and its parts from the stress the dynamics measured at the start of its last step.
inline double eta_r_of(const Dynamics& d, const Case& c) {
  return 1.0 + d.stress().total()(0, 1) / (c.flow.viscosity * c.flow.shear_rate);
}

// Mean eta_r over `steps` steps.
inline double mean_eta_r(Dynamics& d, const Case& c, int steps) {
  double sum = 0;
  for (int s = 0; s < steps; ++s) {
    d.step();
    sum += eta_r_of(d, c);
  }
  return sum / steps;
}

}  // namespace froth::testing
