// Scene squeeze run past contact: the adaptive step follows the overlap depth, so a duration longer
// than the contact time ends at that duration instead of failing after 10 million steps.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/scenes/scene.hpp"

using namespace froth;

TEST(SqueezePastContact, DurationBeyondContactEndsAtTheDurationInFewSteps) {
  const double a = 0.4, mu = 1.3, f = 0.7, h0 = a;
  const double gamma_e = 0.57721566490153286;
  const double contact = M_PI * mu * a * h0 / f * (std::log(a / h0) + 1 + 2 * gamma_e + 2 * std::log(2.0));
  const Json user_case = {{"scene", "squeeze"},
                          {"particles", {{"kind", "bubble"}, {"radius", a}}},
                          {"flow", {{"viscosity", mu}}},
                          {"run", {{"dt", 0.05}}},
                          {"scene_params", {{"force", f}, {"initial_gap", h0}, {"duration", 10 * contact}}}};
  const Json result = run_squeeze_scene(load_case(user_case), RunContext{});
  ASSERT_EQ(result["status"], "ok") << result.value("reason", "");
  EXPECT_EQ(result["end_reason"], "duration");
  EXPECT_NEAR(result["final_time"].get<double>(), 10 * contact, 1e-9 * contact);
  ASSERT_TRUE(result["contact_time"].is_number());
  EXPECT_NEAR(result["contact_time"].get<double>(), contact, 0.01 * contact);
  EXPECT_LT(result["final_gap"].get<double>(), 0) << "the bodies overlap after contact";
  EXPECT_LT(result["steps"].get<std::int64_t>(), 100000) << "the step grows with the overlap depth";
  // Past contact the gap keeps closing at the floored (constant) speed: the series stays monotonic.
  const Json& series = result["gap_series"];
  for (std::size_t k = 1; k < series.size(); ++k) EXPECT_LT(series[k][1].get<double>(), series[k - 1][1].get<double>());
}
