// Every combination of campaigns/extremes.json at small size (N 64-100, strain 0.2-0.3) through the
// real shear scene: each runs to a bounded eta_r or fails with a reason naming the pair, step or
// strain. Where the physics fixes the outcome (inertial stability, coincident input) it is asserted.
#include "tests/extremes/extremes_fixtures.hpp"

using namespace froth;
using namespace froth::extremes;

namespace {

// 150 particles: at phi 0.55 the box (6.3 d) still exceeds twice the bubbles' LJ reach.
constexpr int count = 150;

Json positions_json(const std::vector<Vec3>& x) {
  Json list = Json::array();
  for (const Vec3& p : x) list.push_back({p.x(), p.y(), p.z()});
  return list;
}

Json inline_case(const std::string& kind, const std::vector<Vec3>& x, double edge, const Json& changes = Json::object()) {
  Json user = {{"scene", "shear"},
               {"particles", {{"kind", kind}, {"radius", radius}, {"positions", positions_json(x)}, {"box", edge}}},
               {"flow", {{"viscosity", viscosity}}},
               {"run", {{"strain", 0.2}, {"block_strain", 0.04}, {"sample_every", 5}}}};
  user.merge_patch(changes);
  return user;
}

// n^3 particles on a simple cubic lattice of spacing d: every particle touches six others exactly
// (phi = pi / 6 = 0.524).
std::vector<Vec3> touching_lattice(int n) {
  std::vector<Vec3> x;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) x.emplace_back((i + 0.5) * diameter, (j + 0.5) * diameter, (k + 0.5) * diameter);
  return x;
}

const char* const kinds[] = {"bubble", "sphere"};

// The inertial integrator's estimate (physics.md 3): stable for dt below m / a_sq(h_min). Its Verlet
// takes the drag from the half-kicked velocities, so a drag mode of rate k = lambda / m maps
// v(n+3/2) = (1 - k dt) v(n+1/2): stable while k dt < 2. A pair held at the gap floor has
// lambda = 2 a_sq(h_min) + R0, hence dt < 2 m / (2 a_sq + R0), about m / a_sq(h_min).
double inertial_dt_limit(double density, double h_min_over_a = 0.01) {
  return particle_mass(density) / sphere_squeeze_at(h_min_over_a);
}

}  // namespace

TEST(ExtremeCases, DenseSuspensionsAtPhiHalfAndPointFiftyFiveRun) {
  for (const char* kind : kinds)
    for (double phi : {0.5, 0.55}) {
      const Json result = run_case(small_case(kind, phi, count));
      EXPECT_TRUE(ran_to_sensible_viscosity(result, suspension_range(kind, phi))) << kind << " phi " << phi;
    }
}

TEST(ExtremeCases, GapFloorDownToOneTenThousandthOfTheRadius) {
  for (const char* kind : kinds) {
    const Json result = run_case(small_case(kind, 0.45, count, {{"model", {{"h_min", 1e-4 * radius}}}}));
    EXPECT_TRUE(sensible_or_precise(result, suspension_range(kind, 0.45), std::string(kind) + " h_min 1e-4 a")) << kind;
  }
  // a_sq grows as 1 / h_min: the inertial limit drops to m / a_sq(1e-4 a), far below dt = 0.001.
  ASSERT_LT(inertial_dt_limit(1, 1e-4), 0.1 * 0.001);
  const Json inertial = run_case(
      small_case("sphere", 0.45, count, {{"model", {{"h_min", 1e-4 * radius}}}, {"run", {{"integrator", "inertial"}}}}));
  EXPECT_TRUE(failed_precisely(inertial));
}

TEST(ExtremeCases, InertialessIntegratorsRunAtTwiceThePapersTimeStep) {
  for (const char* kind : kinds)
    for (const char* integrator : {"euler", "midpoint"}) {
      const Json result =
          run_case(small_case(kind, 0.45, count, {{"run", {{"dt", 0.004}, {"integrator", integrator}}}}));
      EXPECT_TRUE(ran_to_sensible_viscosity(result, suspension_range(kind, 0.45))) << kind << " " << integrator;
    }
}

TEST(ExtremeCases, InertialSpheresFailAboveTheirStabilityLimitAndRunBelowIt) {
  const auto inertial = [](double dt, double density) {
    return run_case(small_case("sphere", 0.45, count,
                               {{"run", {{"dt", dt}, {"integrator", "inertial"}, {"density", density}, {"strain", 0.3}}}}));
  };
  EXPECT_TRUE(failed_precisely(inertial(0.004, 1))) << "dt 0.004 at density 1";
  // The limit is proportional to the mass: 1.5e-3 at density 1, 3.8e-4 at 0.25 (a = 0.6, mu = 2).
  for (double density : {1.0, 0.25}) {
    const double limit = inertial_dt_limit(density);
    EXPECT_TRUE(failed_precisely(inertial(1.3 * limit, density))) << "density " << density << " limit " << limit;
    EXPECT_TRUE(ran_to_sensible_viscosity(inertial(0.8 * limit, density), suspension_range("sphere", 0.45)))
        << "density " << density << " limit " << limit;
  }
}

TEST(ExtremeCases, InertialBubblesRunAtFourTimesThePapersTimeStep) {
  // Bubbles resist squeeze only logarithmically (a_sq = pi mu a [ln(a/h) + c0]): their limit is ~30x
  // the spheres', far above 0.004.
  const double bubble_squeeze = pi * viscosity * radius * (std::log(100.0) + 0.5407);
  ASSERT_GT(particle_mass(1) / bubble_squeeze, 10 * 0.004);
  const Json result = run_case(small_case("bubble", 0.45, count, {{"run", {{"dt", 0.004}, {"integrator", "inertial"}}}}));
  EXPECT_TRUE(ran_to_sensible_viscosity(result, suspension_range("bubble", 0.45)));
}

TEST(ExtremeCases, ElasticModulusZeroAndTenThousand) {
  for (double E : {0.0, 1e4}) {
    const Json result = run_case(small_case("bubble", 0.45, count, {{"model", {{"elastic", {{"E", E}}}}}}));
    EXPECT_TRUE(sensible_or_precise(result, suspension_range("bubble", 0.45), "E " + std::to_string(E))) << "E " << E;
  }
}

TEST(ExtremeCases, LennardJonesDepthZeroAndPointOne) {
  for (double epsilon : {0.0, 0.1}) {
    const Json result = run_case(small_case("bubble", 0.45, count, {{"model", {{"lj", {{"epsilon", epsilon}}}}}}));
    EXPECT_TRUE(sensible_or_precise(result, suspension_range("bubble", 0.45), "epsilon " + std::to_string(epsilon))) << "epsilon " << epsilon;
  }
}

TEST(ExtremeCases, LennardJonesRangeFromPointTwoToOneDiameter) {
  // sigma 0.2 d lets bubbles interpenetrate (its repulsion starts inside 0.23 d): cut short at 0.5 d.
  for (const Json& lj : {Json{{"sigma", 0.2 * diameter}, {"cutoff", 0.5 * diameter}}, Json{{"sigma", 1.0 * diameter}}}) {
    const Json result = run_case(small_case("bubble", 0.45, count, {{"model", {{"lj", lj}}}}));
    EXPECT_TRUE(sensible_or_precise(result, suspension_range("bubble", 0.45), "lj " + lj.dump())) << lj.dump();
  }
}

TEST(ExtremeCases, ShearRatesFromOneHundredthToTen) {
  // The strain per step gdot dt stays 0.001, as in the campaign.
  for (const char* kind : kinds)
    for (double rate : {0.01, 10.0}) {
      const Json result = run_case(
          small_case(kind, 0.45, count, {{"flow", {{"shear_rate", rate}}}, {"run", {{"dt", 0.001 / rate}}}}));
      EXPECT_TRUE(sensible_or_precise(result, suspension_range(kind, 0.45), std::string(kind) + " gdot " + std::to_string(rate))) << kind << " gdot " << rate;
    }
}

TEST(ExtremeCases, SingleParticleGivesTheDiluteLimitWithEveryIntegrator) {
  const double edge = 7.0;
  const double phi = sphere_volume(radius) / (edge * edge * edge);
  for (const char* kind : kinds)
    for (const char* integrator : {"euler", "midpoint", "inertial"}) {
      const Json result =
          run_case(inline_case(kind, {Vec3(3, 3, 3)}, edge, {{"run", {{"integrator", integrator}, {"dt", 0.004}}}}));
      ASSERT_EQ(result["status"], "ok") << kind << " " << integrator << " " << result["reason"];
      EXPECT_NEAR(result["eta_r"].get<double>(), 1 + stresslet_floor(kind, phi), 1e-12) << kind << " " << integrator;
    }
}

TEST(ExtremeCases, TwoParticlesStayNearTheDiluteLimit) {
  // Two particles 0.1 a apart in a box of 5 d: one lubricated pair adds to the two-particle stresslet
  // but cannot make a dilute suspension (phi = 0.008) dense: below 1 + 10 (2.5 phi).
  const double edge = 5 * diameter;
  const double phi = 2 * sphere_volume(radius) / (edge * edge * edge);
  for (const char* kind : kinds)
    for (const char* integrator : {"euler", "midpoint", "inertial"}) {
      const Json result = run_case(inline_case(kind, {Vec3(1, 2, 2), Vec3(1 + 0.7071 * (diameter + 0.1 * radius), 2 + 0.7071 * (diameter + 0.1 * radius), 2)},
                                               edge, {{"run", {{"integrator", integrator}}}}));
      EXPECT_TRUE(ran_to_sensible_viscosity(result, {1 + stresslet_floor(kind, phi), 1 + 25 * phi}))
          << kind << " " << integrator;
    }
}

TEST(ExtremeCases, ExactlyTouchingLatticeRunsOrFailsPrecisely) {
  const int n = 5;  // 125 particles, each touching six
  const double phi = pi / 6;
  for (const char* kind : kinds)
    for (const char* integrator : {"euler", "midpoint"}) {
      const Json result = run_case(inline_case(kind, touching_lattice(n), n * diameter, {{"run", {{"integrator", integrator}}}}));
      EXPECT_TRUE(sensible_or_precise(result, suspension_range(kind, phi), std::string(kind) + " lattice " + integrator)) << kind << " " << integrator;
    }
}

TEST(ExtremeCases, ExactOverlapInTheInputNamesThePairWithEveryIntegrator) {
  std::vector<Vec3> x = touching_lattice(5);  // 125 particles
  x.push_back(x[5]);                          // particle 125 sits exactly on particle 5
  for (const char* kind : kinds)
    for (const char* integrator : {"euler", "midpoint", "inertial"}) {
      const Json result = run_case(inline_case(kind, x, 5 * diameter, {{"run", {{"integrator", integrator}}}}));
      ASSERT_TRUE(failed_precisely(result)) << kind << " " << integrator;
      EXPECT_TRUE(std::regex_match(result["reason"].get<std::string>(), coincide_reason)) << result["reason"];
      EXPECT_NE(result["reason"].get<std::string>().find("particles 5 and 125 coincide"), std::string::npos)
          << result["reason"];
    }
}

TEST(ExtremeCases, DeepInputOverlapNamesThePairAndTheLimit) {
  // Bubbles may interpenetrate to 0.5 d, spheres to 0.9 d: 0.4 d fails both, at strain 0.
  std::vector<Vec3> x = touching_lattice(5);
  x.push_back(x[62] + Vec3(0, 0, 0.4 * diameter));  // 125 is 0.4 d from the centre particle 62, 0.6 d from 63
  for (const char* kind : kinds) {
    const Json result = run_case(inline_case(kind, x, 5 * diameter));
    ASSERT_TRUE(failed_precisely(result)) << kind;
    EXPECT_NE(result["reason"].get<std::string>().find("centre distance 0.4 d between particles 62 and 125 at strain 0"),
              std::string::npos)
        << result["reason"];
  }
}

// Engine defects found here (issue 7), now fixed; the tests keep them fixed.

// A run that fails after it has steady samples has no viscosity: eta_r and its error are null (the
// samples before a failure may be the instability's onset), the series stays for diagnosis.
TEST(ExtremeCases, RunThatFailsAfterSteadySamplesReportsNoViscosity) {
  // Inertialess spheres at 32x the paper's step: steps move neighbours through the contact repulsion's
  // range, and the overlap rule stops the run after some samples.
  const Json result = run_case(small_case(
      "sphere", 0.5, count,
      {{"run", {{"strain", 3}, {"steady_from", 0}, {"sample_every", 1}, {"dt", 0.064}, {"integrator", "euler"}}}}));
  ASSERT_TRUE(failed_precisely(result)) << result["reason"];
  EXPECT_GE(result["series"].size(), 2u);
  EXPECT_TRUE(result["eta_r"].is_null()) << result["eta_r"];
  EXPECT_TRUE(result["eta_r_stderr"].is_null()) << result["eta_r_stderr"];
}

// With the overlap rule off (run.max_overlap_distance 0) a blown-up inertial run used to end `ok` with
// eta_r ~1.5e10 (bubbles, dt 0.2) or fail as "particles 3 and 6 coincide" (spheres), a symptom. The
// engine now fails at the cause: the squeeze mode's k dt > 2 m, naming the pair.
TEST(ExtremeCases, BlownUpRunWithoutTheOverlapRuleFailsAsAnInstability) {
  const Json bubbles = run_case(small_case(
      "bubble", 0.45, count, {{"run", {{"strain", 2}, {"dt", 0.2}, {"integrator", "inertial"}, {"max_overlap_distance", 0}}}}));
  ASSERT_EQ(bubbles["status"], "failed") << bubbles["eta_r"];
  EXPECT_TRUE(std::regex_match(bubbles["reason"].get<std::string>(), unstable_step_reason)) << bubbles["reason"];
  const Json spheres = run_case(small_case(
      "sphere", 0.45, count, {{"run", {{"strain", 1}, {"dt", 0.01}, {"integrator", "inertial"}, {"max_overlap_distance", 0}}}}));
  ASSERT_EQ(spheres["status"], "failed");
  EXPECT_TRUE(std::regex_match(spheres["reason"].get<std::string>(), unstable_step_reason)) << spheres["reason"];
}
