#include <gtest/gtest.h>

#include "engine/case/case.hpp"

using froth::Json;

// The push box is 4 d across: its default LJ range must stay below half of it (one image per pair).
TEST(PushDefaults, LennardJonesRangeFitsTheBox) {
  const Json resolved = froth::resolve_case({{"scene", "push"}, {"particles", {{"kind", "bubble"}, {"radius", 0.7}}}});
  EXPECT_NEAR(resolved["model"]["lj"]["cutoff"].get<double>(), 1.8 * 1.4, 1e-12);
  // An explicit cutoff is the user's.
  const Json explicit_cutoff = froth::resolve_case(
      {{"scene", "push"}, {"particles", {{"kind", "bubble"}}}, {"model", {{"lj", {{"cutoff", 1.2}}}}}});
  EXPECT_EQ(explicit_cutoff["model"]["lj"]["cutoff"].get<double>(), 1.2);
  // The shear scene keeps 2.5 sigma.
  const Json shear = froth::resolve_case({{"scene", "shear"}, {"particles", {{"kind", "bubble"}, {"phi", 0.2}, {"count", 100}}}});
  EXPECT_NEAR(shear["model"]["lj"]["cutoff"].get<double>(), 2.25, 1e-12);
}
