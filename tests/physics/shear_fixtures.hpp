#pragma once
// Helpers for physics tests of the whole FLD step: cases from JSON, short runs, eta_r of one solve.
#include <gtest/gtest.h>

#include "engine/case/case.hpp"
#include "engine/config/configuration.hpp"
#include "engine/dynamics/dynamics.hpp"

namespace froth::testing {

inline Json positions_json(const Positions& x) {
  Json list = Json::array();
  for (const Vec3& p : x) list.push_back({p.x(), p.y(), p.z()});
  return list;
}

// A shear case over a built configuration, with a != 1/2 and mu != 1 so unit slips show: radius 0.7,
// viscosity 1.3, shear rate 0.8, dt 1e-3, strain 0.01.
inline Case built_shear_case(const std::string& kind, const std::string& integrator, double phi, int count,
                             unsigned seed) {
  ConfigurationRequest request;
  request.radius = 0.7;
  request.phi = phi;
  request.count = count;
  request.seed = seed;
  const InitialConfiguration base = build_configuration(request);
  return load_case({{"scene", "shear"},
                    {"particles", {{"kind", kind}, {"radius", 0.7}, {"positions", positions_json(base.positions)},
                                   {"box", base.box_lengths.x()}}},
                    {"flow", {{"viscosity", 1.3}, {"shear_rate", 0.8}}},
                    {"run", {{"integrator", integrator}, {"dt", 1e-3}, {"strain", 0.01}}}});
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
