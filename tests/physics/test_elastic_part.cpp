// Issue 19: the elastic part of eta_r (physics.md 6, 7). At fixed positions the elastic law is linear
// in E, and its virial is the only place E enters the elastic part, so the part of one evaluation is
// exactly proportional to E, zero at E = 0 (no law at all), and its sign follows the law's: a
// repulsive film force across the compressional axis of shear raises eta_r, the published
// (attractive) sign lowers it. Over a short sheared run the repulsive part stays positive and grows
// with E, until E is so stiff that it keeps bubbles out of the film altogether.
#include <cmath>

#include "tests/physics/shear_fixtures.hpp"

using namespace froth;
using namespace froth::testing;

namespace {

constexpr double a = 0.7, mu = 1.3, gdot = 0.8;

// Two bubbles across the compressional axis (n along (1, -1, 0)) inside the film: r = 2a + h_min/2,
// so the deflection (2a + h_min - r)/2 = h_min/4 is below the cap, and the force is E-linear.
Case film_pair(const Json& elastic, const std::string& preset = "corrected") {
  const double h_min = 0.01 * a, r = 2 * a + 0.5 * h_min;
  const double c = 5.0, s = r / std::sqrt(2.0);
  Json model = {{"preset", preset}, {"lj", nullptr}, {"elastic", elastic}};
  if (preset == "published") model["gap_floor"] = "always";
  return load_case({{"scene", "shear"},
                    {"particles", {{"kind", "bubble"}, {"radius", a},
                                   {"positions", {{c, c, c}, {c + s, c - s, c}}}, {"box", 10.0}}},
                    {"model", model},
                    {"flow", {{"viscosity", mu}, {"shear_rate", gdot}}},
                    {"run", {{"dt", 1e-4}, {"strain", 1e-3}}}});
}

double elastic_part(const Case& c) {
  Dynamics d(c, box_of(c), c.particles.positions);
  d.step(true);
  const auto found = d.stress().direct.find("elastic");
  return found == d.stress().direct.end() ? 0.0 : found->second(0, 1) / (mu * gdot);
}

}  // namespace

TEST(ElasticPart, VanishesAtZeroModulusAndIsLinearInE) {
  EXPECT_FALSE(film_pair({{"E", 0}}).model.direct_force("elastic"));  // E = 0 is no law
  EXPECT_EQ(elastic_part(film_pair({{"E", 0}})), 0.0);
  const double e10 = elastic_part(film_pair({{"E", 10}}));
  const double e100 = elastic_part(film_pair({{"E", 100}}));
  const double e1000 = elastic_part(film_pair({{"E", 1000}}));
  ASSERT_GT(e10, 0.0);
  EXPECT_NEAR(e100 / e10, 10.0, 1e-9);
  EXPECT_NEAR(e1000 / e100, 10.0, 1e-9);
  // The formula: F = E delta sqrt(a (2 h_min + delta)), delta = h_min / 4, Sigma_xy = -r F n_x n_y / V.
  const double h_min = 0.01 * a, delta = 0.25 * h_min, r = 2 * a + 0.5 * h_min;
  const double force = 100 * delta * std::sqrt(a * (2 * h_min + delta));
  EXPECT_NEAR(e100, r * force * 0.5 / 1000.0 / (mu * gdot), 1e-9 * e100);
}

TEST(ElasticPart, PublishedSignLowersTheViscosity) {
  const Json published_law = {{"E", 100}, {"onset", "film"}, {"sign", "published"}};
  const double repulsive = elastic_part(film_pair({{"E", 100}}));
  const double attractive = elastic_part(film_pair(published_law, "published"));
  EXPECT_LT(attractive, 0.0);
  EXPECT_NEAR(attractive, -repulsive, 1e-9 * repulsive);
}

TEST(ElasticPart, ShearedBubblesFeelMoreOfAStifferFilm) {
  // A dense suspension where pairs enter the film: the part summed over a short run grows with E
  // over the range where deflections sit at or near the cap (E 10 -> 100 at gdot 0.8).
  double previous = 0;
  for (const double modulus : {10.0, 100.0}) {
    Case c = built_shear_case("bubble", "euler", 0.45, 150, 5);
    Json user = c.resolved;
    user["model"]["elastic"]["E"] = modulus;
    c = load_case(user);
    Dynamics d(c, box_of(c), c.particles.positions);
    double sum = 0;
    for (int s = 0; s < 10; ++s) {
      d.step(true);
      const auto found = d.stress().direct.find("elastic");
      if (found != d.stress().direct.end()) sum += found->second(0, 1);
    }
    EXPECT_GT(sum, previous) << "E " << modulus;
    previous = sum;
  }
}
