// Two unequal bubbles against the exact bispherical table (tests/reference/data/
// two_bubble_unequal_squeeze.csv, docs/polydispersity-laws.md): what froth applies to the pair, its
// a_sq plus the isolated drags in series R*, is the two-term asymptote 2 pi mu a* [ln(a*/h) + C(beta)]
// of the exact R_rel, within that asymptote's stated accuracy (low by under 0.3 h/a1 for h <= 0.1 a1);
// and a Dynamics of the two bubbles pushed together approaches at f / R_rel.
#include <cmath>

#include "engine/interactions/far_field.hpp"
#include "engine/interactions/lubrication.hpp"
#include "tests/common/unequal_bubble_table.hpp"
#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

using ExactRow = UnequalBubbleRow;

const double mu = 1.7, a_1 = 0.35;  // a != 1/2, mu != 1; the table is per pi mu a1

Case bubble_pair_case(const std::string& far_field) {
  Case c;
  c.particles.kind = ParticleKind::bubble;
  c.particles.radius = 0.6;  // the reference radius: neither body's
  c.flow.viscosity = mu;
  c.model.bubble_squeeze = "exact";
  c.model.far_field = far_field;
  c.model.h_min = 1e-9;
  c.model.h_cut = INFINITY;
  c.solver.tolerance = 1e-12;
  return c;
}

}  // namespace

TEST(UnequalBubbleSqueeze, PairPlusDragsInSeriesIsTheExactResistanceWithinTheAsymptotesAccuracy) {
  const std::vector<ExactRow> rows = unequal_bubble_table();
  ASSERT_GE(rows.size(), 51u);
  int checked = 0;
  for (const std::string far_field : {"bubble", "rigid", "none"}) {
    const Case c = bubble_pair_case(far_field);
    const auto model = make_lubrication_model(c);
    for (const ExactRow& row : rows) {
      if (row.h_over_a1 > 0.1 || row.beta == 1) continue;  // beta 1: the one-radius path, test_lubrication
      const double a_2 = row.beta * a_1, h = row.h_over_a1 * a_1;
      const double r0_1 = far_field_coefficients(far_field, a_1, mu, 0).drag;
      const double r0_2 = far_field_coefficients(far_field, a_2, mu, 0).drag;
      const double in_series = far_field == "none" ? 0.0 : r0_1 * r0_2 / (r0_1 + r0_2);
      const double froth = model->coefficients({a_1 + a_2 + h, h, a_1, a_2}).squeeze + in_series;
      const double exact = row.bubble_r_rel * pi * mu * a_1;
      const double error = froth / exact - 1;
      EXPECT_LT(error, 0.0) << far_field << " beta " << row.beta << " h/a1 " << row.h_over_a1;
      EXPECT_GT(error, -0.3 * row.h_over_a1) << far_field << " beta " << row.beta << " h/a1 " << row.h_over_a1;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 * 2 * 13);  // beta 2 and 5, h/a1 = 10^(-k/4) for k = 4 ... 16
}

// The engine's step: two bubbles of radii a1 and beta a1 in an open box with the `bubble` far field,
// pushed together by +-f, approach at f / R_rel (R_rel = a_sq + R*, the FLD matching).
TEST(UnequalBubbleSqueeze, TwoBubblesPushedTogetherApproachAtTheExactRate) {
  const std::vector<ExactRow> rows = unequal_bubble_table();
  const double f = 0.8;
  int checked = 0;
  for (const ExactRow& row : rows) {
    if (row.h_over_a1 > 0.1 || row.beta == 1) continue;
    const double a_2 = row.beta * a_1, h = row.h_over_a1 * a_1;
    Case c = bubble_pair_case("bubble");
    c.scene = "squeeze";
    const Positions x{Vec3(0, 0, 0), Vec3(a_1 + a_2 + h, 0, 0)};
    Dynamics d(c, LeesEdwardsBox::open(), x, {a_1, a_2});
    d.set_external_forces({Vec3(f, 0, 0), Vec3(-f, 0, 0)});
    d.step(false);
    const double approach = (d.velocities()[0] - d.velocities()[1]).x();
    const double exact = row.bubble_r_rel * pi * mu * a_1;
    const double error = (f / approach) / exact - 1;
    EXPECT_LT(error, 0.0) << "beta " << row.beta << " h/a1 " << row.h_over_a1;
    EXPECT_GT(error, -0.3 * row.h_over_a1) << "beta " << row.beta << " h/a1 " << row.h_over_a1;
    ++checked;
  }
  EXPECT_EQ(checked, 2 * 13);
}
