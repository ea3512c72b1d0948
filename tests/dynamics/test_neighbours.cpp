#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string>

#include "engine/geometry/neighbours.hpp"

using namespace froth;

namespace {

Positions random_positions(int n, const Vec3& L, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Positions x(n);
  for (auto& p : x) p = Vec3(u(rng) * L.x(), u(rng) * L.y(), u(rng) * L.z());
  return x;
}

std::set<std::pair<int, int>> brute_force(const Positions& x, const LeesEdwardsBox& box, double reach) {
  std::set<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      if (box.minimum_image(x[j] - x[i]).norm() < reach) pairs.insert({static_cast<int>(i), static_cast<int>(j)});
  return pairs;
}

}  // namespace

// The cell search must find exactly the brute-force pairs at every Lees-Edwards offset, including
// offsets that are not a whole number of cells.
TEST(NeighbourList, CellSearchMatchesBruteForceAtAnyOffset) {
  const Vec3 L(13.0, 11.0, 12.0);
  const Positions x = random_positions(900, L, 7);
  for (double strain : {0.0, 0.13, 0.5, 0.77, 1.31}) {
    LeesEdwardsBox box(L, 1.0);
    box.set_strain(strain);
    NeighbourList list(2.0, 0.4);
    list.rebuild(x, box);
    std::set<std::pair<int, int>> found;
    for (const auto& p : list.pairs()) {
      EXPECT_LT(p.i, p.j);
      found.insert({p.i, p.j});
    }
    EXPECT_EQ(found.size(), list.pairs().size()) << "duplicate pairs at strain " << strain;
    EXPECT_EQ(found, brute_force(x, box, 2.4)) << "strain " << strain;
  }
}

TEST(NeighbourList, KeepsListWhileMotionIsInsideTheSkin) {
  const Vec3 L(10, 10, 10);
  const Positions x = random_positions(300, L, 3);
  LeesEdwardsBox box(L, 1.0);
  NeighbourList list(2.0, 0.4);
  Positions moved(x.size(), Vec3::Zero());
  EXPECT_TRUE(list.update(x, box, moved));
  moved[5] = Vec3(0.05, 0, 0);
  EXPECT_FALSE(list.update(x, box, moved));
  moved[5] = Vec3(0.3, 0, 0);
  EXPECT_TRUE(list.update(x, box, moved));
}

TEST(NeighbourList, RefusesBoxesSmallerThanTwiceTheReach) {
  LeesEdwardsBox box(Vec3(3, 3, 3), 1.0);
  NeighbourList list(2.0, 0.4);
  try {
    list.rebuild(random_positions(10, Vec3(3, 3, 3), 1), box);
    FAIL() << "a box of edge 3 took a reach of 2.4";
  } catch (const std::invalid_argument& e) {
    // (2 x 2.4 / 3)^3 = 4.096: the message tells the user how many more particles fit the reach.
    EXPECT_NE(std::string(e.what()).find("at least 4.10 times as many particles"), std::string::npos) << e.what();
  }
}

// Mixed radii: with a pair range each pair is listed only within its own range + skin, by the cell
// search (large box) and the all-pairs search (small box) alike, in the same order as without it.
TEST(NeighbourList, APairRangeKeepsEachPairWithinItsOwnReach) {
  for (const Vec3& L : {Vec3(13.0, 11.0, 12.0), Vec3(5.0, 5.0, 5.0)}) {
    const Positions x = random_positions(L.x() > 10 ? 900 : 80, L, 11);
    std::vector<double> radii(x.size());
    for (std::size_t i = 0; i < radii.size(); ++i) radii[i] = i % 3 == 0 ? 0.7 : 0.3;
    LeesEdwardsBox box(L, 1.0);
    box.set_strain(0.37);
    const double range = 2 * 0.7 + 0.6, skin = 0.3;
    NeighbourList full(range, skin), own(range, skin);
    own.set_pair_range([&](int i, int j) { return radii[i] + radii[j] + 0.6; });
    full.rebuild(x, box);
    own.rebuild(x, box);
    std::vector<PairIndex> expected;
    for (const PairIndex& p : full.pairs()) {
      const double reach = radii[p.i] + radii[p.j] + 0.6 + skin;
      if (box.minimum_image(x[p.j] - x[p.i]).squaredNorm() < reach * reach) expected.push_back(p);
    }
    ASSERT_EQ(own.pairs().size(), expected.size()) << "box " << L.x();
    for (std::size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(own.pairs()[k].i, expected[k].i);
      EXPECT_EQ(own.pairs()[k].j, expected[k].j);
    }
    EXPECT_LT(own.pairs().size(), full.pairs().size()) << "the small pairs' reach is shorter";
  }
}
