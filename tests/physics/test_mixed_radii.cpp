// Dynamics with mixed radii (docs/polydispersity-laws.md): the two-radius path at equal radii is the
// monodisperse result; the stress of a small mixed system is the hand sum of its pair virials and
// per-particle stresslets; per-particle far field from the particle's radius at the total phi;
// per-pair overlap statistics and failure rule; the neighbour range of the largest pair; the
// explicit integrator's per-particle masses; the refusals. Radii != 1/2 and mu != 1 throughout.
#include <cmath>

#include "engine/interactions/bubble_squeeze.hpp"
#include "engine/interactions/far_field.hpp"
#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

// A small periodic shear case with explicit positions and every length given absolutely, so that two
// cases differing only in particles.radius (the reference radius) resolve to the same physics.
Json small_case(const std::string& kind, double reference_radius, const Positions& x, double box) {
  Json model = {{"h_min", 0.004}, {"h_cut", 0.2}};
  if (kind == "sphere") {
    model["repulsion"] = {{"strength", 30.0}, {"kappa", 150.0}, {"range", 0.05}};
  } else {
    model["lj"] = nullptr;
    model["elastic"] = {{"E", 80.0}, {"delta_max", 0.02}};
  }
  return {{"scene", "shear"},
          {"particles", {{"kind", kind}, {"radius", reference_radius}, {"positions", positions_json(x)}, {"box", box}}},
          {"flow", {{"viscosity", 1.3}, {"shear_rate", 0.8}}},
          {"model", model},
          {"solver", {{"tolerance", 1e-13}, {"max_iterations", 5000}}},
          {"run", {{"dt", 1e-3}, {"strain", 0.01}, {"max_overlap_distance", 0.3}}}};
}

// Nine particles in a box of 5 with gaps from 0.003 to 0.15 between neighbours of radius b.
Positions cluster(double b) {
  const double d = 2 * b;
  return {Vec3(1.0, 1.0, 1.0),         Vec3(1.0 + d + 0.003, 1.0, 1.0), Vec3(1.0, 1.0 + d + 0.02, 1.0),
          Vec3(1.0, 1.0, 1.0 + d + 0.15), Vec3(3.4, 3.3, 1.2),           Vec3(3.4 + d + 0.05, 3.3, 1.2),
          Vec3(3.4, 3.3 + d + 0.01, 1.2), Vec3(2.2, 4.6, 4.1),           Vec3(4.8, 1.5, 3.6)};
}

double relative_difference(const Mat3& a, const Mat3& b) { return (a - b).norm() / b.norm(); }

}  // namespace

// Every particle of radius b = 0.45 in a case whose reference radius is 0.7 runs the two-radius laws;
// the same particles in a case of reference radius 0.45 run the monodisperse ones. Same physics.
TEST(MixedRadii, TwoRadiusPathAtEqualRadiiIsTheMonodisperseResult) {
  const double b = 0.45;
  for (const std::string kind : {"sphere", "bubble"}) {
    const Positions x = cluster(b);
    const Case mono = load_case(small_case(kind, b, x, 5.0));
    const Case general = load_case(small_case(kind, 0.7, x, 5.0));
    Dynamics d_mono(mono, box_of(mono), x);
    Dynamics d_general(general, box_of(general), x, std::vector<double>(x.size(), b));
    for (int step = 0; step < 3; ++step) {
      d_mono.step(true);
      d_general.step(true);
      EXPECT_LT(relative_difference(d_general.stress().total(), d_mono.stress().total()), 1e-11) << kind;
      EXPECT_LT(relative_difference(d_general.stress().lubrication, d_mono.stress().lubrication), 1e-11) << kind;
      for (std::size_t i = 0; i < x.size(); ++i) {
        EXPECT_LT((d_general.velocities()[i] - d_mono.velocities()[i]).norm(), 1e-11 * (1 + d_mono.velocities()[i].norm()))
            << kind << " particle " << i;
        EXPECT_LT((d_general.positions()[i] - d_mono.positions()[i]).norm(), 1e-12) << kind;
      }
    }
    EXPECT_GT(std::abs(d_mono.stress().lubrication(0, 1)), 0.0) << kind;
    EXPECT_GT(d_mono.stress().direct.size(), 0u) << kind;
  }
}

// Bubbles of four radii, lubrication (squeeze) and far field only: Sigma = (1/V) [sum_pairs r (x) f_12 +
// sum_i RS0(a_i) E_inf], each f_12 written out from the unequal bubble law at the solved velocities;
// each particle's drag R0(a_i) U'_i balances its pair forces; and sum_i v_i sigma_i = V Sigma with
// each particle's own volume.
TEST(MixedRadii, StressOfASmallMixedBubbleSystemIsTheHandSum) {
  const std::vector<double> radii{0.4, 0.9, 0.55, 0.7};
  const Positions x{Vec3(1.0, 1.0, 1.0), Vec3(1.0 + 0.4 + 0.9 + 0.01, 1.0, 1.0),
                    Vec3(1.0, 1.0 + 0.4 + 0.55 + 0.04, 1.0), Vec3(2.5, 2.6, 1.2)};
  Json j = small_case("bubble", 0.6375, x, 6.0);
  j["model"]["elastic"] = nullptr;
  const Case c = load_case(j);
  Dynamics d(c, box_of(c), x, radii);
  d.step(true);
  const double mu = c.flow.viscosity, V = d.box().volume();
  double volume = 0;
  for (const double a : radii) volume += sphere_volume(a);
  const double phi = volume / V;
  Mat3 E = Mat3::Zero();
  E(0, 1) = E(1, 0) = c.flow.shear_rate / 2;
  Mat3 sum = Mat3::Zero();
  std::vector<Vec3> pair_force_on(x.size(), Vec3::Zero());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double stresslet = (8.0 / 3) * pi * mu * std::pow(radii[i], 3) * (1 + 3.64 * phi - 6.95 * phi * phi);
    sum += stresslet * E;
    for (std::size_t k = i + 1; k < x.size(); ++k) {
      const Vec3 r = x[k] - x[i];
      const double h = r.norm() - radii[i] - radii[k];
      if (h > c.model.h_cut) continue;
      const Vec3 n = r.normalized();
      const double reduced = radii[i] * radii[k] / (radii[i] + radii[k]);
      // R_rel - R*, R* = 4 pi mu a* for the `bubble` far field.
      const double a_sq = 2 * pi * mu * reduced * (std::log(reduced / h) + bubble_squeeze_constant(radii[i], radii[k]) - 2);
      const double q = n.dot(d.velocities()[i] - d.velocities()[k]) - r.norm() * n.dot(E * n);
      const Vec3 f_on_i = -a_sq * q * n;
      sum += r * f_on_i.transpose();
      pair_force_on[i] += f_on_i;
      pair_force_on[k] -= f_on_i;
    }
  }
  const Mat3 hand = sum / V;
  EXPECT_LT(relative_difference(d.stress().total(), hand), 1e-10);
  EXPECT_GT(std::abs(d.stress().lubrication(0, 0)), 1e-3 * std::abs(hand(0, 1))) << "the pairs take part";
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double drag = 4 * pi * mu * radii[i] * (1 + 2.725 * phi - 6.583 * phi * phi);
    EXPECT_LT((drag * d.velocities()[i] - pair_force_on[i]).norm(), 1e-9 * (1 + pair_force_on[i].norm())) << i;
  }
  Mat3 weighted = Mat3::Zero();
  const std::vector<Mat3> sigma = d.particle_stress();
  for (std::size_t i = 0; i < x.size(); ++i) weighted += sphere_volume(radii[i]) * sigma[i];
  EXPECT_LT(relative_difference(weighted, d.stress().total() * V), 1e-12);
}

// Spheres (full, repulsion): the per-particle stresses weighted by each particle's own volume add up
// to the bulk stress, and the repulsion part is its hand sum over the overlapping-range pairs.
TEST(MixedRadii, MixedSpheresParticleStressAndRepulsionHandSum) {
  const std::vector<double> radii{0.35, 0.8, 0.5, 0.6, 0.45};
  const Positions x{Vec3(1.0, 1.0, 1.0), Vec3(1.0 + 0.35 + 0.8 + 0.01, 1.0, 1.0), Vec3(1.0, 1.0 + 0.35 + 0.5 + 0.03, 1.0),
                    Vec3(1.0 + 1.16, 1.0 + 0.8 + 0.6 + 0.02, 1.0), Vec3(3.0, 3.0, 3.0)};
  const Case c = load_case(small_case("sphere", 0.54, x, 6.0));
  Dynamics d(c, box_of(c), x, radii);
  d.step(true);
  const Json& p = *c.model.direct_force("repulsion");
  const double range = p.at("range"), strength = p.at("strength"), kappa = p.at("kappa");
  Mat3 repulsion = Mat3::Zero();
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t k = i + 1; k < x.size(); ++k) {
      const Vec3 r = x[k] - x[i];
      const double h = r.norm() - radii[i] - radii[k];
      if (h >= range) continue;
      repulsion += r * (-strength * std::exp(-kappa * h) * r.normalized()).transpose();
    }
  const double V = d.box().volume();
  EXPECT_LT(relative_difference(d.stress().direct.at("repulsion"), repulsion / V), 1e-12);
  Mat3 weighted = Mat3::Zero();
  const std::vector<Mat3> sigma = d.particle_stress();
  for (std::size_t i = 0; i < x.size(); ++i) weighted += sphere_volume(radii[i]) * sigma[i];
  EXPECT_LT(relative_difference(weighted, d.stress().total() * V), 1e-12);
  EXPECT_GT(std::abs(d.stress().lubrication(0, 1)), 0.0);
}

// Isolated particles under a constant force move at F / R0(a_i), the drag of their own radius with
// the phi correction of the total volume fraction; spheres' spins answer torques through RT0(a_i).
TEST(MixedRadii, FarFieldOfEachParticleFromItsOwnRadiusAtTheTotalPhi) {
  const std::vector<double> radii{0.3, 0.6, 0.9};
  const Positions x{Vec3(1, 1, 1), Vec3(4, 4, 4), Vec3(1, 4, 7)};
  for (const std::string kind : {"sphere", "bubble"}) {
    const Case c = load_case(small_case(kind, 0.6, x, 9.0));
    Dynamics d(c, box_of(c), x, radii);
    const std::vector<Vec3> forces{Vec3(1, 0, 0), Vec3(0, 2, 0), Vec3(0, 0, -3)};
    d.set_external_forces(forces);
    d.step(false);
    double volume = 0;
    for (const double a : radii) volume += sphere_volume(a);
    const double phi = volume / d.box().volume();
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double drag = far_field_coefficients(c.model.far_field, radii[i], c.flow.viscosity, phi).drag;
      const double by_hand = (kind == "sphere" ? 6 : 4) * pi * c.flow.viscosity * radii[i] * (1 + 2.725 * phi - 6.583 * phi * phi);
      EXPECT_NEAR(drag, by_hand, 1e-13 * by_hand);
      EXPECT_LT((d.velocities()[i] - forces[i] / drag).norm(), 1e-10 * forces[i].norm() / drag) << kind << " " << i;
    }
  }
}

// Overlaps are counted against a_i + a_j, and the failure rule scales its limit by (a_i + a_j) / (2a)
// for each pair: a large pair at 0.90 of its contact distance fails a limit of 0.93 d, a small pair
// at 0.983 of its own passes although it is the closest by centre distance (an unscaled rule on the
// closest pair would fail it at 0.88 d already).
TEST(MixedRadii, OverlapStatisticsAndTheFailureRuleArePerPair) {
  const std::vector<double> radii{0.3, 0.3, 1.0, 1.0};
  const Positions x{Vec3(1.0, 1.0, 1.0), Vec3(1.0 + 0.59, 1.0, 1.0), Vec3(4.0, 4.0, 4.0), Vec3(4.0 + 1.8, 4.0, 4.0)};
  const double a = 0.65;  // the mean radius
  for (const double limit_d : {0.88, 0.93}) {
    Json j = small_case("bubble", a, x, 9.0);
    j["model"]["elastic"] = nullptr;
    j["run"]["max_overlap_distance"] = limit_d * 2 * a;
    const Case c = load_case(j);
    Dynamics d(c, box_of(c), x, radii);
    if (limit_d < 0.9) {
      d.step(true);
      const PairStatistics& s = d.pair_statistics();
      EXPECT_EQ(s.overlapping_pairs, 2);
      EXPECT_NEAR(s.deepest_overlap, 0.2, 1e-12);
      EXPECT_NEAR(s.min_centre_distance, 0.59, 1e-12);
      EXPECT_EQ(s.closest_i, 0);
      EXPECT_EQ(s.closest_j, 1);
      EXPECT_NEAR(s.min_contact_ratio, 0.9, 1e-12);
      EXPECT_EQ(s.contact_closest_i, 2);
      EXPECT_EQ(s.contact_closest_j, 3);
    } else {
      try {
        d.step(true);
        FAIL() << "the large pair at 0.90 of its contact distance passed a limit of 0.93";
      } catch (const SimulationFailure& e) {
        const std::string why = e.what();
        EXPECT_NE(why.find("0.9 (a_i + a_j) between particles 2 and 3"), std::string::npos) << why;
      }
    }
  }
}

// The neighbour list reaches the largest pair: two large bubbles at a gap just inside h_cut, with a
// reference radius far below theirs, feel the squeeze (their relative velocity under equal and
// opposite forces is f / (a_sq + R*), the two-body balance).
TEST(MixedRadii, NeighbourRangeCoversTheLargestPair) {
  const std::vector<double> radii{0.2, 0.2, 1.5, 1.5};
  const double gap = 0.18;
  const Positions x{Vec3(1, 1, 1), Vec3(1, 1, 2), Vec3(3.0, 5.0, 5.0), Vec3(3.0 + 3.0 + gap, 5.0, 5.0)};
  Json j = small_case("bubble", 0.2, x, 12.0);
  j["model"]["elastic"] = nullptr;
  const Case c = load_case(j);
  Dynamics d(c, box_of(c), x, radii);
  const double f = 0.7;
  d.set_external_forces({Vec3::Zero(), Vec3::Zero(), Vec3(f, 0, 0), Vec3(-f, 0, 0)});
  d.step(false);
  const double approach = (d.velocities()[2] - d.velocities()[3]).x();
  double volume = 0;
  for (const double a : radii) volume += sphere_volume(a);
  const double phi = volume / d.box().volume();
  const double drag = far_field_coefficients("bubble", 1.5, c.flow.viscosity, phi).drag;
  const double reduced = 0.75, mu = c.flow.viscosity;
  const double a_sq = 2 * pi * mu * reduced * (std::log(reduced / gap) + bubble_squeeze_constant(1.5, 1.5) - 2);
  EXPECT_NEAR(approach, f / (a_sq + drag / 2), 1e-9 * approach);
}

// Velocity Verlet with per-particle masses m_i = rho (4/3) pi a_i^3: a time step above the unequal
// pair's limit 2 / [a_sq (1/m_1 + 1/m_2) + (R_1/m_1^2 + R_2/m_2^2) / (1/m_1 + 1/m_2)] fails naming it,
// one below runs.
TEST(MixedRadii, ExplicitStepLimitUsesEachParticlesMass) {
  const std::vector<double> radii{0.4, 1.1};
  const double gap = 0.01;
  const Positions x{Vec3(2, 2, 2), Vec3(2 + 1.5 + gap, 2, 2)};
  Json j = small_case("bubble", 0.75, x, 8.0);
  j["model"]["elastic"] = nullptr;
  j["run"]["integrator"] = "inertial";
  j["run"]["density"] = 0.3;
  const Case probe = load_case(j);
  const double mu = probe.flow.viscosity, rho = 0.3;
  const double phi = (sphere_volume(0.4) + sphere_volume(1.1)) / std::pow(8.0, 3);
  const double m_1 = rho * sphere_volume(0.4), m_2 = rho * sphere_volume(1.1);
  const double r_1 = far_field_coefficients("bubble", 0.4, mu, phi).drag, r_2 = far_field_coefficients("bubble", 1.1, mu, phi).drag;
  const double reduced = 0.4 * 1.1 / 1.5;
  const double a_sq = 2 * pi * mu * reduced * (std::log(reduced / gap) + bubble_squeeze_constant(0.4, 1.1) - 2);
  const double inv = 1 / m_1 + 1 / m_2;
  const double limit = 2 / (a_sq * inv + (r_1 / (m_1 * m_1) + r_2 / (m_2 * m_2)) / inv);
  for (const double factor : {0.98, 1.02}) {
    j["run"]["dt"] = factor * limit;
    const Case c = load_case(j);
    Dynamics d(c, box_of(c), x, radii);
    if (factor < 1) {
      EXPECT_NO_THROW(d.step(true));
      EXPECT_TRUE(d.velocities()[0].allFinite());
    } else {
      try {
        d.step(true);
        FAIL() << "dt " << factor << " x the limit ran";
      } catch (const SimulationFailure& e) {
        EXPECT_NE(std::string(e.what()).find("of the squeeze mode of particles 0 and 1"), std::string::npos) << e.what();
      }
    }
  }
}

TEST(MixedRadii, PublishedSpheresAreRefusedNamingTheKey) {
  const Positions x = cluster(0.45);
  Json j = small_case("sphere", 0.5, x, 5.0);
  j["model"]["preset"] = "published";
  const Case c = load_case(j);
  std::vector<double> radii(x.size(), 0.45);
  radii[3] = 0.6;
  try {
    Dynamics d(c, box_of(c), x, radii);
    FAIL() << "published spheres took mixed radii";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "model.lubrication");
  }
  // The same case at equal radii runs.
  EXPECT_NO_THROW(Dynamics(c, box_of(c), x, std::vector<double>(x.size(), 0.5)));
}

// Bubble `exact` with the rigid far field turns negative beyond h = a* exp(C(beta) - 3): inside an
// h_cut that suits the reference pair, a small pair of the mixture beyond its own limit keeps no
// squeeze (its coefficient is zero, not negative) and feels only the far field; a pair inside its
// limit is lubricated.
TEST(MixedRadii, APairBeyondItsOwnValidityInsideTheCutoffIsLeftToTheFarField) {
  const double gap = 0.25;  // the (0.3, 0.3) pair's limit is 0.19, the (0.9, 0.9) pair's 0.57
  for (const double b : {0.3, 0.9}) {
    const Positions x{Vec3(1, 1, 1), Vec3(1 + 2 * b + gap, 1, 1), Vec3(5, 5, 5)};
    Json j = small_case("bubble", 0.6, x, 9.0);
    j["model"]["elastic"] = nullptr;
    j["model"]["far_field"] = "rigid";
    j["model"]["h_cut"] = 0.3;  // the reference pair's limit is 0.632 x 0.6 = 0.38
    const Case c = load_case(j);
    Dynamics d(c, box_of(c), x, {b, b, 0.3 + b});
    const double f = 0.4;
    d.set_external_forces({Vec3(f, 0, 0), Vec3(-f, 0, 0), Vec3::Zero()});
    d.step(false);
    const double approach = (d.velocities()[0] - d.velocities()[1]).x();
    double volume = 0;
    for (const double a : {b, b, 0.3 + b}) volume += sphere_volume(a);
    const double drag = far_field_coefficients("rigid", b, c.flow.viscosity, volume / d.box().volume()).drag;
    if (b < 0.5) {
      EXPECT_NEAR(approach, 2 * f / drag, 1e-9 * approach) << "beyond its limit: the far field alone";
    } else {
      EXPECT_LT(approach, 0.9 * 2 * f / drag) << "inside its limit: lubricated";
    }
  }
}
