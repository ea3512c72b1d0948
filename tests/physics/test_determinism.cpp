// The same case and seed give the same eta_r, bit for bit, at the same thread count.
#include "tests/physics/shear_fixtures.hpp"

#include "engine/dynamics/block_kernels.hpp"
#include "engine/scenes/scene.hpp"

using namespace froth;

TEST(Determinism, SameCaseSameSeedSameViscosityBitForBit) {
  const Json user = {{"scene", "shear"},
                     {"seed", 11},
                     {"particles", {{"kind", "bubble"}, {"phi", 0.35}, {"count", 100}, {"radius", 0.8}}},
                     {"flow", {{"viscosity", 1.3}}},
                     {"run", {{"strain", 0.1}, {"sample_every", 5}, {"steady_from", 0.0}, {"block_strain", 0.05}}}};
  const Case c = load_case(user);
  RunContext context;
  const Json first = run_shear_scene(c, context);
  const Json second = run_shear_scene(c, context);
  ASSERT_EQ(first["status"], "ok");
  // The result names the kernel build that ran (block_kernels.hpp); the bits do not depend on it.
  EXPECT_EQ(first["kernels"], block_kernels::instruction_set());
  EXPECT_EQ(first["eta_r"].get<double>(), second["eta_r"].get<double>());
  EXPECT_EQ(first["series"], second["series"]);
  // A different seed is a different configuration, hence a different answer.
  Json other = user;
  other["seed"] = 12;
  const Json third = run_shear_scene(load_case(other), context);
  EXPECT_NE(first["eta_r"].get<double>(), third["eta_r"].get<double>());
}
