// Structure measures for mixed sizes (issue 17, docs/polydispersity.md): neighbours within
// 1.5 (a_i + a_j), Eq. 6.1 over the ideal-gas count in those pair ranges. Equal radii give the
// one-diameter values exactly; a two-radius rock-salt lattice and random mixtures check the rules.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/config/configuration.hpp"
#include "engine/observables/structure.hpp"

namespace froth {
namespace {

struct Structure {
  Positions positions;
  std::vector<double> radii;
  Vec3 lengths;
  LeesEdwardsBox box() const { return LeesEdwardsBox(lengths, 0); }
};

// n^3 cubic cells of edge `cell` carrying `basis` (fractions of the cell), every particle of radius a.
Structure lattice(const std::vector<Vec3>& basis, double cell, int n, double a) {
  Structure s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& b : basis) s.positions.push_back(cell * (Vec3(i, j, k) + b));
  s.radii.assign(s.positions.size(), a);
  s.lengths = Vec3::Constant(cell * n);
  return s;
}

// Rock salt: a simple cubic lattice of spacing s whose sites alternate between radius a_small
// (x + y + z even) and a_large (odd), in 2n x 2n x 2n sites.
Structure rock_salt(double s, int n, double a_small, double a_large) {
  Structure r;
  for (int i = 0; i < 2 * n; ++i)
    for (int j = 0; j < 2 * n; ++j)
      for (int k = 0; k < 2 * n; ++k) {
        r.positions.push_back(s * Vec3(i, j, k));
        r.radii.push_back((i + j + k) % 2 == 0 ? a_small : a_large);
      }
  r.lengths = Vec3::Constant(2 * n * s);
  return r;
}

// q6 of one particle whose bonds point along `bonds`, from the harmonics directly.
double q6_of(const std::vector<Vec3>& bonds) {
  double sum = 0;
  for (int m = 0; m <= 6; ++m) {
    std::complex<double> q(0, 0);
    for (const Vec3& b : bonds) q += spherical_harmonic(6, m, b);
    q /= static_cast<double>(bonds.size());
    sum += (m == 0 ? 1 : 2) * std::norm(q);
  }
  return std::sqrt(4 * pi / 13 * sum);
}

std::vector<Vec3> octahedral() { return {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}; }

std::vector<Vec3> cuboctahedral() {
  std::vector<Vec3> v;
  for (int a = -1; a <= 1; a += 2)
    for (int b = -1; b <= 1; b += 2) {
      v.emplace_back(a, b, 0);
      v.emplace_back(a, 0, b);
      v.emplace_back(0, a, b);
    }
  return v;
}

double mean(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

TEST(MixedSizes, EqualRadiiAreTheOneDiameterMeasuresExactly) {
  const double a = 0.7;
  const auto cell = [&](int per_cell) { return std::cbrt(per_cell * sphere_volume(a) / 0.5); };
  const Structure fcc = lattice({{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, cell(4), 6, a);
  const Structure bcc = lattice({{0, 0, 0}, {0.5, 0.5, 0.5}}, cell(2), 7, a);
  // HCP (orthorhombic cell of 4) at the FCC nearest-neighbour distance.
  Structure hcp;
  const double s = cell(4) / std::sqrt(2.0);
  const Vec3 edges(s, std::sqrt(3.0) * s, std::sqrt(8.0 / 3.0) * s);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k)
        for (const Vec3& b : {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0, 1.0 / 3, 0.5), Vec3(0.5, 5.0 / 6, 0.5)})
          hcp.positions.push_back((Vec3(i, j, k) + b).cwiseProduct(edges));
  hcp.radii.assign(hcp.positions.size(), a);
  hcp.lengths = Vec3(8, 5, 5).cwiseProduct(edges);
  for (const Structure* each : std::vector<const Structure*>{&fcc, &bcc, &hcp}) {
    const Structure& l = *each;
    EXPECT_EQ(local_correlation(l.positions, l.box(), l.radii), local_correlation(l.positions, l.box(), 2 * a));
    EXPECT_EQ(steinhardt_q(l.positions, l.box(), l.radii), steinhardt_q(l.positions, l.box(), 2 * a));
    const Crystallinity by_radii = crystallinity(l.positions, l.box(), l.radii);
    const Crystallinity by_diameter = crystallinity(l.positions, l.box(), 2 * a);
    EXPECT_EQ(by_radii.connections, by_diameter.connections);
    EXPECT_EQ(by_radii.fraction, by_diameter.fraction);
  }
  // Today's values (tests/structure/test_structure.cpp): FCC q6 0.5745, 12 / 13.5, all crystalline.
  EXPECT_NEAR(mean(steinhardt_q(fcc.positions, fcc.box(), fcc.radii)), 0.57452, 1e-4);
  EXPECT_NEAR(mean(local_correlation(fcc.positions, fcc.box(), fcc.radii)), 12 / 13.5, 1e-12);
  EXPECT_NEAR(mean(local_correlation(bcc.positions, bcc.box(), bcc.radii)), 14 / 13.5, 1e-12);
  EXPECT_NEAR(mean(steinhardt_q(hcp.positions, hcp.box(), hcp.radii)), 0.48476, 1e-4);
}

TEST(MixedSizes, NearlyEqualRadiiAreContinuousWithEqualOnes) {
  // Radii a (1 +- 1e-9): the pair-scaled path (not the equal-radii shortcut) gives the same numbers.
  const double a = 0.5;
  const Structure fcc = lattice({{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}},
                                std::cbrt(4 * sphere_volume(a) / 0.5), 5, a);
  std::vector<double> radii = fcc.radii;
  for (std::size_t i = 0; i < radii.size(); ++i) radii[i] *= 1 + (i % 2 == 0 ? 1e-9 : -1e-9);
  const auto g = local_correlation(fcc.positions, fcc.box(), radii);
  const auto g_equal = local_correlation(fcc.positions, fcc.box(), 2 * a);
  const auto q = steinhardt_q(fcc.positions, fcc.box(), radii);
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(g[i], g_equal[i], 1e-7);
    EXPECT_NEAR(q[i], 0.57452, 1e-4);
  }
  EXPECT_EQ(crystallinity(fcc.positions, fcc.box(), radii).fraction, 1.0);
}

// Spacing 1, radii 0.3 and 0.55. Pair ranges 1.5 (a_i + a_j): small-large 1.275 takes the 6 nearest
// sites (at 1) and not the 8 at sqrt 3; small-small 0.9 and the 12 small sites at sqrt 2 stay out;
// large-large 1.65 takes the 12 large sites at sqrt 2 but not the 6 at 2. So a small particle has the
// 6 octahedral bonds of simple cubic (q6 = 0.35355) and a large one those 6 plus 12 cuboctahedral.
// A single range of 1.5 d (d = 2 x mean radius, 1.275) would give every particle the 6 only.
TEST(MixedSizes, RockSaltWithTwoRadiiHasPairScaledShells) {
  const Structure r = rock_salt(1.0, 3, 0.3, 0.55);
  const auto q6 = steinhardt_q(r.positions, r.box(), r.radii);
  std::vector<Vec3> large_bonds = octahedral();
  for (const Vec3& b : cuboctahedral()) large_bonds.push_back(b);
  const double small_q6 = q6_of(octahedral()), large_q6 = q6_of(large_bonds);
  EXPECT_NEAR(small_q6, 0.353553, 1e-6);  // simple cubic: sqrt(1/8)
  for (std::size_t i = 0; i < q6.size(); ++i)
    EXPECT_NEAR(q6[i], r.radii[i] < 0.5 ? small_q6 : large_q6, 1e-12) << i;

  // Eq. 6.1: 6 or 18 neighbours over sum_j (1/V) (4/3) pi (1.5 (a_i + a_j))^3, summed here by hand.
  const auto g = local_correlation(r.positions, r.box(), r.radii);
  const double volume = r.lengths.prod();
  for (std::size_t i = 0; i < g.size(); ++i) {
    double ideal = 0;
    for (const double a_j : r.radii) ideal += sphere_volume(1.5 * (r.radii[i] + a_j)) / volume;
    EXPECT_NEAR(g[i], (r.radii[i] < 0.5 ? 6 : 18) / ideal, 1e-12) << i;
  }

  // ten Wolde-Frenkel: the large particles' 12 like bonds (identical environments) make them
  // crystalline; the small ones have 6 bonds, fewer than 7.
  const Crystallinity c = crystallinity(r.positions, r.box(), r.radii);
  for (std::size_t i = 0; i < c.connections.size(); ++i) {
    EXPECT_EQ(c.crystalline[i], r.radii[i] > 0.5) << i;
    EXPECT_GE(c.connections[i], r.radii[i] > 0.5 ? 12 : 0) << i;
  }
  EXPECT_EQ(c.fraction, 0.5);

  // The single-diameter rule misses the large particles' second shell.
  const double d = 0.3 + 0.55;
  for (double q : steinhardt_q(r.positions, r.box(), d)) EXPECT_NEAR(q, small_q6, 1e-12);
}

// Uniform random centres with two radii: Eq. 6.1 averages to 1 by construction (each pair range's
// expected count is its ideal-gas share; j = i in the normalisation costs 1/N).
TEST(MixedSizes, IdealGasMixtureAveragesToOne) {
  std::mt19937_64 engine(13);
  const auto u01 = [&] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  Structure gas;
  const int n = 6000;
  for (int i = 0; i < n; ++i) gas.radii.push_back(i % 3 == 0 ? 0.8 : 0.4);
  const double edge = std::cbrt(total_sphere_volume(gas.radii) / 0.3);
  for (int i = 0; i < n; ++i) gas.positions.push_back(edge * Vec3(u01(), u01(), u01()));
  gas.lengths = Vec3::Constant(edge);
  const auto g = local_correlation(gas.positions, gas.box(), gas.radii);
  EXPECT_NEAR(mean(g), 1.0, 0.02);
  // Per species too: the normalisation is per particle.
  double small = 0, large = 0;
  for (int i = 0; i < n; ++i) (i % 3 == 0 ? large : small) += g[i];
  EXPECT_NEAR(large / (n / 3), 1.0, 0.03);
  EXPECT_NEAR(small / (2 * n / 3), 1.0, 0.03);
  EXPECT_LT(crystallinity(gas.positions, gas.box(), gas.radii).fraction, 0.01);
}

TEST(MixedSizes, RandomPackingsOfMixturesAreNotCrystalline) {
  for (const double spread : {0.1, 0.3}) {
    ConfigurationRequest request;
    request.sizes.kind = SizeDistributionKind::lognormal;
    request.sizes.mean = 0.5;
    request.sizes.sd = spread * 0.5;
    request.radius = 0.5;
    request.phi = 0.5;
    request.count = 500;
    const InitialConfiguration c = build_configuration(request);
    const LeesEdwardsBox box(c.box_lengths, 0);
    EXPECT_LT(crystallinity(c.positions, box, c.radii).fraction, 0.01) << spread;
    EXPECT_LT(mean(steinhardt_q(c.positions, box, c.radii)), 0.40) << spread;
    // The builder reports the same measures.
    EXPECT_EQ(c.mean_q6, mean(steinhardt_q(c.positions, box, c.radii)));
  }
}

TEST(MixedSizes, RadiiMustMatchThePositions) {
  const Structure r = rock_salt(1.0, 3, 0.3, 0.55);
  std::vector<double> short_radii(r.radii.begin(), r.radii.end() - 1);
  EXPECT_THROW(steinhardt_q(r.positions, r.box(), short_radii), std::invalid_argument);
  std::vector<double> negative = r.radii;
  negative[3] = -0.3;
  EXPECT_THROW(local_correlation(r.positions, r.box(), negative), std::invalid_argument);
  // The box must hold the largest pair range twice: 2 x 1.5 x 2 x 0.55 = 3.3 > 2.
  const Structure small = rock_salt(1.0, 1, 0.3, 0.55);
  EXPECT_THROW(crystallinity(small.positions, small.box(), small.radii), std::invalid_argument);
}

}  // namespace
}  // namespace froth
