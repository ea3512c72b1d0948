#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/interactions/direct_force.hpp"
#include "tests/interactions/interaction_fixtures.hpp"

namespace froth {
namespace {

using testing::bubble_case;
using testing::sphere_case;

std::unique_ptr<DirectForceLaw> only_law(const Case& c) {
  auto laws = make_direct_forces(c);
  EXPECT_EQ(laws.size(), 1u);
  return laws.empty() ? nullptr : std::move(laws.front());
}

// Force = -d energy / dr by central differences at r (away from any kink of the law).
void expect_force_is_minus_energy_gradient(const DirectForceLaw& law, double r, double scale) {
  const double dr = 1e-6 * r;
  const double numeric = -(law.energy(r + dr) - law.energy(r - dr)) / (2 * dr);
  EXPECT_NEAR(law.normal_force(r), numeric, 1e-6 * scale) << law.name() << " at r = " << r;
}

Case with_lj(double epsilon, double sigma, double cutoff) {
  Case c = bubble_case("exact", "bubble");
  c.model.direct_forces["lj"] = {{"epsilon", epsilon}, {"sigma", sigma}, {"cutoff", cutoff}};
  return c;
}

TEST(LennardJones96, ZeroEnergyAtSigmaWithTwelveEpsilonOverSigma) {
  const double eps = 0.3, s = 1.8 * 0.7;
  const auto lj = only_law(with_lj(eps, s, 2.5 * s));
  ASSERT_TRUE(lj);
  EXPECT_EQ(lj->name(), "lj");
  EXPECT_NEAR(lj->energy(s), 0.0, 1e-15);
  EXPECT_NEAR(lj->normal_force(s), 12 * eps / s, 1e-12);
}

TEST(LennardJones96, ForceVanishesAtCubeRootOfThreeHalvesSigmaThenAttracts) {
  const double eps = 0.3, s = 0.9 * 1.4;
  const auto lj = only_law(with_lj(eps, s, 2.5 * s));
  const double r0 = std::cbrt(1.5) * s;
  EXPECT_NEAR(r0 / s, 1.1447, 1e-4);
  EXPECT_NEAR(lj->normal_force(r0), 0.0, 1e-14);
  EXPECT_GT(lj->normal_force(0.99 * r0), 0.0);
  EXPECT_LT(lj->normal_force(1.01 * r0), 0.0);
  EXPECT_LT(lj->normal_force(2.0 * s), 0.0);
}

TEST(LennardJones96, FormulaInsideAndNothingBeyondTheCutoff) {
  const double eps = 0.3, s = 1.26, cut = 2.5 * s;
  const auto lj = only_law(with_lj(eps, s, cut));
  EXPECT_DOUBLE_EQ(lj->cutoff(), cut);
  for (const double r : {0.95 * s, 1.3 * s, 2.0 * s, 2.49 * s}) {
    const double x = s / r;
    EXPECT_NEAR(lj->normal_force(r), 4 * eps / r * (9 * std::pow(x, 9) - 6 * std::pow(x, 6)), 1e-13);
    EXPECT_NEAR(lj->energy(r), 4 * eps * (std::pow(x, 9) - std::pow(x, 6)), 1e-13);
    expect_force_is_minus_energy_gradient(*lj, r, 12 * eps / s);
  }
  EXPECT_EQ(lj->normal_force(cut), 0.0);
  EXPECT_EQ(lj->normal_force(1.1 * cut), 0.0);
  EXPECT_EQ(lj->energy(1.1 * cut), 0.0);
}

Case with_elastic(double a, const std::string& onset, const std::string& sign) {
  Case c = bubble_case("exact", "bubble", a);
  c.model.h_min = 0.01 * a;
  c.model.direct_forces["elastic"] = {{"E", 100}, {"delta_max", 0.05 * a}, {"onset", onset}, {"sign", sign}};
  return c;
}

double elastic_formula(double E, double a, double h_min, double delta_max, double r) {
  const double delta = std::min((2 * a + h_min - r) / 2, delta_max);
  return E * delta * std::sqrt(a * (2 * h_min + delta));
}

TEST(ElasticDeflection, FilmOnsetFormulaAndCap) {
  const double a = 1.3, h_min = 0.01 * a, delta_max = 0.05 * a, E = 100;
  const auto law = only_law(with_elastic(a, "film", "repulsive"));
  ASSERT_TRUE(law);
  EXPECT_EQ(law->name(), "elastic");
  EXPECT_DOUBLE_EQ(law->cutoff(), 2 * a + h_min);
  EXPECT_EQ(law->normal_force(2 * a + h_min), 0.0);
  EXPECT_EQ(law->energy(2 * a + 1.5 * h_min), 0.0);
  for (const double delta : {0.001 * a, 0.02 * a, 0.049 * a}) {
    const double r = 2 * a + h_min - 2 * delta;
    EXPECT_NEAR(law->normal_force(r), E * delta * std::sqrt(a * (2 * h_min + delta)), 1e-12);
    EXPECT_FALSE(law->at_cap(r));
  }
  const double cap = E * delta_max * std::sqrt(a * (2 * h_min + delta_max));
  for (const double delta : {0.051 * a, 0.2 * a, 0.6 * a}) {
    const double r = 2 * a + h_min - 2 * delta;
    EXPECT_NEAR(law->normal_force(r), cap, 1e-12);
    EXPECT_TRUE(law->at_cap(r));
  }
  EXPECT_FALSE(law->at_cap(2 * a + 2 * h_min));
}

TEST(ElasticDeflection, OverlapOnsetActsOnlyBelowContactWithTheSameDelta) {
  const double a = 0.7, h_min = 0.01 * a, delta_max = 0.05 * a, E = 100;
  const auto law = only_law(with_elastic(a, "overlap", "repulsive"));
  EXPECT_DOUBLE_EQ(law->cutoff(), 2 * a);
  EXPECT_EQ(law->normal_force(2 * a + 0.5 * h_min), 0.0);
  EXPECT_EQ(law->normal_force(2 * a), 0.0);
  for (const double r : {2 * a - 1e-9, 2 * a - 0.03 * a, 2 * a - 0.5 * a}) {
    EXPECT_NEAR(law->normal_force(r), elastic_formula(E, a, h_min, delta_max, r), 1e-12) << r;
  }
  EXPECT_EQ(law->energy(2 * a), 0.0);
}

TEST(ElasticDeflection, PublishedSignAttracts) {
  const double a = 0.7;
  const auto repulsive = only_law(with_elastic(a, "overlap", "repulsive"));
  const auto published = only_law(with_elastic(a, "overlap", "published"));
  for (const double r : {1.98 * a, 1.9 * a, 1.5 * a}) {
    EXPECT_GT(repulsive->normal_force(r), 0.0);
    EXPECT_DOUBLE_EQ(published->normal_force(r), -repulsive->normal_force(r));
    EXPECT_DOUBLE_EQ(published->energy(r), -repulsive->energy(r));
    EXPECT_EQ(published->at_cap(r), repulsive->at_cap(r));
  }
}

TEST(ElasticDeflection, ForceIsMinusEnergyGradientBelowAndBeyondTheCap) {
  const double a = 1.3;
  for (const std::string onset : {"film", "overlap"}) {
    for (const std::string sign : {"repulsive", "published"}) {
      const auto law = only_law(with_elastic(a, onset, sign));
      const double cap_r = 2 * a + 0.01 * a - 2 * 0.05 * a;
      for (const double r : {2 * a - 0.004 * a, cap_r + 0.01 * a, cap_r - 0.01 * a, 1.2 * a}) {
        if (r >= law->cutoff()) continue;
        expect_force_is_minus_energy_gradient(*law, r, 10.0);
      }
      // The energy is continuous (zero at onset) and grows through the cap.
      EXPECT_NEAR(law->energy(law->cutoff() * (1 - 1e-12)), 0.0, 1e-9);
      EXPECT_GT(std::abs(law->energy(cap_r - 0.1 * a)), std::abs(law->energy(cap_r)));
    }
  }
}

Case with_repulsion(double a, double strength, double kappa, double range) {
  Case c = sphere_case("full", a);
  c.model.direct_forces["repulsion"] = {{"strength", strength}, {"kappa", kappa}, {"range", range}};
  return c;
}

TEST(ContactRepulsion, YukawaColloidFormulaIncludingOverlap) {
  const double a = 1.3, A = 50, kappa = 50 / a, range = 0.12 * a;
  const auto law = only_law(with_repulsion(a, A, kappa, range));
  ASSERT_TRUE(law);
  EXPECT_EQ(law->name(), "repulsion");
  EXPECT_DOUBLE_EQ(law->cutoff(), 2 * a + range);
  for (const double h : {0.1 * a, 0.01 * a, 0.0, -0.01 * a, -0.05 * a}) {
    const double r = 2 * a + h;
    EXPECT_NEAR(law->normal_force(r), A * std::exp(-kappa * h), 1e-12 * A * std::exp(-kappa * h));
    expect_force_is_minus_energy_gradient(*law, r, A * std::exp(-kappa * h));
  }
  // Overlap grows as exp(kappa |h|).
  EXPECT_NEAR(law->normal_force(2 * a - 0.02 * a) / law->normal_force(2 * a), std::exp(kappa * 0.02 * a),
              1e-12);
  EXPECT_EQ(law->normal_force(2 * a + range), 0.0);
  EXPECT_EQ(law->energy(2 * a + 1.5 * range), 0.0);
}

TEST(DirectForceRegistry, OnlyActiveLawsInOrder) {
  Case c = bubble_case("exact", "bubble", 0.7);
  EXPECT_TRUE(make_direct_forces(c).empty());
  c.model.direct_forces["lj"] = {{"epsilon", 0.0}, {"sigma", 1.26}, {"cutoff", 3.15}};
  c.model.direct_forces["elastic"] = {{"E", 0.0}, {"delta_max", 0.035}, {"onset", "film"}, {"sign", "repulsive"}};
  c.model.direct_forces["repulsion"] = {{"strength", 0.0}, {"kappa", 70}, {"range", 0.084}};
  EXPECT_TRUE(make_direct_forces(c).empty()) << "zero strength is off";
  c.model.direct_forces["lj"]["epsilon"] = 0.008;
  c.model.direct_forces["elastic"]["E"] = 100;
  c.model.direct_forces["repulsion"]["strength"] = 50;
  const auto laws = make_direct_forces(c);
  ASSERT_EQ(laws.size(), 3u);
  EXPECT_EQ(laws[0]->name(), "lj");
  EXPECT_EQ(laws[1]->name(), "elastic");
  EXPECT_EQ(laws[2]->name(), "repulsion");
}

TEST(DirectForceRegistry, BadElasticOptionsNameTheirPath) {
  Case c = with_elastic(0.7, "touch", "repulsive");
  try {
    make_direct_forces(c);
    FAIL() << "expected CaseError";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "model.elastic.onset");
  }
}

}  // namespace
}  // namespace froth
