// Direct forces between unequal particles (docs/polydispersity-laws.md): LJ sigma and cutoff scaled by
// (a_1 + a_2) / (2a), the elastic film at a_1 + a_2 + h_min with the contact radius
// a_12 = 2 a_1 a_2 / (a_1 + a_2), the repulsion on the surface gap; force = -d energy / dr, swap
// symmetry and the reduction to the one-radius law.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/interactions/direct_force.hpp"
#include "tests/interactions/interaction_fixtures.hpp"

namespace froth {
namespace {

using testing::bubble_case;
using testing::sphere_case;

const double a = testing::radius;  // the reference radius, 0.7
const double a_1 = 0.45, a_2 = 1.2;

std::unique_ptr<DirectForceLaw> only_law(const Case& c) {
  auto laws = make_direct_forces(c);
  EXPECT_EQ(laws.size(), 1u);
  return laws.empty() ? nullptr : std::move(laws.front());
}

void expect_force_is_minus_energy_gradient(const DirectForceLaw& law, double r, double b_1, double b_2, double scale) {
  const double dr = 1e-6 * r;
  const double numeric = -(law.energy(r + dr, b_1, b_2) - law.energy(r - dr, b_1, b_2)) / (2 * dr);
  EXPECT_NEAR(law.normal_force(r, b_1, b_2), numeric, 1e-6 * scale) << law.name() << " at r = " << r;
}

// Both orders of the pair, and the reference pair through the two-radius form.
void expect_swap_symmetric_and_reducing(const DirectForceLaw& law, const std::vector<double>& distances) {
  for (const double r : distances) {
    EXPECT_EQ(law.normal_force(r, a_1, a_2), law.normal_force(r, a_2, a_1)) << law.name() << " r " << r;
    EXPECT_EQ(law.energy(r, a_1, a_2), law.energy(r, a_2, a_1)) << law.name() << " r " << r;
  }
  EXPECT_EQ(law.cutoff(a_1, a_2), law.cutoff(a_2, a_1));
  for (const double r : {2 * a * 0.98, 2 * a * 1.001, 2 * a * 1.5}) {
    EXPECT_EQ(law.normal_force(r, a, a), law.normal_force(r)) << law.name();
    EXPECT_EQ(law.energy(r, a, a), law.energy(r)) << law.name();
  }
  EXPECT_EQ(law.cutoff(a, a), law.cutoff());
  // The reach the engine culls pairs with is the cutoff, affine in a_1 + a_2.
  for (const auto& [b_1, b_2] : {std::pair{a_1, a_2}, std::pair{a, a}, std::pair{0.2, 0.25}})
    EXPECT_NEAR(law.reach().at(b_1 + b_2), law.cutoff(b_1, b_2), 1e-14 * law.cutoff(b_1, b_2)) << law.name();
}

TEST(UnequalLennardJones96, SigmaAndCutoffScaleWithThePairsMeanDiameter) {
  const double eps = 0.3, sigma = 1.8 * a, cut = 2.5 * sigma;
  Case c = bubble_case("exact", "bubble", a);
  c.model.direct_forces["lj"] = {{"epsilon", eps}, {"sigma", sigma}, {"cutoff", cut}};
  const auto lj = only_law(c);
  ASSERT_TRUE(lj);
  const double scale = (a_1 + a_2) / (2 * a);
  const double s = sigma * scale;
  EXPECT_NEAR(lj->cutoff(a_1, a_2), cut * scale, 1e-14);
  EXPECT_NEAR(lj->energy(s, a_1, a_2), 0.0, 1e-14);
  EXPECT_NEAR(lj->normal_force(s, a_1, a_2), 12 * eps / s, 1e-12);
  for (const double r : {0.9 * s, 1.1447 * s, 1.6 * s, 2.4 * s}) {
    const double x = s / r;
    EXPECT_NEAR(lj->normal_force(r, a_1, a_2), 4 * eps / r * (9 * std::pow(x, 9) - 6 * std::pow(x, 6)), 1e-13);
    expect_force_is_minus_energy_gradient(*lj, r, a_1, a_2, 12 * eps / s);
  }
  EXPECT_EQ(lj->normal_force(cut * scale * (1 + 1e-12), a_1, a_2), 0.0);
  EXPECT_NE(lj->normal_force(cut * scale * (1 - 1e-6), a_1, a_2), 0.0);
  expect_swap_symmetric_and_reducing(*lj, {0.9 * s, 1.5 * s});
}

double elastic_formula(double E, double b_1, double b_2, double h_min, double delta_max, double r) {
  const double a_12 = 2 * b_1 * b_2 / (b_1 + b_2);
  const double delta = std::min((b_1 + b_2 + h_min - r) / 2, delta_max);
  return E * delta * std::sqrt(a_12 * (2 * h_min + delta));
}

TEST(UnequalElasticDeflection, FilmAtTheContactDistanceWithTheReducedContactRadius) {
  const double h_min = 0.01 * a, delta_max = 0.05 * a, E = 100;
  for (const std::string onset : {"film", "overlap"}) {
    Case c = bubble_case("exact", "bubble", a);
    c.model.direct_forces["elastic"] = {{"E", E}, {"delta_max", delta_max}, {"onset", onset}, {"sign", "repulsive"}};
    const auto law = only_law(c);
    ASSERT_TRUE(law);
    const double contact = a_1 + a_2;
    EXPECT_NEAR(law->cutoff(a_1, a_2), onset == "film" ? contact + h_min : contact, 1e-15) << onset;
    for (const double delta : {0.001 * a, 0.02 * a, 0.049 * a, 0.06 * a, 0.3 * a}) {
      const double r = contact + h_min - 2 * delta;
      if (r >= law->cutoff(a_1, a_2)) continue;
      EXPECT_NEAR(law->normal_force(r, a_1, a_2), elastic_formula(E, a_1, a_2, h_min, delta_max, r), 1e-12) << onset;
      EXPECT_EQ(law->at_cap(r, a_1, a_2), delta >= delta_max) << onset << " delta " << delta;
      expect_force_is_minus_energy_gradient(*law, r, a_1, a_2, 10.0);
    }
    EXPECT_NEAR(law->energy(law->cutoff(a_1, a_2) * (1 - 1e-12), a_1, a_2), 0.0, 1e-9);
    EXPECT_EQ(law->normal_force(contact + 1.5 * h_min, a_1, a_2), 0.0);
    expect_swap_symmetric_and_reducing(*law, {contact - 0.01 * a, contact - 0.3 * a});
  }
}

TEST(UnequalContactRepulsion, ActsOnTheSurfaceGapWithUnchangedStrengthAndRange) {
  const double A = 50, kappa = 50 / a, range = 0.12 * a;
  Case c = sphere_case("full", a);
  c.model.direct_forces["repulsion"] = {{"strength", A}, {"kappa", kappa}, {"range", range}};
  const auto law = only_law(c);
  ASSERT_TRUE(law);
  const double contact = a_1 + a_2;
  EXPECT_NEAR(law->cutoff(a_1, a_2), contact + range, 1e-15);
  for (const double h : {0.1 * a, 0.01 * a, 0.0, -0.03 * a}) {
    const double r = contact + h;
    EXPECT_NEAR(law->normal_force(r, a_1, a_2), A * std::exp(-kappa * h), 1e-12 * A * std::exp(-kappa * h));
    expect_force_is_minus_energy_gradient(*law, r, a_1, a_2, A * std::exp(-kappa * h));
  }
  EXPECT_EQ(law->normal_force(contact + range, a_1, a_2), 0.0);
  expect_swap_symmetric_and_reducing(*law, {contact + 0.02 * a, contact - 0.01 * a});
}

}  // namespace
}  // namespace froth
