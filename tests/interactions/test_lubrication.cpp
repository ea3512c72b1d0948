#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/interactions/far_field.hpp"
#include "engine/interactions/lubrication.hpp"
#include "tests/interactions/interaction_fixtures.hpp"

namespace froth {
namespace {

using testing::bubble_case;
using testing::sphere_case;

const double ln2 = std::log(2.0);

// physics.md 4, written out again independently of the engine, in terms of the floored xi.
LubricationCoefficients expected(const std::string& model, double a, double mu, double r, double xi,
                                 double c0 = 0) {
  const double L = std::log(1.0 / xi);
  const double sq_full = 6 * pi * mu * a * (1 / (4 * xi) + 9.0 / 40 * L + 3.0 / 112 * xi * L);
  const double a3 = a * a * a;
  if (model == "full")
    return {sq_full, pi * mu * a * L, 8 * pi * mu * a3 * (3.0 / 40 * L + 63.0 / 1000 * xi * L), 0, r / 2};
  if (model == "lammps")
    return {6 * pi * mu * a * (1 / (4 * xi) + 9.0 / 40 * L), pi * mu * a * L,
            8 * pi * mu * a3 * (3.0 / 160 * L), 0, a};
  if (model == "published")
    return {sq_full, pi * mu * a * L * (r / 2) * (r / 2),
            8 * pi * mu * a3 * (3.0 / 160 * L + 63.0 / 4000 * xi * L), 0, a};
  if (model == "bubble exact") return {pi * mu * a * (L + c0), 0, 0, 0, r / 2};
  if (model == "bubble published") return {pi * mu * a * (2 * L + 4 * (euler_gamma + ln2)), 0, 0, 0, a};
  ADD_FAILURE() << "no such model " << model;
  return {};
}

void expect_coefficients(const LubricationCoefficients& got, const LubricationCoefficients& want,
                         const std::string& where) {
  const double rel = 1e-13;
  EXPECT_NEAR(got.squeeze, want.squeeze, rel * std::abs(want.squeeze)) << where;
  EXPECT_NEAR(got.slide, want.slide, rel * std::abs(want.slide)) << where;
  EXPECT_NEAR(got.pump, want.pump, rel * std::abs(want.pump)) << where;
  EXPECT_EQ(got.twist, want.twist) << where;
  EXPECT_NEAR(got.lever, want.lever, 1e-15) << where;
}

const std::vector<double> raw_gaps{1e-3, 0.01, 0.1, 0.4};  // xi before the floor

TEST(GapFloor, AlwaysFloorsEveryGap) {
  const double a = 1.3, h_min = 0.01 * a;
  EXPECT_DOUBLE_EQ(floored_gap(2 * a + 0.3 * a, a, h_min, "always"), 0.3 * a + 2 * a - 2 * a);
  EXPECT_DOUBLE_EQ(floored_gap(2 * a + 0.5 * h_min, a, h_min, "always"), h_min);
  EXPECT_DOUBLE_EQ(floored_gap(2 * a, a, h_min, "always"), h_min);
  EXPECT_DOUBLE_EQ(floored_gap(2 * a - 0.2 * a, a, h_min, "always"), h_min);
}

TEST(GapFloor, OverlapKeepsSmallPositiveGapsAndFloorsContact) {
  const double a = 1.3, h_min = 0.01 * a;
  EXPECT_NEAR(floored_gap(2 * a + 0.5 * h_min, a, h_min, "overlap"), 0.5 * h_min, 1e-15);
  EXPECT_NEAR(floored_gap(2 * a + 0.3 * a, a, h_min, "overlap"), 0.3 * a, 1e-15);
  EXPECT_DOUBLE_EQ(floored_gap(2 * a, a, h_min, "overlap"), h_min);
  EXPECT_DOUBLE_EQ(floored_gap(2 * a - 0.2 * a, a, h_min, "overlap"), h_min);
  EXPECT_THROW(floored_gap(2 * a, a, h_min, "never"), std::invalid_argument);
}

struct ModelUnderTest {
  std::string label;  // key of expected()
  Case c;
  double c0 = 0;
};

std::vector<ModelUnderTest> all_models(double a, double mu) {
  const double two_constant = 2 * (euler_gamma + ln2);
  return {{"full", sphere_case("full", a, mu)},
          {"lammps", sphere_case("lammps", a, mu)},
          {"published", sphere_case("published", a, mu)},
          {"bubble exact", bubble_case("exact", "bubble", a, mu), two_constant - 2},
          {"bubble exact", bubble_case("exact", "rigid", a, mu), two_constant - 3},
          {"bubble exact", bubble_case("exact", "none", a, mu), two_constant},
          {"bubble published", bubble_case("published", "rigid", a, mu)}};
}

TEST(LubricationModels, CoefficientsMatchTheSpecAtSeveralGapsAndBothFloors) {
  for (const double a : {0.7, 1.3}) {
    const double mu = 2.5, h_min = 0.01 * a;
    for (const auto& m : all_models(a, mu)) {
      const auto model = make_lubrication_model(m.c);
      for (const std::string floor : {"always", "overlap"}) {
        for (const double xi_raw : raw_gaps) {
          const double r = (2 + xi_raw) * a;
          const double gap = floored_gap(r, a, h_min, floor);
          const double xi_floored = floor == "always" ? std::max(xi_raw, 0.01) : xi_raw;
          EXPECT_NEAR(gap, xi_floored * a, 1e-14);
          // r - 2a loses digits at tiny gaps: compare the formulas at the gap the model was given.
          const double xi = gap / a;
          const std::string where = m.label + " " + m.c.model.far_field + " a=" + std::to_string(a) +
                                    " " + floor + " xi=" + std::to_string(xi_raw);
          expect_coefficients(model->coefficients(r, gap), expected(m.label, a, mu, r, xi, m.c0), where);
        }
      }
    }
  }
}

TEST(LubricationModels, LeverArmsAreMidpointOrContactPoint) {
  const double a = 1.3, r = 2.2 * a, gap = 0.2 * a;
  EXPECT_DOUBLE_EQ(make_lubrication_model(sphere_case("full", a))->coefficients(r, gap).lever, r / 2);
  EXPECT_DOUBLE_EQ(make_lubrication_model(sphere_case("lammps", a))->coefficients(r, gap).lever, a);
  EXPECT_DOUBLE_EQ(make_lubrication_model(sphere_case("published", a))->coefficients(r, gap).lever, a);
  EXPECT_DOUBLE_EQ(
      make_lubrication_model(bubble_case("exact", "bubble", a))->coefficients(r, gap).lever, r / 2);
  EXPECT_DOUBLE_EQ(
      make_lubrication_model(bubble_case("published", "rigid", a))->coefficients(r, gap).lever, a);
}

TEST(LubricationModels, BubbleExactConstantDependsOnTheFarField) {
  // physics.md 4: c0 = 0.5407 (bubble), -0.4593 (rigid), 2.5407 (none).
  const double a = 0.7, mu = 2.5, xi = 0.05;
  const std::vector<std::pair<std::string, double>> stated{
      {"bubble", 0.5407}, {"rigid", -0.4593}, {"none", 2.5407}};
  for (const auto& [far_field, c0] : stated) {
    const auto model = make_lubrication_model(bubble_case("exact", far_field, a, mu));
    const double squeeze = model->coefficients((2 + xi) * a, xi * a).squeeze;
    EXPECT_NEAR(squeeze / (pi * mu * a) - std::log(1 / xi), c0, 5e-5) << far_field;
  }
}

TEST(LubricationModels, BubbleExactPlusFarFieldIsFarFieldIndependent) {
  // The point of c0: pair squeeze plus R0_dilute/2 is the same two-body resistance for every field.
  const double a = 1.3, mu = 2.5, xi = 0.03;
  std::vector<double> totals;
  for (const std::string far_field : {"bubble", "rigid", "none"}) {
    const auto model = make_lubrication_model(bubble_case("exact", far_field, a, mu));
    totals.push_back(model->coefficients((2 + xi) * a, xi * a).squeeze +
                     far_field_coefficients(far_field, a, mu, 0).drag / 2);
  }
  EXPECT_NEAR(totals[1], totals[0], 1e-12 * totals[0]);
  EXPECT_NEAR(totals[2], totals[0], 1e-12 * totals[0]);
}

TEST(LubricationModels, SignLimitsStatedInTheSpec) {
  // physics.md 4: `full` a_sq turns negative beyond xi = 1.71; bubble `exact` beyond xi = exp(c0).
  const double a = 0.7;
  const auto full = make_lubrication_model(sphere_case("full", a));
  EXPECT_GT(full->coefficients(3.71 * a, 1.71 * a).squeeze, 0.0);
  EXPECT_LT(full->coefficients(3.72 * a, 1.72 * a).squeeze, 0.0);
  const auto exact = make_lubrication_model(bubble_case("exact", "rigid", a));
  const double xi0 = std::exp(2 * (euler_gamma + ln2) - 3);
  EXPECT_NEAR(xi0, 0.632, 5e-4);  // the squeeze scene's stated limit
  EXPECT_GT(exact->coefficients((2 + 0.99 * xi0) * a, 0.99 * xi0 * a).squeeze, 0.0);
  EXPECT_LT(exact->coefficients((2 + 1.01 * xi0) * a, 1.01 * xi0 * a).squeeze, 0.0);
}

TEST(LubricationRegistry, PicksByKindAndName) {
  for (const std::string name : {"full", "lammps", "published"}) {
    const auto model = make_lubrication_model(sphere_case(name));
    EXPECT_EQ(model->name(), name);
    EXPECT_TRUE(model->couples_rotation());
  }
  for (const std::string name : {"exact", "published"}) {
    const auto model = make_lubrication_model(bubble_case(name, "bubble"));
    EXPECT_EQ(model->name(), name);
    EXPECT_FALSE(model->couples_rotation());
  }
}

TEST(LubricationRegistry, UnknownNamesNameTheirJsonPath) {
  try {
    make_lubrication_model(sphere_case("exact"));  // a bubble model asked for spheres
    FAIL() << "expected CaseError";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "model.lubrication");
    EXPECT_NE(std::string(e.what()).find("full | lammps | published"), std::string::npos);
  }
  try {
    make_lubrication_model(bubble_case("full", "bubble"));
    FAIL() << "expected CaseError";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "model.bubble_squeeze");
  }
}

// physics.md 10: t_c = int_0^h0 a_sq(h) dh / f, by quadrature in s with h = h0 exp(-s) (smooth
// integrand a_sq(h) h, no log singularity), composite Simpson on s in [0, 60].
double contact_time(const LubricationModel& model, double a, double h0, double f) {
  const int n = 20000;
  const double s_max = 60, ds = s_max / n;
  auto integrand = [&](double s) {
    const double h = h0 * std::exp(-s);
    return model.coefficients(2 * a + h, h).squeeze * h;
  };
  double sum = integrand(0) + integrand(s_max);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * integrand(i * ds);
  return sum * ds / 3 / f;
}

TEST(SqueezeRate, TwoBubblesTouchAtTheAnalyticTime) {
  for (const double a : {0.7, 1.3}) {
    const double mu = 2.5, f = 0.8, h0 = a;
    const auto exact = make_lubrication_model(bubble_case("exact", "none", a, mu));
    const double analytic =
        pi * mu * a * h0 / f * (std::log(a / h0) + 1 + 2 * euler_gamma + 2 * ln2);
    EXPECT_NEAR(contact_time(*exact, a, h0, f), analytic, 1e-4 * analytic);
    // `published` takes twice as long.
    const auto published = make_lubrication_model(bubble_case("published", "none", a, mu));
    EXPECT_NEAR(contact_time(*published, a, h0, f), 2 * analytic, 2e-4 * analytic);
  }
}

TEST(SqueezeRate, SmallerStartingGapFollowsTheLogTerm) {
  const double a = 1.3, mu = 2.5, f = 2.0, h0 = 0.1 * a;
  const auto exact = make_lubrication_model(bubble_case("exact", "none", a, mu));
  const double analytic = pi * mu * a * h0 / f * (std::log(a / h0) + 1 + 2 * euler_gamma + 2 * ln2);
  EXPECT_NEAR(contact_time(*exact, a, h0, f), analytic, 1e-4 * analytic);
}

struct ExactRow {
  double xi, lambda_rigid, lambda_bubble;
};

std::vector<ExactRow> exact_squeeze_table() {
  std::ifstream in(std::string(FROTH_SOURCE_DIR) + "/tests/interactions/data/two-sphere-squeeze-exact.csv");
  EXPECT_TRUE(in) << "reference table missing";
  std::vector<ExactRow> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) { header = false; continue; }
    std::istringstream fields(line);
    ExactRow row{};
    char comma;
    fields >> row.xi >> comma >> row.lambda_rigid >> comma >> row.lambda_bubble;
    rows.push_back(row);
  }
  return rows;
}

// Relative error of (pair squeeze + R0_dilute/2) against the exact two-body a_sq = 3 pi mu a lambda.
double relative_error(const Case& c, double xi, double lambda) {
  const double a = c.particles.radius, mu = c.flow.viscosity;
  const double model = make_lubrication_model(c)->coefficients((2 + xi) * a, xi * a).squeeze +
                       far_field_coefficients(c.model.far_field, a, mu, 0).drag / 2;
  return model / (3 * pi * mu * a * lambda) - 1;
}

TEST(ExactTwoBody, BubbleExactWithItsFarFieldMatchesAtSmallGaps) {
  const Case c = bubble_case("exact", "bubble", 1.3, 2.5);
  const auto rows = exact_squeeze_table();
  ASSERT_GE(rows.size(), 10u);
  double previous = 0;  // |error| must shrink as xi -> 0 (rows run from large to small xi)
  for (const auto& row : rows) {
    const double err = relative_error(c, row.xi, row.lambda_bubble);
    std::printf("bubble exact + bubble far field: xi = %-7g error %+.3f %%\n", row.xi, 100 * err);
    EXPECT_LT(err, 0.0) << row.xi;  // the two-term form drops positive O(xi) terms
    if (previous != 0) {
      EXPECT_LT(std::abs(err), std::abs(previous)) << row.xi;
    }
    previous = err;
    // physics.md 4: -0.2 % at 0.01, -1.9 % at 0.1, -9 % at 0.5.
    if (row.xi == 0.01) {
      EXPECT_LT(std::abs(err), 0.005);
    }
    if (row.xi == 0.1) {
      EXPECT_LT(std::abs(err), 0.02);
    }
    if (row.xi == 0.5) {
      EXPECT_LT(std::abs(err), 0.095);
    }
    // The error vanishes with the gap (it is O(xi), relative to a log-large total).
    if (row.xi <= 0.01) {
      EXPECT_LT(std::abs(err), row.xi) << row.xi;
    }
  }
}

TEST(ExactTwoBody, SphereFullWithRigidFarFieldMissesOnlyTheStatedConstant) {
  Case c = sphere_case("full", 0.7, 2.5);
  const auto rows = exact_squeeze_table();
  ASSERT_GE(rows.size(), 10u);
  const double a = c.particles.radius, mu = c.flow.viscosity;
  const auto model = make_lubrication_model(c);
  for (const auto& row : rows) {
    const double err = relative_error(c, row.xi, row.lambda_rigid);
    std::printf("sphere full + rigid far field:   xi = %-7g error %+.3f %%\n", row.xi, 100 * err);
    if (row.xi == 0.01) {
      EXPECT_LT(std::abs(err), 0.01);
    }
    if (row.xi <= 1e-4) {
      // physics.md 4: the constant left out is 3 pi mu a x 0.3456 per relative velocity.
      const double pair = model->coefficients((2 + row.xi) * a, row.xi * a).squeeze;
      const double missing = row.lambda_rigid - (pair + 3 * pi * mu * a) / (3 * pi * mu * a);
      EXPECT_NEAR(missing, 0.3456, 1e-3) << row.xi;
    }
  }
}

}  // namespace
}  // namespace froth
