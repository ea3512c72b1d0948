// Lubrication coefficients of pairs of unequal radii (docs/polydispersity-laws.md): each model's
// formula at a few gaps and radius ratios, written out again from the Jeffrey-Onishi (1984, as
// corrected by Townsend 2018) lambda = a_2/a_1 forms rather than the engine's symmetric s, p form;
// the reduction to the one-radius models; swap symmetry; the refusals; the bubble constant.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/interactions/bubble_squeeze.hpp"
#include "engine/interactions/far_field.hpp"
#include "engine/interactions/lubrication.hpp"
#include "tests/interactions/interaction_fixtures.hpp"

namespace froth {
namespace {

using testing::bubble_case;
using testing::sphere_case;

const double a_ref = testing::radius, mu = testing::viscosity;

// Radius pairs (a_1, a_2): ratios 2, 1/2, 5 and a near-equal one, none at the reference radius 0.7.
const std::vector<std::pair<double, double>> radius_pairs{{0.6, 1.2}, {1.2, 0.6}, {0.3, 1.5}, {0.9, 0.93}};
const std::vector<double> gaps_over_mean_radius{1e-3, 0.02, 0.3};

PairGeometry pair_at(double a_1, double a_2, double xi) {
  const double h = xi * (a_1 + a_2) / 2;  // xi = 2h/(a_1 + a_2)
  return {a_1 + a_2 + h, h, a_1, a_2};
}

// Jeffrey and Onishi's near-field functions, per 6 pi mu a_1 (X^A, Y^A), with lambda = a_2/a_1.
struct JeffreyOnishi {
  double lam;
  double g1_XA() const { return 2 * lam * lam / std::pow(1 + lam, 3); }
  double g2_XA() const { return lam * (1 + 7 * lam + lam * lam) / (5 * std::pow(1 + lam, 3)); }
  double g3_XA() const {
    return (1 + 18 * lam - 29 * lam * lam + 18 * std::pow(lam, 3) + std::pow(lam, 4)) / (42 * std::pow(1 + lam, 3));
  }
  double g2_YA() const { return 4 * lam * (2 + lam + 2 * lam * lam) / (15 * std::pow(1 + lam, 3)); }
  double g3_YA() const {
    return 2 * (16 - 45 * lam + 58 * lam * lam - 45 * std::pow(lam, 3) + 16 * std::pow(lam, 4)) /
           (375 * std::pow(1 + lam, 3));
  }
};

double expected_full_squeeze(double a_1, double a_2, double xi) {
  const JeffreyOnishi jo{a_2 / a_1};
  const double L = std::log(1 / xi);
  return 6 * pi * mu * a_1 * (jo.g1_XA() / xi + jo.g2_XA() * L + jo.g3_XA() * xi * L);
}

double expected_full_slide(double a_1, double a_2, double xi) {
  const JeffreyOnishi jo{a_2 / a_1};
  const double L = std::log(1 / xi);
  return 6 * pi * mu * a_1 * (jo.g2_YA() * L + jo.g3_YA() * xi * L);
}

void expect_relative(double got, double want, double tolerance, const std::string& what) {
  EXPECT_NEAR(got, want, tolerance * std::abs(want)) << what << ": got " << got << ", expected " << want;
}

std::string where(double a_1, double a_2, double xi) {
  return "a = (" + std::to_string(a_1) + ", " + std::to_string(a_2) + "), xi = " + std::to_string(xi);
}

TEST(UnequalSphereFull, SqueezeAndSlideAreJeffreyOnishisXAAndYA) {
  const auto model = make_lubrication_model(sphere_case("full", a_ref, mu));
  for (const auto& [a_1, a_2] : radius_pairs) {
    for (const double xi : gaps_over_mean_radius) {
      const LubricationCoefficients k = model->coefficients(pair_at(a_1, a_2, xi));
      expect_relative(k.squeeze, expected_full_squeeze(a_1, a_2, xi), 1e-12, "squeeze " + where(a_1, a_2, xi));
      expect_relative(k.slide, expected_full_slide(a_1, a_2, xi), 1e-12, "slide " + where(a_1, a_2, xi));
      EXPECT_EQ(k.twist, 0.0);
      // Midpoint lever: l_1 + l_2 = r.
      EXPECT_NEAR(k.lever_1() + k.lever_2(), pair_at(a_1, a_2, xi).r, 1e-14 * (a_1 + a_2));
    }
  }
}

// The pump and the lever split: written out as docs/polydispersity-laws.md states them in lambda,
// a_pu = pi mu a_1^3 [6 lam^3 / ((1+lam)(2+lam+2lam^2)) L + 9 lam^2 (4lam^4+lam^3+4lam^2+lam+4) /
// (5 (1+lam) (2+lam+2lam^2)^2) xi L], l_1 = r (4+lam) / (2 (2+lam+2lam^2)) + h 7 (lam-1)(lam+1)^3 /
// (5 (2lam^2+lam+2)^2). (test_unequal_pair_resistance checks that they reproduce Y^B and Y^C.)
TEST(UnequalSphereFull, PumpAndLeverSplitAreTheJeffreyOnishiMatch) {
  const auto model = make_lubrication_model(sphere_case("full", a_ref, mu));
  for (const auto& [a_1, a_2] : radius_pairs) {
    for (const double xi : gaps_over_mean_radius) {
      const PairGeometry g = pair_at(a_1, a_2, xi);
      const LubricationCoefficients k = model->coefficients(g);
      const double lam = a_2 / a_1, L = std::log(1 / xi), q = 2 + lam + 2 * lam * lam;
      const double pump = pi * mu * std::pow(a_1, 3) *
                          (6 * std::pow(lam, 3) / ((1 + lam) * q) * L +
                           9 * lam * lam * (4 * std::pow(lam, 4) + std::pow(lam, 3) + 4 * lam * lam + lam + 4) /
                               (5 * (1 + lam) * q * q) * xi * L);
      expect_relative(k.pump, pump, 1e-12, "pump " + where(a_1, a_2, xi));
      const double l_1 = g.r * (4 + lam) / (2 * q) + g.gap * 7 * (lam - 1) * std::pow(lam + 1, 3) / (5 * q * q);
      EXPECT_NEAR(k.lever_1(), l_1, 1e-13 * l_1) << where(a_1, a_2, xi);
      EXPECT_NEAR(k.lever, g.r / 2, 1e-15 * g.r);
    }
  }
}

// Stock LAMMPS `lubricate` (flaglog 1) keeps the 1/xi and L squeeze terms, the L slide term and a
// quarter of the L pump term, at the contact points l_i = a_i.
TEST(UnequalSphereLammps, KeepsStockLubricatesTermsWithTheirRadiusDependence) {
  const auto model = make_lubrication_model(sphere_case("lammps", a_ref, mu));
  for (const auto& [a_1, a_2] : radius_pairs) {
    for (const double xi : gaps_over_mean_radius) {
      const LubricationCoefficients k = model->coefficients(pair_at(a_1, a_2, xi));
      const JeffreyOnishi jo{a_2 / a_1};
      const double lam = jo.lam, L = std::log(1 / xi);
      expect_relative(k.squeeze, 6 * pi * mu * a_1 * (jo.g1_XA() / xi + jo.g2_XA() * L), 1e-12,
                      "squeeze " + where(a_1, a_2, xi));
      expect_relative(k.slide, 6 * pi * mu * a_1 * jo.g2_YA() * L, 1e-12, "slide " + where(a_1, a_2, xi));
      const double full_pump_log = pi * mu * std::pow(a_1, 3) * 6 * std::pow(lam, 3) / ((1 + lam) * (2 + lam + 2 * lam * lam)) * L;
      expect_relative(k.pump, full_pump_log / 4, 1e-12, "pump " + where(a_1, a_2, xi));
      EXPECT_NEAR(k.lever_1(), a_1, 1e-15);
      EXPECT_NEAR(k.lever_2(), a_2, 1e-15);
    }
  }
}

// Through the two-radius path, a pair of equal radii b (not the reference radius) gives what the
// one-radius model built with radius b gives.
TEST(UnequalRadii, EqualRadiiOffTheReferenceReduceToTheOneRadiusModels) {
  const double b = 0.45;
  struct Model {
    Case at_reference, at_b;
  };
  const std::vector<Model> models{
      {sphere_case("full", a_ref, mu), sphere_case("full", b, mu)},
      {sphere_case("lammps", a_ref, mu), sphere_case("lammps", b, mu)},
      {bubble_case("exact", "bubble", a_ref, mu), bubble_case("exact", "bubble", b, mu)},
      {bubble_case("exact", "rigid", a_ref, mu), bubble_case("exact", "rigid", b, mu)},
      {bubble_case("exact", "none", a_ref, mu), bubble_case("exact", "none", b, mu)},
      {bubble_case("published", "rigid", a_ref, mu), bubble_case("published", "rigid", b, mu)}};
  for (const Model& m : models) {
    const auto general = make_lubrication_model(m.at_reference);
    const auto one_radius = make_lubrication_model(m.at_b);
    for (const double xi : gaps_over_mean_radius) {
      const double h = xi * b, r = 2 * b + h;
      const LubricationCoefficients x = general->coefficients({r, h, b, b});
      const LubricationCoefficients y = one_radius->coefficients(r, h);
      const std::string what = general->name() + " xi " + std::to_string(xi);
      expect_relative(x.squeeze, y.squeeze, 1e-12, what);
      EXPECT_NEAR(x.slide, y.slide, 1e-12 * std::abs(y.slide)) << what;
      EXPECT_NEAR(x.pump, y.pump, 1e-12 * std::abs(y.pump)) << what;
      EXPECT_NEAR(x.lever, y.lever, 1e-15) << what;
      EXPECT_EQ(x.lever_split, 0.0) << what;
    }
  }
}

// A vanishing radius difference changes the coefficients continuously: no jump at lambda = 1.
TEST(UnequalRadii, NearlyEqualRadiiAreContinuousWithTheEqualOnes) {
  for (const std::string name : {"full", "lammps"}) {
    const auto model = make_lubrication_model(sphere_case(name, a_ref, mu));
    const double xi = 0.02, h = xi * a_ref, r = 2 * a_ref + h;
    const LubricationCoefficients equal = model->coefficients(r, h);
    const LubricationCoefficients near = model->coefficients({r, h, a_ref * (1 + 1e-9), a_ref * (1 - 1e-9)});
    EXPECT_NEAR(near.squeeze, equal.squeeze, 1e-8 * equal.squeeze) << name;
    EXPECT_NEAR(near.slide, equal.slide, 1e-8 * equal.slide) << name;
    EXPECT_NEAR(near.pump, equal.pump, 1e-8 * equal.pump) << name;
    EXPECT_NEAR(near.lever_1(), equal.lever, 1e-8 * equal.lever) << name;
  }
  for (const std::string name : {"exact", "published"}) {
    const auto model = make_lubrication_model(bubble_case(name, "bubble", a_ref, mu));
    const double h = 0.02 * a_ref, r = 2 * a_ref + h;
    const double equal = model->coefficients(r, h).squeeze;
    const double near = model->coefficients({r, h, a_ref * (1 + 1e-9), a_ref * (1 - 1e-9)}).squeeze;
    EXPECT_NEAR(near, equal, 1e-8 * equal) << name;
  }
}

// Swapping the particles' labels gives the same coefficients and the mirrored lever split.
TEST(UnequalRadii, SwappingThePairGivesTheSameCoefficientsAndTheMirroredLevers) {
  const std::vector<Case> cases{sphere_case("full", a_ref, mu), sphere_case("lammps", a_ref, mu),
                                bubble_case("exact", "bubble", a_ref, mu), bubble_case("published", "rigid", a_ref, mu)};
  for (const Case& c : cases) {
    const auto model = make_lubrication_model(c);
    for (const double xi : gaps_over_mean_radius) {
      const PairGeometry g = pair_at(0.4, 1.3, xi);
      const LubricationCoefficients x = model->coefficients(g);
      const LubricationCoefficients y = model->coefficients({g.r, g.gap, g.radius_2, g.radius_1});
      const std::string what = model->name() + " xi " + std::to_string(xi);
      expect_relative(y.squeeze, x.squeeze, 1e-13, what);
      EXPECT_NEAR(y.slide, x.slide, 1e-13 * std::abs(x.slide)) << what;
      EXPECT_NEAR(y.pump, x.pump, 1e-13 * std::abs(x.pump)) << what;
      EXPECT_NEAR(y.lever, x.lever, 1e-15 * x.lever) << what;
      EXPECT_NEAR(y.lever_split, -x.lever_split, 1e-14 * x.lever) << what;
      EXPECT_NE(x.lever_split, 0.0) << what;
    }
  }
}

TEST(UnequalRadii, PublishedSpheresAndThePublishedSlideRefuseMixedRadii) {
  const auto published = make_lubrication_model(sphere_case("published", a_ref, mu));
  const auto refusal = published->mixed_radii_refusal();
  ASSERT_TRUE(refusal.has_value());
  EXPECT_EQ(refusal->path, "model.lubrication");
  EXPECT_NE(refusal->reason.find("full | lammps"), std::string::npos) << refusal->reason;
  Case slide = sphere_case("full", a_ref, mu);
  slide.model.sphere_slide = "published";
  const auto switched = make_lubrication_model(slide)->mixed_radii_refusal();
  ASSERT_TRUE(switched.has_value());
  EXPECT_EQ(switched->path, "model.sphere_slide");
  for (const Case& c : {sphere_case("full", a_ref, mu), sphere_case("lammps", a_ref, mu),
                        bubble_case("exact", "bubble", a_ref, mu), bubble_case("published", "rigid", a_ref, mu)})
    EXPECT_FALSE(make_lubrication_model(c)->mixed_radii_refusal().has_value()) << make_lubrication_model(c)->name();
}

// The contact-lever switch on `full` puts the levers at the contact points, l_i = a_i.
TEST(UnequalRadii, ContactLeverSwitchPutsEachLeverAtItsRadius) {
  Case c = sphere_case("full", a_ref, mu);
  c.model.lever_arm = "contact";
  const LubricationCoefficients k = make_lubrication_model(c)->coefficients(pair_at(0.5, 1.1, 0.05));
  EXPECT_NEAR(k.lever_1(), 0.5, 1e-15);
  EXPECT_NEAR(k.lever_2(), 1.1, 1e-15);
  Case midpoint = bubble_case("published", "rigid", a_ref, mu);
  midpoint.model.lever_arm = "midpoint";
  const PairGeometry g = pair_at(0.5, 1.1, 0.05);
  const LubricationCoefficients m = make_lubrication_model(midpoint)->coefficients(g);
  EXPECT_NEAR(m.lever_1(), g.r * 0.5 / 1.6, 1e-15);
  EXPECT_NEAR(m.lever_2(), g.r * 1.1 / 1.6, 1e-15);
}

// ---- bubbles -----------------------------------------------------------------------------------

TEST(Digamma, KnownValues) {
  EXPECT_NEAR(digamma(1.0), -euler_gamma, 1e-14);
  EXPECT_NEAR(digamma(0.5), -euler_gamma - 2 * std::log(2.0), 1e-14);
  EXPECT_NEAR(digamma(1.0 / 3), -euler_gamma - pi / (2 * std::sqrt(3.0)) - 1.5 * std::log(3.0), 1e-13);
  EXPECT_NEAR(digamma(0.25), -euler_gamma - pi / 2 - 3 * std::log(2.0), 1e-13);
  EXPECT_NEAR(digamma(7.5) - digamma(6.5), 1 / 6.5, 1e-14);
  EXPECT_NEAR(digamma(0.01), -100.56088545786867, 1e-11);  // psi(x) = psi(x + 1) - 1/x, psi(1.01) tabulated
}

// EXACT's closed form C(beta) (tests/reference/unequal_bubbles.py evaluates it in mpmath).
TEST(UnequalBubbleSqueeze, ConstantMatchesTheBisphericalClosedForm) {
  EXPECT_NEAR(bubble_squeeze_constant(1, 1), 2 * euler_gamma + 3 * std::log(2.0), 1e-13);
  EXPECT_NEAR(bubble_squeeze_constant(1, 2), 2.99640243908, 1e-10);
  EXPECT_NEAR(bubble_squeeze_constant(2, 1), 2.99640243908, 1e-10);
  EXPECT_NEAR(bubble_squeeze_constant(0.3, 0.9), 2.74045094163, 1e-10);
  EXPECT_NEAR(bubble_squeeze_constant(1, 5), 2.44221181449, 1e-10);
  EXPECT_NEAR(bubble_squeeze_constant(1, 10), 2.16364070391, 1e-10);
  EXPECT_NEAR(bubble_squeeze_constant(1, 1e7), 2 * euler_gamma + std::log(2.0), 1e-5);  // a bubble at a wall
}

// The constant is remembered per pair of radii (a table per thread): what it returns must be the
// closed form itself, bit for bit, whether the pair is new, remembered or was evicted by others.
TEST(UnequalBubbleSqueeze, RememberedConstantIsTheClosedFormThroughEvictions) {
  const auto closed_form = [](double a_1, double a_2) {
    const double u_1 = digamma(a_2 / (a_1 + a_2)) + euler_gamma;
    const double u_2 = digamma(a_1 / (a_1 + a_2)) + euler_gamma;
    return 2.0 * euler_gamma + std::log(2.0) - 2.0 * u_1 * u_2 / (u_1 + u_2);
  };
  std::vector<std::pair<double, double>> radii;
  for (int k = 0; k < 60000; ++k)  // more pairs than the table has slots
    radii.emplace_back(0.3 + 1e-5 * (k % 7919), 0.9 - 7e-6 * (k % 9001));
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& [a_1, a_2] : radii) {
      ASSERT_EQ(bubble_squeeze_constant(a_1, a_2), closed_form(a_1, a_2)) << a_1 << " " << a_2 << " pass " << pass;
      ASSERT_EQ(bubble_squeeze_constant(a_1, a_2), closed_form(a_1, a_2)) << "remembered";
    }
}

TEST(UnequalBubbleExact, IsTheUnequalSqueezeLessTheIsolatedDragsInSeries) {
  for (const std::string far_field : {"bubble", "rigid", "none"}) {
    const auto model = make_lubrication_model(bubble_case("exact", far_field, a_ref, mu));
    for (const auto& [a_1, a_2] : radius_pairs) {
      for (const double xi : gaps_over_mean_radius) {
        const PairGeometry g = pair_at(a_1, a_2, xi);
        const double reduced = a_1 * a_2 / (a_1 + a_2);
        const double exact = 2 * pi * mu * reduced * (std::log(reduced / g.gap) + bubble_squeeze_constant(a_1, a_2));
        const double r0_1 = far_field_coefficients(far_field, a_1, mu, 0).drag;
        const double r0_2 = far_field_coefficients(far_field, a_2, mu, 0).drag;
        const double in_series = far_field == "none" ? 0.0 : r0_1 * r0_2 / (r0_1 + r0_2);
        const LubricationCoefficients k = model->coefficients(g);
        expect_relative(k.squeeze, exact - in_series, 1e-12, far_field + " " + where(a_1, a_2, xi));
        EXPECT_NEAR(k.lever_1() + k.lever_2(), g.r, 1e-14 * g.r);
        EXPECT_NEAR(k.lever_1(), g.r * a_1 / (a_1 + a_2), 1e-14 * g.r);
      }
    }
  }
}

TEST(UnequalBubblePublished, IsTwiceTheUnequalSqueezeAtTheContactPoints) {
  const auto model = make_lubrication_model(bubble_case("published", "rigid", a_ref, mu));
  for (const auto& [a_1, a_2] : radius_pairs) {
    for (const double xi : gaps_over_mean_radius) {
      const PairGeometry g = pair_at(a_1, a_2, xi);
      const double reduced = a_1 * a_2 / (a_1 + a_2);
      const double exact = 2 * pi * mu * reduced * (std::log(reduced / g.gap) + bubble_squeeze_constant(a_1, a_2));
      const LubricationCoefficients k = model->coefficients(g);
      expect_relative(k.squeeze, 2 * exact, 1e-12, where(a_1, a_2, xi));
      EXPECT_NEAR(k.lever_1(), a_1, 1e-15);
      EXPECT_NEAR(k.lever_2(), a_2, 1e-15);
    }
  }
}

TEST(UnequalRadii, TwoRadiusGapFloorUsesTheContactDistance) {
  const double h_min = 0.01;
  EXPECT_DOUBLE_EQ(floored_gap(0.5 + 1.1 + 0.2, 0.5, 1.1, h_min, "always"), 0.5 + 1.1 + 0.2 - 1.6);
  EXPECT_DOUBLE_EQ(floored_gap(1.6 + 0.001, 0.5, 1.1, h_min, "always"), h_min);
  EXPECT_NEAR(floored_gap(1.6 + 0.001, 0.5, 1.1, h_min, "overlap"), 0.001, 1e-15);
  EXPECT_DOUBLE_EQ(floored_gap(1.5, 0.5, 1.1, h_min, "overlap"), h_min);
  // Equal radii: the one-radius form's bits.
  for (const double r : {1.401, 1.45, 1.39}) EXPECT_EQ(floored_gap(r, 0.7, 0.7, h_min, "always"), floored_gap(r, 0.7, h_min, "always"));
}

}  // namespace
}  // namespace froth
