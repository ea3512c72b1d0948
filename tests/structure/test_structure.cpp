#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/observables/structure.hpp"

namespace froth {
namespace {

// Lattices scaled to a given volume fraction for spheres of diameter d (a = 0.7, not 1/2, so that
// a length-unit slip shows).
constexpr double radius = 0.7;
constexpr double diameter = 2 * radius;

struct Lattice {
  Positions positions;
  Vec3 lengths;
};

// Cubic cells of edge `cell` carrying `basis` (fractions of the cell), n x n x n of them.
Lattice cubic_lattice(const std::vector<Vec3>& basis, double cell, int n) {
  Lattice lattice;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& b : basis) lattice.positions.push_back(cell * (Vec3(i, j, k) + b));
  lattice.lengths = Vec3::Constant(cell * n);
  return lattice;
}

// Cell edge for `per_cell` spheres in a cubic cell at volume fraction phi.
double cell_edge(int per_cell, double phi) { return std::cbrt(per_cell * sphere_volume(radius) / phi); }

Lattice fcc(double phi, int n = 6) {
  return cubic_lattice({{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, cell_edge(4, phi), n);
}

Lattice bcc(double phi, int n = 7) {
  return cubic_lattice({{0, 0, 0}, {0.5, 0.5, 0.5}}, cell_edge(2, phi), n);
}

// HCP with nearest-neighbour distance s in an orthorhombic cell s x sqrt(3) s x sqrt(8/3) s of 4.
Lattice hcp(double s, int nx, int ny, int nz) {
  const double ax = s, ay = std::sqrt(3.0) * s, az = std::sqrt(8.0 / 3.0) * s;
  const std::vector<Vec3> basis = {{0, 0, 0}, {0.5, 0.5, 0}, {0, 1.0 / 3, 0.5}, {0.5, 5.0 / 6, 0.5}};
  Lattice lattice;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        for (const auto& b : basis)
          lattice.positions.push_back(Vec3((i + b.x()) * ax, (j + b.y()) * ay, (k + b.z()) * az));
  lattice.lengths = Vec3(nx * ax, ny * ay, nz * az);
  return lattice;
}

Lattice ideal_gas(int count, double phi, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  const double edge = std::cbrt(count * sphere_volume(radius) / phi);
  Lattice gas;
  for (int i = 0; i < count; ++i) {
    Vec3 x;
    for (int d = 0; d < 3; ++d) x[d] = edge * static_cast<double>(engine() >> 11) * 0x1.0p-53;
    gas.positions.push_back(x);
  }
  gas.lengths = Vec3::Constant(edge);
  return gas;
}

double mean(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double phi_of(const Lattice& lattice) {
  return lattice.positions.size() * sphere_volume(radius) / lattice.lengths.prod();
}

TEST(SphericalHarmonic, MatchesClosedForms) {
  const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized();
  const double c = n.z(), s = std::sqrt(1 - c * c), phi = std::atan2(n.y(), n.x());
  // Y_60 = (1/32) sqrt(13/pi) (231 c^6 - 315 c^4 + 105 c^2 - 5)
  const double y60 = std::sqrt(13 / pi) / 32 * (231 * std::pow(c, 6) - 315 * std::pow(c, 4) + 105 * c * c - 5);
  EXPECT_NEAR(spherical_harmonic(6, 0, n).real(), y60, 1e-13);
  EXPECT_NEAR(spherical_harmonic(6, 0, n).imag(), 0, 1e-15);
  // Y_66 = (1/64) sqrt(3003/pi) s^6 e^{6 i phi}
  const std::complex<double> y66 = std::sqrt(3003 / pi) / 64 * std::pow(s, 6) * std::polar(1.0, 6 * phi);
  EXPECT_NEAR(std::abs(spherical_harmonic(6, 6, n) - y66), 0, 1e-13);
  // Y_11 = -(1/2) sqrt(3 / (2 pi)) s e^{i phi} (Condon-Shortley phase)
  const std::complex<double> y11 = -0.5 * std::sqrt(3 / (2 * pi)) * s * std::polar(1.0, phi);
  EXPECT_NEAR(std::abs(spherical_harmonic(1, 1, n) - y11), 0, 1e-14);
}

TEST(SphericalHarmonic, AdditionTheoremSumsToConstant) {
  // sum_m |Y_6m|^2 = 13 / (4 pi) for every direction, m from -6 to 6.
  for (const Vec3& n : {Vec3(0, 0, 1), Vec3(1, 2, 3), Vec3(-1, 0.2, -0.1)}) {
    double sum = std::norm(spherical_harmonic(6, 0, n));
    for (int m = 1; m <= 6; ++m) sum += 2 * std::norm(spherical_harmonic(6, m, n));
    EXPECT_NEAR(sum, 13 / (4 * pi), 1e-12);
  }
}

TEST(Steinhardt, PerfectFccAndHcp) {
  const Lattice f = fcc(0.5);
  const auto q6 = steinhardt_q(f.positions, LeesEdwardsBox(f.lengths, 0), diameter);
  for (double q : q6) EXPECT_NEAR(q, 0.57452, 1e-4);
  const auto q4 = steinhardt_q(f.positions, LeesEdwardsBox(f.lengths, 0), diameter, 4);
  EXPECT_NEAR(mean(q4), 0.19094, 1e-4);

  // HCP at the FCC nearest-neighbour distance of phi = 0.5 (same density).
  const double s = cell_edge(4, 0.5) / std::sqrt(2.0);
  const Lattice h = hcp(s, 8, 5, 5);
  EXPECT_NEAR(phi_of(h), 0.5, 1e-12);
  const auto q6h = steinhardt_q(h.positions, LeesEdwardsBox(h.lengths, 0), diameter);
  for (double q : q6h) EXPECT_NEAR(q, 0.48476, 1e-4);
  EXPECT_NEAR(mean(steinhardt_q(h.positions, LeesEdwardsBox(h.lengths, 0), diameter, 4)), 0.09722, 1e-4);
}

TEST(Steinhardt, IndependentOfShearOffsetForAnAlignedLattice) {
  // An FCC lattice under a Lees-Edwards offset of a whole number of cells is the same lattice.
  const Lattice f = fcc(0.5);
  LeesEdwardsBox box(f.lengths, 1.0);
  box.set_strain(2 * cell_edge(4, 0.5) / f.lengths.y());  // offset of two cells
  for (double q : steinhardt_q(f.positions, box, diameter)) EXPECT_NEAR(q, 0.57452, 1e-4);
  // Any other offset breaks the lattice across the boundary, and the measure must see it.
  box.set_strain(0.3 * cell_edge(4, 0.5) / f.lengths.y());
  const auto broken = steinhardt_q(f.positions, box, diameter);
  int changed = 0;
  for (double q : broken) changed += std::abs(q - 0.57452) > 1e-3 ? 1 : 0;
  EXPECT_GT(changed, 0);
  EXPECT_LT(changed, static_cast<int>(broken.size()));
}

TEST(Steinhardt, IdealGasIsFarBelowCrystals) {
  // Independent bond directions give E[q6^2] = 1 / n_b exactly (addition theorem), so at the number
  // density of phi = 0.5 (n_b about 13.5 within 1.5 d) q6 is near 0.28; 0.35 leaves room for the
  // Poisson spread of n_b and is far from HCP's 0.48.
  const Lattice gas = ideal_gas(4000, 0.5, 7);
  const auto q6 = steinhardt_q(gas.positions, LeesEdwardsBox(gas.lengths, 0), diameter);
  double mean_square = 0;
  const auto g = local_correlation(gas.positions, LeesEdwardsBox(gas.lengths, 0), diameter);
  const double ideal_neighbours = 0.5 / sphere_volume(0.5) * sphere_volume(1.5);
  double inverse_neighbours = 0;
  for (std::size_t i = 0; i < q6.size(); ++i) {
    mean_square += q6[i] * q6[i] / q6.size();
    const double neighbours = g[i] * ideal_neighbours;
    if (neighbours > 0) inverse_neighbours += 1 / neighbours / q6.size();
  }
  EXPECT_LT(mean(q6), 0.35);
  EXPECT_GT(mean(q6), 0.2);
  EXPECT_NEAR(mean_square, inverse_neighbours, 0.05 * inverse_neighbours);
}

TEST(Crystallinity, FccIsCrystallineGasIsNot) {
  const Lattice f = fcc(0.5);
  const auto crystal = crystallinity(f.positions, LeesEdwardsBox(f.lengths, 0), diameter);
  EXPECT_DOUBLE_EQ(crystal.fraction, 1.0);
  for (int c : crystal.connections) EXPECT_EQ(c, 12);
  const Lattice gas = ideal_gas(4000, 0.5, 3);
  EXPECT_LT(crystallinity(gas.positions, LeesEdwardsBox(gas.lengths, 0), diameter).fraction, 0.01);
}

TEST(Crystallinity, ThresholdsAreSettings) {
  const Lattice f = fcc(0.5);
  CrystallinityOptions strict;
  strict.min_connections = 13;  // more bonds than FCC has
  EXPECT_DOUBLE_EQ(crystallinity(f.positions, LeesEdwardsBox(f.lengths, 0), diameter, strict).fraction, 0.0);
}

TEST(LocalCorrelation, LatticesAtHalfPackingMatchHandCounts) {
  // Within 1.5 d at phi = 0.5: FCC and HCP have their 12 nearest neighbours only (at 1.140 d; the
  // next shell is at 1.612 d), BCC its 8 + 6 (1.108 d and 1.279 d; next 1.809 d). The ideal count is
  // (phi / v) (4/3) pi (1.5 d)^3 = 0.5 * 27 = 13.5, so 12 / 13.5 = 0.889 and 14 / 13.5 = 1.037:
  // physics.md's 0.89 and 1.04.
  const double ideal = 0.5 / sphere_volume(radius) * sphere_volume(1.5 * diameter);
  EXPECT_NEAR(ideal, 13.5, 1e-12);
  const Lattice f = fcc(0.5), b = bcc(0.5);
  const Lattice h = hcp(cell_edge(4, 0.5) / std::sqrt(2.0), 8, 5, 5);
  for (double g : local_correlation(f.positions, LeesEdwardsBox(f.lengths, 0), diameter))
    EXPECT_NEAR(g, 12 / ideal, 1e-12);
  for (double g : local_correlation(h.positions, LeesEdwardsBox(h.lengths, 0), diameter))
    EXPECT_NEAR(g, 12 / ideal, 1e-12);
  for (double g : local_correlation(b.positions, LeesEdwardsBox(b.lengths, 0), diameter))
    EXPECT_NEAR(g, 14 / ideal, 1e-12);
}

TEST(LocalCorrelation, IdealGasAveragesToOne) {
  const Lattice gas = ideal_gas(8000, 0.3, 11);
  const double m = mean(local_correlation(gas.positions, LeesEdwardsBox(gas.lengths, 0), diameter));
  // Mean count 8.1 per particle; the mean over 8000 has a relative spread of about 0.5 %.
  EXPECT_NEAR(m, 1.0, 0.03);
}

TEST(ShellCorrelation, FccShellHoldsAllTwelveNeighbours) {
  const Lattice f = fcc(0.5);
  const auto shells = shell_correlation(f.positions, LeesEdwardsBox(f.lengths, 0), diameter);
  ASSERT_EQ(shells.shell_outer_radius.size(), 15u);
  EXPECT_NEAR(shells.shell_width, 0.1 * diameter, 1e-15);
  // Nearest neighbours at 1.1399 d: shell [1.1, 1.2) d, index 11.
  const double density = 0.5 / sphere_volume(radius);
  const double shell_volume = sphere_volume(1.2 * diameter) - sphere_volume(1.1 * diameter);
  for (int k = 0; k < 15; ++k)
    EXPECT_NEAR(shells.mean[k], k == 11 ? 12 / (density * shell_volume) : 0.0, 1e-9) << k;
  // The shells recombine into Eq. 6.1.
  double count = 0;
  for (int k = 0; k < 15; ++k)
    count += shells.per_particle[0][k] * density *
             (sphere_volume((k + 1) * shells.shell_width) - sphere_volume(k * shells.shell_width));
  EXPECT_NEAR(count, 12, 1e-9);
}

TEST(RadialDistribution, IdealGasIsFlatAndFccHasItsShells) {
  const Lattice gas = ideal_gas(8000, 0.3, 5);
  const auto g = radial_distribution(gas.positions, LeesEdwardsBox(gas.lengths, 0), 3 * diameter, 10);
  for (int k = 3; k < 10; ++k) EXPECT_NEAR(g.g[k], 1.0, 0.08) << k;
  const Lattice f = fcc(0.5);
  const auto gf = radial_distribution(f.positions, LeesEdwardsBox(f.lengths, 0), 1.5 * diameter, 15);
  double neighbours = 0;
  for (int k = 0; k < 15; ++k) {
    const double shell = sphere_volume((k + 1) * gf.bin_width) - sphere_volume(k * gf.bin_width);
    neighbours += gf.g[k] * (0.5 / sphere_volume(radius)) * shell;
  }
  EXPECT_NEAR(neighbours, 12, 1e-9);
  EXPECT_GT(gf.g[11], 0);
  EXPECT_EQ(gf.g[10], 0);
}

TEST(Structure, RejectsBoxesTooSmallForTheRange) {
  const Lattice f = fcc(0.5, 1);  // edge 1.61 d: below 2 x 1.5 d
  EXPECT_THROW(steinhardt_q(f.positions, LeesEdwardsBox(f.lengths, 0), diameter), std::invalid_argument);
}

}  // namespace
}  // namespace froth
