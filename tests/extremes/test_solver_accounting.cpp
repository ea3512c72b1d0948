// The cost a result reports is what the integrator did: midpoint solves twice a step, euler once,
// inertial never. The fidelity study (froth table --tradeoff) ranks settings by these counts.
#include <gtest/gtest.h>

#include "tests/extremes/extremes_fixtures.hpp"

namespace froth::extremes {
namespace {

Json solver_of(const char* integrator) {
  const Json result = run_case(small_case("sphere", 0.3, 150, {{"run", {{"integrator", integrator}, {"strain", 0.05}}}}));
  EXPECT_EQ(result["status"], "ok") << result["reason"];
  Json solver = result["solver"];
  solver["steps"] = result["steps"];
  return solver;
}

TEST(SolverAccounting, MidpointCountsBothSolvesOfEachStep) {
  const Json euler = solver_of("euler");
  const Json midpoint = solver_of("midpoint");
  EXPECT_EQ(euler["solves"], euler["steps"]);
  EXPECT_EQ(midpoint["solves"].get<int>(), 2 * midpoint["steps"].get<int>());
  // The half-step solve starts from the full step's solution, yet it is a real solve.
  EXPECT_GT(midpoint["iterations_total"].get<double>(), 1.5 * euler["iterations_total"].get<double>());
}

TEST(SolverAccounting, InertialReportsNoSolves) {
  const Json inertial = solver_of("inertial");
  EXPECT_EQ(inertial["solves"], 0);
  EXPECT_EQ(inertial["iterations_total"], 0);
}

}  // namespace
}  // namespace froth::extremes
