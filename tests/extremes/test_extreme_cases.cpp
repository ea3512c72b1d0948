// Every combination of campaigns/extremes.json at small size (N 64-100, strain 0.2-0.3) through the
// real shear scene: each runs to a bounded eta_r or fails with a reason naming the pair, step or
// strain. Where the physics fixes the outcome (inertial stability, coincident input) it is asserted.
#include "tests/extremes/extremes_fixtures.hpp"

#include <map>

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

// The same small case at its defaults (phi 0.45): what each extreme below is compared with. Run
// once per kind.
const Json& default_result(const std::string& kind) {
  static std::map<std::string, Json> cache;
  auto it = cache.find(kind);
  if (it == cache.end()) it = cache.emplace(kind, run_case(small_case(kind, 0.45, count))).first;
  return it->second;
}

double part(const Json& result, const std::string& name) { return result["eta_r_parts"][name].get<double>(); }
double direct_parts(const Json& result) { return part(result, "lj") + part(result, "elastic") + part(result, "repulsion"); }
int overlapping_pairs(const Json& result) { return result["overlaps"]["max_overlapping_pairs"].get<int>(); }

}  // namespace

// Dense suspensions run, and their order is the model's: eta_r rises with phi (more pairs, closer),
// and spheres lie above bubbles at each phi (a 1/h squeeze and slide and pump against a logarithmic
// squeeze only, a rigid far field of 2.5x the bubble stresslet).
TEST(ExtremeCases, DenseSuspensionsAtPhiHalfAndPointFiftyFiveRun) {
  std::map<std::string, std::map<double, double>> eta;
  for (const char* kind : kinds)
    for (double phi : {0.5, 0.55}) {
      const Json result = run_case(small_case(kind, phi, count));
      ASSERT_TRUE(ran_to_sensible_viscosity(result, suspension_range(kind, phi))) << kind << " phi " << phi;
      eta[kind][phi] = result["eta_r"].get<double>();
    }
  for (const char* kind : kinds) EXPECT_GT(eta[kind][0.55], eta[kind][0.5]) << kind;
  for (double phi : {0.5, 0.55}) EXPECT_GT(eta["sphere"][phi], eta["bubble"][phi]) << phi;
}

// h_min 1e-4 a raises the coefficient only of pairs closer than the default floor 0.01 a, so it
// can only add dissipation (the lubrication part grows) and bounds how much:
// - bubbles interpenetrate, and every overlapping pair sits at the floor: a_sq = pi mu a (L + c0)
//   grows from ln(100) + c0 to at most ln(10^4) + c0, a factor (9.21 + 0.54) / (4.61 + 0.54) = 1.89;
// - spheres: a_sq ~ 6 pi mu a^2 / (4 h) closes every approach below 0.01 a a hundred times more
//   slowly; over strain 0.2 no pair reaches contact (the default floor lets 11 pairs overlap).
// The inertial integrator fails at its stability limit m / a_sq(1e-4 a), far below dt.
TEST(ExtremeCases, GapFloorDownToOneTenThousandthOfTheRadius) {
  const double c0 = 2 * (euler_gamma + std::log(2.0)) - 2;
  const double bubble_bound = (std::log(1e4) + c0) / (std::log(100.0) + c0);
  for (const char* kind : kinds) {
    const Json result = run_case(small_case(kind, 0.45, count, {{"model", {{"h_min", 1e-4 * radius}}}}));
    ASSERT_TRUE(ran_to_sensible_viscosity(result, suspension_range(kind, 0.45))) << kind;
    const double ratio = part(result, "lubrication") / part(default_result(kind), "lubrication");
    EXPECT_GT(ratio, 1.0) << kind;
    if (std::string(kind) == "bubble") {
      EXPECT_LE(ratio, bubble_bound);
    } else {
      EXPECT_GT(overlapping_pairs(default_result(kind)), 0);
      EXPECT_EQ(overlapping_pairs(result), 0);
    }
  }
  ASSERT_LT(inertial_dt_limit(1, 1e-4), 0.1 * 0.001);
  const Json inertial = run_case(
      small_case("sphere", 0.45, count, {{"model", {{"h_min", 1e-4 * radius}}}, {"run", {{"integrator", "inertial"}}}}));
  EXPECT_TRUE(failed_precisely(inertial));
  EXPECT_TRUE(std::regex_match(inertial["reason"].get<std::string>(), unstable_step_reason)) << inertial["reason"];
}
// At 4x the paper's step the inertialess integrators still follow the dt = 0.001 trajectory closely
// enough for eta_r over strain 0.2: the truncation error (O(dt) euler, O(dt^2) midpoint; see
// tests/integrators) leaves both within 5 % of eta_r - 1 of the default run (measured 0.14 % bubbles,
// 0.4 % spheres; the rest is the trajectories' divergence, not the order).
TEST(ExtremeCases, InertialessIntegratorsRunAtTwiceThePapersTimeStep) {
  for (const char* kind : kinds) {
    const double reference = default_result(kind)["eta_r"].get<double>();
    std::map<std::string, double> error;
    for (const char* integrator : {"euler", "midpoint"}) {
      const Json result =
          run_case(small_case(kind, 0.45, count, {{"run", {{"dt", 0.004}, {"integrator", integrator}}}}));
      ASSERT_TRUE(ran_to_sensible_viscosity(result, suspension_range(kind, 0.45))) << kind << " " << integrator;
      error[integrator] = std::abs(result["eta_r"].get<double>() - reference);
      RecordProperty(std::string(kind) + "_" + integrator + "_dt0.004_difference", std::to_string(error[integrator]));
      EXPECT_LE(error[integrator], 0.05 * (reference - 1)) << kind << " " << integrator;
    }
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
  // Their Stokes number m gdot / (4 pi mu a) is 0.06: velocities lag the inertialess ones by about
  // that fraction of a relaxation, so eta_r stays within 10 % of eta_r - 1 of the inertialess
  // default (measured 0.7 %; LAMMPS lubricate/lubricateU differ by 0.01 at phi 0.3, physics.md 12).
  const Json result = run_case(small_case("bubble", 0.45, count, {{"run", {{"dt", 0.004}, {"integrator", "inertial"}}}}));
  ASSERT_TRUE(ran_to_sensible_viscosity(result, suspension_range("bubble", 0.45)));
  const double reference = default_result("bubble")["eta_r"].get<double>();
  RecordProperty("inertial_bubble_difference", std::to_string(result["eta_r"].get<double>() - reference));
  EXPECT_LE(std::abs(result["eta_r"].get<double>() - reference), 0.1 * (reference - 1));
}

// E 0 resolves to no elastic force: its part is 0 and eta_r moves from the default (E 100) by about
// that part (removing a force whose own stress part is P moves eta_r by -P plus the structure's
// response, small at a force/viscous ratio of 0.48 / 13.6). E 10^4 caps the film force at 48, over
// 3x the viscous scale 6 pi mu a^2 gdot = 13.6: the film holds (overlaps shallower than at E 100)
// and the elastic part is at least 10x the default's (100x the force on fewer deflected pairs).
// Inertialess steps stay stable: the film stiffness over the floored squeeze, ~20 per unit time,
// times dt is 0.02.
TEST(ExtremeCases, ElasticModulusZeroAndTenThousand) {
  const Json& base = default_result("bubble");
  const Json off = run_case(small_case("bubble", 0.45, count, {{"model", {{"elastic", {{"E", 0.0}}}}}}));
  ASSERT_TRUE(ran_to_sensible_viscosity(off, suspension_range("bubble", 0.45)));
  EXPECT_EQ(part(off, "elastic"), 0.0);
  EXPECT_GT(part(base, "elastic"), 0.0);
  EXPECT_LE(std::abs(off["eta_r"].get<double>() - base["eta_r"].get<double>()), 2 * part(base, "elastic"));
  const Json stiff = run_case(small_case("bubble", 0.45, count, {{"model", {{"elastic", {{"E", 1e4}}}}}}));
  ASSERT_TRUE(ran_to_sensible_viscosity(stiff, suspension_range("bubble", 0.45)));
  EXPECT_GT(part(stiff, "elastic"), 10 * part(base, "elastic"));
  EXPECT_GT(stiff["min_gap"].get<double>(), base["min_gap"].get<double>());
}
// epsilon 0 resolves to no LJ: its part is 0. epsilon 0.1 is 12.5x the default 0.008; at gdot 1
// its peak force (12 eps / sigma = 1.1) is still below a tenth of the viscous scale, so the structure
// barely changes and the LJ part scales with epsilon: between 6x and 25x the default's.
TEST(ExtremeCases, LennardJonesDepthZeroAndPointOne) {
  const Json& base = default_result("bubble");
  const Json off = run_case(small_case("bubble", 0.45, count, {{"model", {{"lj", {{"epsilon", 0.0}}}}}}));
  ASSERT_TRUE(ran_to_sensible_viscosity(off, suspension_range("bubble", 0.45)));
  EXPECT_EQ(part(off, "lj"), 0.0);
  const Json deep = run_case(small_case("bubble", 0.45, count, {{"model", {{"lj", {{"epsilon", 0.1}}}}}}));
  ASSERT_TRUE(ran_to_sensible_viscosity(deep, suspension_range("bubble", 0.45)));
  ASSERT_GT(part(base, "lj"), 0.0);
  const double ratio = part(deep, "lj") / part(base, "lj");
  EXPECT_GE(ratio, 6.0);
  EXPECT_LE(ratio, 25.0);
}
// sigma 0.2 d cut at 0.5 d: no pair ever comes that close (the overlap rule stops bubbles at 0.5 d),
// so the LJ never acts and the run is exactly the epsilon-0 run. sigma 1 d: the LJ repels below
// 1.14 d, on every close pair; with epsilon 0.008 its force stays far below the viscous scale, so it
// adds a small part of either sign at most a few times the default LJ part's size (sigma 0.9 d).
TEST(ExtremeCases, LennardJonesRangeFromPointTwoToOneDiameter) {
  const Json off = run_case(small_case("bubble", 0.45, count, {{"model", {{"lj", {{"epsilon", 0.0}}}}}}));
  const Json short_range = run_case(
      small_case("bubble", 0.45, count, {{"model", {{"lj", {{"sigma", 0.2 * diameter}, {"cutoff", 0.5 * diameter}}}}}}));
  ASSERT_TRUE(ran_to_sensible_viscosity(short_range, suspension_range("bubble", 0.45)));
  EXPECT_EQ(part(short_range, "lj"), 0.0);
  EXPECT_EQ(short_range["eta_r"].get<double>(), off["eta_r"].get<double>());
  const Json wide = run_case(small_case("bubble", 0.45, count, {{"model", {{"lj", {{"sigma", 1.0 * diameter}}}}}}));
  ASSERT_TRUE(ran_to_sensible_viscosity(wide, suspension_range("bubble", 0.45)));
  EXPECT_NE(part(wide, "lj"), 0.0);
  EXPECT_LE(std::abs(part(wide, "lj")), 5 * std::abs(part(default_result("bubble"), "lj")));
}
// Stokes flow is linear: without direct forces eta_r at fixed strain per step does not depend on
// gdot. Direct forces are absolute, so their strength relative to the viscous scale goes as
// 1 / gdot, and at a fixed structure their stress part over mu gdot as 1 / gdot too:
// - gdot 10: the direct parts shrink to about a tenth (0.05-0.2 allows the structure's change) and
//   the hydrodynamic rest (lubrication) is that of gdot 1 within the structure's change (5 %
//   bubbles, 20 % spheres, whose repulsion holds fewer pairs apart);
// - gdot 0.01: the direct forces win: the bubbles' film and LJ, the spheres' repulsion, hold the
//   particles apart (fewer overlaps than at gdot 1; none for spheres) and their parts grow over
//   10x (bubbles) and 2x (spheres, already the largest direct part at gdot 1).
TEST(ExtremeCases, ShearRatesFromOneHundredthToTen) {
  for (const char* kind : kinds) {
    const Json& base = default_result(kind);
    const auto at = [&](double rate) {
      return run_case(small_case(kind, 0.45, count, {{"flow", {{"shear_rate", rate}}}, {"run", {{"dt", 0.001 / rate}}}}));
    };
    const Json fast = at(10.0), slow = at(0.01);
    ASSERT_TRUE(ran_to_sensible_viscosity(fast, suspension_range(kind, 0.45))) << kind;
    ASSERT_TRUE(ran_to_sensible_viscosity(slow, suspension_range(kind, 0.45))) << kind;
    const double fast_ratio = direct_parts(fast) / direct_parts(base);
    EXPECT_GE(fast_ratio, 0.05) << kind;
    EXPECT_LE(fast_ratio, 0.2) << kind;
    const bool bubble = std::string(kind) == "bubble";
    EXPECT_NEAR(part(fast, "lubrication"), part(base, "lubrication"), (bubble ? 0.05 : 0.2) * part(base, "lubrication"))
        << kind;
    EXPECT_GT(direct_parts(slow), (bubble ? 10 : 2) * direct_parts(base)) << kind;
    EXPECT_LT(overlapping_pairs(slow), overlapping_pairs(base)) << kind;
    if (!bubble) {
      EXPECT_EQ(overlapping_pairs(slow), 0);
    }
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

// Two particles 0.1 a apart on the extensional axis n = (1, 1, 0) / sqrt 2 (defaults otherwise:
// spheres `full` with the repulsion, bubbles `exact` with LJ). There P E n = 0 (no slide, no spin)
// and n E n = gdot / 2, so only the squeeze acts: with U'_1 = -s n = -U'_2, force balance on 1,
// R0 s + 2 a_sq s + 2 a_sq l e - F = 0 (e = n E n, l = r/2, F the direct force, > 0 repulsive), gives
// s = (F - 2 a_sq l e) / (R0 + 2 a_sq), the pair force on 1 f = a_sq (2 s + 2 l e) n - F n, and
// Sigma_xy = r n_x f_y / V. The solved lubrication force never exceeds the bare drive 2 a_sq l e (the
// force at U' = 0). As the pair separates along the extensional axis and turns towards x, a_sq and
// n_x n_y fall while r l grows by under 5 % over strain 0.2, so the lubrication part of any sample
// stays below 1.05 x the initial bare drive's r a_sq l e / V. The repulsion (spheres) falls faster
// than the drive as the gap opens, so the net pair stress may rise a little above the first
// evaluation (it does for spheres); the bound is on the lubrication alone.
struct TwoBodyExpectation {
  double first_evaluation;  // eta_r at the solved X' (euler, midpoint)
  double drive_bound;       // 1 + stresslet + 1.05 x the bare drive's part: above every sample
  double dilute;            // 1 + the two particles' stresslet
};

TwoBodyExpectation two_body_expectation(const std::string& kind, double gap, double edge) {
  const double a = radius, mu = viscosity, gdot = 1.0, V = edge * edge * edge;
  const double phi = 2 * sphere_volume(a) / V;
  const double r = 2 * a + gap, xi = gap / a, L = std::log(1 / xi);
  const bool sphere = kind == "sphere";
  const double drag = (sphere ? 6 : 4) * pi * mu * a * (1 + 2.725 * phi - 6.583 * phi * phi);
  const double a_sq = sphere ? 6 * pi * mu * a * (1 / (4 * xi) + 0.225 * L + 3.0 / 112.0 * xi * L)
                             : pi * mu * a * (L + 2 * (euler_gamma + std::log(2.0)) - 2);  // c0 with R0 = 4 pi mu a
  double F = 0;
  if (sphere) {
    F = 50 * std::exp(-(50 / a) * gap);  // repulsion defaults: A 50, kappa 50 / a, range 0.12 a > gap
  } else {
    const double eps = 0.008, s_lj = 1.8 * a;  // LJ defaults (cut 2.5 sigma > r)
    F = 4 * eps / r * (9 * std::pow(s_lj / r, 9) - 6 * std::pow(s_lj / r, 6));
  }
  const double e = gdot / 2, l = r / 2;
  const double s = (F - 2 * a_sq * l * e) / (drag + 2 * a_sq);
  const double dilute = 1 + stresslet_floor(kind, phi);
  const double scale = mu * gdot * V;
  // n_x n_y = 1/2: Sigma_xy = r f_n / 2 / V
  return {dilute + r * (a_sq * (2 * s + 2 * l * e) - F) / 2 / scale, dilute + 1.05 * r * a_sq * 2 * l * e / 2 / scale,
          dilute};
}

TEST(ExtremeCases, TwoParticlesStayNearTheDiluteLimit) {
  const double edge = 5 * diameter, gap = 0.1 * radius;
  const double c = std::sqrt(0.5) * (diameter + gap);
  for (const char* kind : kinds) {
    const TwoBodyExpectation expected = two_body_expectation(kind, gap, edge);
    for (const char* integrator : {"euler", "midpoint", "inertial"}) {
      const Json result = run_case(inline_case(kind, {Vec3(1, 2, 2), Vec3(1 + c, 2 + c, 2)}, edge,
                                               {{"run", {{"integrator", integrator}}}}));
      ASSERT_TRUE(ran_to_sensible_viscosity(result, {expected.dilute, expected.drive_bound})) << kind << " " << integrator;
      if (std::string(integrator) != "inertial") {
        const double first = result["series"][0][1].get<double>();
        EXPECT_NEAR(first, expected.first_evaluation, 1e-6 * expected.first_evaluation) << kind << " " << integrator;
      }
    }
  }
}

// The exactly touching simple cubic lattice (phi = pi / 6) at strain 0: every site is a centre of
// inversion, under which U' is odd and E_inf even, so U' = 0; the torques of the x and y pairs
// cancel, so W' = 0 too. Then the squeeze has no drive on any pair (n E n = 0 along the axes), direct
// forces along the axes have no xy virial and the diagonal shells cancel in n_x n_y. Bubbles (squeeze
// only) are left with the stresslet: eta_r = 1 + phi (1 + 3.64 phi - 6.95 phi^2). Spheres keep the
// slide of the N pairs along x: f_y = a_sh l gdot on a lever l = a at the floored gap (xi = 0.01),
// Sigma_xy = N 2a a_sh a gdot / V, i.e. eta_r = 1 + stresslet + (3/2) phi ln(1/xi). After strain 0
// the lattice deforms and eta_r changes, but it stays bounded and finite.
TEST(ExactlyTouchingLattice, StartsAtTheViscosityTheSymmetryGives) {
  const int n = 5;  // 125 particles, each touching six
  const double phi = pi / 6;
  for (const char* kind : kinds) {
    const double expected = 1 + stresslet_floor(kind, phi) + (std::string(kind) == "sphere" ? 1.5 * phi * std::log(100.0) : 0.0);
    for (const char* integrator : {"euler", "midpoint"}) {
      const Json result = run_case(inline_case(kind, touching_lattice(n), n * diameter, {{"run", {{"integrator", integrator}}}}));
      ASSERT_TRUE(ran_to_sensible_viscosity(result, suspension_range(kind, phi))) << kind << " " << integrator;
      EXPECT_NEAR(result["series"][0][1].get<double>(), expected, 1e-6 * expected) << kind << " " << integrator;
    }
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
