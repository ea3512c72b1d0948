// froth's first step against numbers computed outside the engine: tests/reference/froth_reference.py
// implements physics.md 2-7 and 9 separately (numpy, dense solve) for six small fixed configurations
// that cover every lubrication model (`full`, `lammps`, `published` spheres; `exact`, `published`
// bubbles), both far fields, both gap-floor modes, LJ 9-6, elastic (both onset and sign variants) and
// the repulsion, with radius != 1/2, mu != 1, gdot != 1 and pairs across the Lees-Edwards boundary at
// a nonzero shift. The data are frozen in tests/reference/data/first_step.json (regenerate with
// `/usr/bin/python3 tests/reference/froth_reference.py`).
//
// Two evaluations per configuration:
//  * `solve`: the inertialess first step (euler), solved to a relative residual of 1e-14 (the cases
//    set solver.tolerance), so X' and the stress must match the dense solve to 1e-10;
//  * `explicit`: forces and torques at imposed disturbance velocities and spins, what the `inertial`
//    integrator evaluates (run with dt = 0: the kick and drift vanish, only the evaluation remains).
// Everything is compared normwise: max |froth - reference| over a quantity's components, divided by
// the largest reference component of that quantity. This is what catches a factor 2 or a sign in the
// pair virial, which the engine-against-itself stress tests cannot.
#include <fstream>

#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

constexpr double tolerance = 1e-10;

Json reference_data() {
  std::ifstream in(std::string(FROTH_SOURCE_DIR) + "/tests/reference/data/first_step.json");
  if (!in) throw std::runtime_error("tests/reference/data/first_step.json is missing");
  return Json::parse(in);
}

Vec3 vec3(const Json& j) { return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); }

Mat3 mat3(const Json& j) {
  Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = j[r][c].get<double>();
  return m;
}

// max |actual - expected| / max |expected| over the components.
struct Normwise {
  double largest_difference = 0;
  double largest_reference = 0;
  void add(double actual, double expected) {
    largest_difference = std::max(largest_difference, std::abs(actual - expected));
    largest_reference = std::max(largest_reference, std::abs(expected));
  }
  void add(const Vec3& actual, const Vec3& expected) {
    for (int k = 0; k < 3; ++k) add(actual(k), expected(k));
  }
  void add(const Mat3& actual, const Mat3& expected) {
    for (int k = 0; k < 9; ++k) add(actual(k), expected(k));
  }
  double relative() const { return largest_difference / largest_reference; }
};

void expect_normwise(const Normwise& n, const std::string& what) {
  EXPECT_GT(n.largest_reference, 0) << what << ": the reference is zero, the comparison tests nothing";
  EXPECT_LE(n.relative(), tolerance) << what << ": max difference " << n.largest_difference << " against "
                                     << n.largest_reference;
}

struct Configuration {
  std::string name;
  Case c;
  LeesEdwardsBox box;
  Positions positions;
  const Json* entry;
};

Configuration configuration(const Json& entry) {
  const Case c = load_case(entry.at("case"));
  LeesEdwardsBox box = box_of(c);
  box.set_strain(entry.at("initial_strain").get<double>());
  Positions x;
  for (const Json& p : entry.at("case").at("particles").at("positions")) x.push_back(vec3(p));
  return {entry.at("name").get<std::string>(), c, box, x, &entry};
}

// The stress parts (each Sigma, before mu gdot) against the reference's, all relative to the largest
// reference component over every part; an active law without pairs in range has a zero part.
void expect_stress_parts(const StressParts& froth_parts, const Json& reference, const std::string& what) {
  std::map<std::string, Mat3> mine = froth_parts.direct;
  mine["stresslet"] = froth_parts.stresslet;
  mine["lubrication"] = froth_parts.lubrication;
  Normwise all;
  for (const auto& [name, expected] : reference.at("stress_parts").items()) {
    ASSERT_TRUE(mine.count(name)) << what << ": froth has no stress part " << name;
    all.add(mine[name], mat3(expected));
  }
  for (const auto& [name, part] : mine)
    if (!reference.at("stress_parts").contains(name)) all.add(part, Mat3::Zero().eval());
  expect_normwise(all, what + " stress parts");
  for (const auto& [name, expected] : reference.at("stress_parts").items()) {
    Normwise one;
    one.add(mine[name], mat3(expected));
    // each part on its own too, against its own size: a small part (LJ) must be right as well
    EXPECT_LE(one.largest_difference, 1e-9 * one.largest_reference + 1e-13 * all.largest_reference)
        << what << " stress part " << name;
  }
}

void expect_eta_parts(const StressParts& parts, const Case& c, const Json& reference, const std::string& what) {
  const double scale = c.flow.viscosity * c.flow.shear_rate;
  const double eta = 1.0 + parts.total()(0, 1) / scale;
  EXPECT_NEAR(eta, reference.at("eta_r").get<double>(), tolerance * std::abs(reference.at("eta_r").get<double>()))
      << what << " eta_r";
  const Json& ref = reference.at("eta_r_parts");
  EXPECT_NEAR(parts.lubrication(0, 1) / scale, ref.at("lubrication").get<double>(), tolerance) << what;
  EXPECT_NEAR(parts.stresslet(0, 1) / scale, ref.at("stresslet").get<double>(), tolerance) << what;
  for (const auto& [name, sigma] : parts.direct)
    EXPECT_NEAR(sigma(0, 1) / scale, ref.contains(name) ? ref.at(name).get<double>() : 0.0, tolerance)
        << what << " " << name;
}

void expect_particle_stress(const std::vector<Mat3>& sigma, const Json& reference, const std::string& what) {
  const Json& ref = reference.at("particle_stress");
  ASSERT_EQ(sigma.size(), ref.size());
  Normwise n;
  for (std::size_t i = 0; i < sigma.size(); ++i) n.add(sigma[i], mat3(ref[i]));
  expect_normwise(n, what + " per-particle stress");
}

const Json& data() {
  static const Json document = reference_data();
  return document;
}

class FrozenReference : public ::testing::TestWithParam<int> {};

TEST_P(FrozenReference, FirstInertialessStepMatchesTheDenseSolve) {
  const Json& entry = data().at("configurations").at(GetParam());
  const Configuration k = configuration(entry);
  const Json& reference = entry.at("solve");
  Dynamics d(k.c, k.box, k.positions);
  const SolveReport report = d.step();
  ASSERT_TRUE(report.converged) << k.name;

  Normwise u;
  for (std::size_t i = 0; i < k.positions.size(); ++i) u.add(d.velocities()[i], vec3(reference.at("velocities")[i]));
  expect_normwise(u, k.name + " U'");
  if (reference.contains("spins")) {
    Normwise w;
    for (std::size_t i = 0; i < k.positions.size(); ++i) w.add(d.spins()[i], vec3(reference.at("spins")[i]));
    expect_normwise(w, k.name + " W'");
  }
  expect_stress_parts(d.stress(), reference, k.name);
  expect_eta_parts(d.stress(), k.c, reference, k.name);
  expect_particle_stress(d.particle_stress(), reference, k.name);

  // Euler's step: x += (u_inf(x) + U') dt, u_inf = gdot y e_x (physics.md 3), compared through the
  // minimum image of the advanced box (wrapping may move a particle across a face).
  LeesEdwardsBox advanced = k.box;
  advanced.advance(k.c.run.dt);
  Normwise moved;
  for (std::size_t i = 0; i < k.positions.size(); ++i) {
    const Vec3 velocity = vec3(reference.at("velocities")[i]) + Vec3(k.c.flow.shear_rate * k.positions[i].y(), 0, 0);
    const Vec3 expected = k.positions[i] + k.c.run.dt * velocity;
    moved.add(Vec3(advanced.minimum_image(d.positions()[i] - expected)), Vec3::Zero().eval());
  }
  EXPECT_LE(moved.largest_difference, 1e-13 * k.c.particles.box_lengths[0]) << k.name << " positions after the step";
}

TEST_P(FrozenReference, ForcesAtImposedVelocitiesMatchTheReference) {
  const Json& entry = data().at("configurations").at(GetParam());
  Configuration k = configuration(entry);
  const Json& reference = entry.at("explicit");
  Case explicit_case = k.c;
  explicit_case.run.integrator = "inertial";
  explicit_case.run.dt = 0;  // velocity Verlet without kick and drift: one force evaluation at (x, X')
  Dynamics d(explicit_case, k.box, k.positions);
  const int dof = k.c.is_bubble() ? 3 : 6;
  const std::size_t n = k.positions.size();
  const Json& imposed = entry.at("imposed");
  DynamicsState state = d.state();
  for (std::size_t i = 0; i < n; ++i) {
    state.velocities[i] = Vec3(imposed[dof * i], imposed[dof * i + 1], imposed[dof * i + 2]);
    if (dof == 6) state.spins[i] = Vec3(imposed[dof * i + 3], imposed[dof * i + 4], imposed[dof * i + 5]);
  }
  state.integrator_memory = Eigen::VectorXd::Zero(dof * n);  // no start-up evaluation
  d.restore(state);
  d.step();

  // The integrator stores accelerations: F / m - gdot U'_y e_x and T / I (physics.md 3).
  const double mass = k.c.run.density * sphere_volume(k.c.particles.radius);
  const double moment = 0.4 * mass * k.c.particles.radius * k.c.particles.radius;
  const Eigen::VectorXd& a = d.state().integrator_memory;
  Normwise f, t;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 force = a.segment<3>(dof * i);
    force.x() += k.c.flow.shear_rate * state.velocities[i].y();
    f.add(Vec3(mass * force), vec3(reference.at("forces")[i]));
    if (dof == 6) t.add(Vec3(moment * a.segment<3>(dof * i + 3)), vec3(reference.at("torques")[i]));
  }
  expect_normwise(f, k.name + " forces");
  if (dof == 6) expect_normwise(t, k.name + " torques");
  expect_stress_parts(d.stress(), reference, k.name + " explicit");
  expect_eta_parts(d.stress(), k.c, reference, k.name + " explicit");
  expect_particle_stress(d.particle_stress(), reference, k.name + " explicit");
}

std::string configuration_name(const ::testing::TestParamInfo<int>& info) {
  return data().at("configurations").at(info.param).at("name").get<std::string>();
}

INSTANTIATE_TEST_SUITE_P(Configurations, FrozenReference, ::testing::Range(0, 6), configuration_name);

TEST(FrozenReferenceData, CoversEveryModelAndTheLeesEdwardsShift) {
  std::set<std::string> models, floors, far_fields, laws, elastic_variants;
  for (const Json& entry : data().at("configurations")) {
    const Case c = load_case(entry.at("case"));
    models.insert((c.is_bubble() ? "bubble " + c.model.bubble_squeeze : "sphere " + c.model.lubrication));
    floors.insert(c.model.gap_floor);
    far_fields.insert(c.model.far_field);
    if (const Json* elastic = c.model.direct_force("elastic"))
      elastic_variants.insert(elastic->at("onset").get<std::string>() + "/" + elastic->at("sign").get<std::string>());
    for (const auto& [name, value] : entry.at("solve").at("eta_r_parts").items())
      if (value.get<double>() != 0) laws.insert(name);
    EXPECT_NE(std::fmod(entry.at("initial_strain").get<double>() * c.particles.box_lengths[1],
                        c.particles.box_lengths[0]), 0.0);
  }
  EXPECT_EQ(data().at("configurations").size(), 6u);
  EXPECT_EQ(models, (std::set<std::string>{"sphere full", "sphere lammps", "sphere published", "bubble exact",
                                           "bubble published"}));
  EXPECT_EQ(floors, (std::set<std::string>{"always", "overlap"}));
  EXPECT_EQ(far_fields, (std::set<std::string>{"rigid", "bubble"}));
  EXPECT_EQ(elastic_variants, (std::set<std::string>{"film/repulsive", "overlap/published"}));
  EXPECT_EQ(laws, (std::set<std::string>{"solvent", "stresslet", "lubrication", "lj", "elastic", "repulsion"}));
}

}  // namespace
