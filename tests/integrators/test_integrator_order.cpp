// The integrators' accuracy in dt (physics.md 3), each on its own:
//  * euler is first order and midpoint second order: on a small dense system the end-point error
//    against a tiny-dt reference halves (euler) or quarters (midpoint) when dt halves;
//  * the inertial integrator's `-gdot U'_y` term: a single particle released with a disturbance
//    velocity V across the flow relaxes as m dU'/dt = -R0 U' - m gdot U'_y e_x, so
//    U'_y = V e^(-k t) and U'_x = -gdot V t e^(-k t) with k = R0 / m. Without the term U'_x stays 0,
//    with its sign flipped it is +gdot V t e^(-k t).
#include <gtest/gtest.h>

#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

// Positions after `time` with step dt (solved to 1e-12, so the solver's error is far below the
// truncation error being measured).
Positions run_to(Case c, const std::string& integrator, double dt, double time) {
  c.run.integrator = integrator;
  c.run.dt = dt;
  c.solver.tolerance = 1e-12;
  c.solver.max_iterations = 20000;
  Dynamics d(c, box_of(c), c.particles.positions);
  const long steps = std::lround(time / dt);
  for (long s = 0; s < steps; ++s) d.step(false);
  return d.positions();
}

// Largest displacement between two runs' particles (minimum image: wrapping may differ).
double largest_difference(const Case& c, const Positions& x, const Positions& y, double time) {
  LeesEdwardsBox box = box_of(c);
  box.advance(time);
  double worst = 0;
  for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, box.minimum_image(x[i] - y[i]).norm());
  return worst;
}

// A small dense cluster whose dynamics stay smooth over the run: 8 particles on the corners of a cube
// with edge gaps 0.15-0.25 a (12 lubricated pairs), face diagonals beyond h_cut = 0.5 a, no direct
// forces. The truncation error of an order-p integrator then scales as dt^p. Any non-smooth event
// (a pair crossing h_cut or the repulsion range, or reaching the gap floor) would add an O(dt) error
// to every integrator, so none happens here: over strain 0.04 the gaps change by less than 0.1 a.
Case cluster_case(const std::string& kind) {
  const double a = 0.7;
  const double gaps[] = {0.15, 0.2, 0.25, 0.18, 0.22, 0.16, 0.24, 0.19};
  Json positions = Json::array();
  int k = 0;
  for (int ix = 0; ix < 2; ++ix)
    for (int iy = 0; iy < 2; ++iy)
      for (int iz = 0; iz < 2; ++iz) {
        const double edge = (2 + gaps[k++]) * a;
        positions.push_back({5.0 + edge * (ix - 0.5) + 0.02 * iy, 5.0 + edge * (iy - 0.5), 5.0 + edge * (iz - 0.5)});
      }
  return load_case({{"scene", "shear"},
                    {"particles", {{"kind", kind}, {"radius", a}, {"positions", positions}, {"box", 10.0}}},
                    {"model", {{"h_min", 0.01 * a}, {"h_cut", 0.5 * a}, {"lj", nullptr}, {"elastic", nullptr},
                               {"repulsion", nullptr}}},
                    {"flow", {{"viscosity", 1.3}, {"shear_rate", 0.8}}},
                    {"run", {{"dt", 1e-3}, {"strain", 0.1}}}});
}

// Error ratios e(dt) / e(dt / 2) over successive halvings of dt: the order p gives 2^p.
std::vector<double> error_ratios(const std::string& kind, const std::string& integrator, double time,
                                 const std::vector<double>& dts) {
  const Case c = cluster_case(kind);
  const Positions reference = run_to(c, "midpoint", time / 1024, time);
  std::vector<double> errors;
  for (double dt : dts) errors.push_back(largest_difference(c, run_to(c, integrator, dt, time), reference, time));
  std::vector<double> ratios;
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    EXPECT_GT(errors[k + 1], 0);
    ratios.push_back(errors[k] / errors[k + 1]);
  }
  return ratios;
}

}  // namespace

TEST(IntegratorOrder, EulerIsFirstOrderInDt) {
  for (const char* kind : {"sphere", "bubble"}) {
    const std::vector<double> ratios = error_ratios(kind, "euler", 0.05, {0.0125, 0.00625, 0.003125});
    for (double r : ratios) {
      // 2^1; measured 1.998-2.000. A 5 % band leaves room for the next order's term, not for order 2.
      EXPECT_NEAR(r, 2.0, 0.1) << kind;
    }
  }
}

TEST(IntegratorOrder, MidpointIsSecondOrderInDt) {
  for (const char* kind : {"sphere", "bubble"}) {
    const std::vector<double> ratios = error_ratios(kind, "midpoint", 0.05, {0.0125, 0.00625, 0.003125});
    for (double r : ratios) {
      // 2^2; measured 4.001-4.003. A midpoint that lost its half step would give 2.
      EXPECT_NEAR(r, 4.0, 0.2) << kind;
    }
  }
}

TEST(InertialIntegrator, ParticleReleasedAcrossTheFlowRelaxesToTheAffineVelocity) {
  for (const char* kind : {"sphere", "bubble"}) {
    const double edge = 9.0;
    Case c = load_case({{"scene", "shear"},
                        {"particles", {{"kind", kind}, {"radius", 0.7}, {"positions", {{2.0, 4.0, 3.0}}}, {"box", edge}}},
                        {"flow", {{"viscosity", 1.3}, {"shear_rate", 0.8}}},
                        {"run", {{"integrator", "inertial"}, {"dt", 1e-5}, {"strain", 0.1}, {"density", 0.9}}}});
    Dynamics d(c, box_of(c), c.particles.positions);
    const double V = 0.37;  // released with U' = (0, V, 0): the particle crosses streamlines
    DynamicsState s = d.state();
    s.velocities[0] = Vec3(0, V, 0);
    d.restore(s);
    const double phi = sphere_volume(0.7) / (edge * edge * edge);
    const double drag = (std::string(kind) == "sphere" ? 6.0 : 4.0) * pi * 1.3 * 0.7 *
                        (1 + 2.725 * phi - 6.583 * phi * phi);
    const double k = drag / (c.run.density * sphere_volume(0.7));
    const long steps = std::lround(1.0 / (k * c.run.dt));  // to t = 1 / k
    for (long n = 0; n < steps; ++n) d.step(false);
    const double t = d.time();
    const Vec3 u = d.velocities()[0];
    // The explicit drag step carries a relative error of order k dt (1.3e-4 for spheres, 9e-5 for
    // bubbles; measured 6.7e-5 and 4.4e-5). A missing term is a 100 % error, a flipped sign 200 %.
    const double relative = 1e-3;
    EXPECT_NEAR(u.y(), V * std::exp(-k * t), relative * V * std::exp(-k * t)) << kind;
    const double expected_x = -c.flow.shear_rate * V * t * std::exp(-k * t);
    EXPECT_NEAR(u.x(), expected_x, relative * std::abs(expected_x)) << kind;
    EXPECT_NEAR(u.z(), 0.0, 1e-15) << kind;
  }
}
