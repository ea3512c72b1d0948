#pragma once
// Structure measures of a periodic configuration (physics.md 8). Every function takes the positions,
// the LeesEdwardsBox they live in (pair vectors by minimum image, Lees-Edwards shift included) and the
// particle diameter d; neighbour ranges are given in diameters. Each box edge must exceed twice the
// largest range used (std::invalid_argument otherwise).
//
// Mixed sizes (issue 17, docs/polydispersity.md): the overloads taking one radius per particle scale
// every neighbour range with the pair, range (a_i + a_j) (= range d at equal radii), and Eq. 6.1
// divides by the ideal-gas count within those pair ranges. Given equal radii they are the diameter
// forms exactly (they call them).
#include <complex>
#include <vector>

#include "engine/core/vec.hpp"
#include "engine/geometry/box.hpp"

namespace froth {

// The paper's cut for neighbours (Eq. 6.1 and its q6): 1.5 d.
inline constexpr double neighbour_range_diameters = 1.5;

// Per-particle correlation of the paper's Eq. 6.1: the number of neighbours with centre distance
// below range * d, divided by the number an ideal gas of the same density would hold there,
// (N/V) (4/3) pi (range d)^3. One number per particle.
std::vector<double> local_correlation(const Positions& positions, const LeesEdwardsBox& box,
                                      double diameter,
                                      double range_diameters = neighbour_range_diameters);

// Mixed sizes: neighbours j of i with r_ij < range (a_i + a_j), divided by the ideal-gas count
// sum_j (1/V) (4/3) pi (range (a_i + a_j))^3 over all N particles j (i included, as N/V above).
std::vector<double> local_correlation(const Positions& positions, const LeesEdwardsBox& box,
                                      const std::vector<double>& radii,
                                      double range_diameters = neighbour_range_diameters);

// Eq. 6.1 resolved in shells [k w, (k+1) w) of width w = shell_diameters * d up to range * d:
// per_particle[i][k] = (neighbours of i in shell k) / ((N/V) * shell volume).
struct ShellCorrelation {
  double shell_width = 0;                     // in length units
  std::vector<double> shell_outer_radius;     // in length units, one per shell
  std::vector<std::vector<double>> per_particle;  // N rows of shell values
  std::vector<double> mean;                   // over particles, per shell
};
ShellCorrelation shell_correlation(const Positions& positions, const LeesEdwardsBox& box,
                                   double diameter, double shell_diameters = 0.1,
                                   double range_diameters = neighbour_range_diameters);

// Normalised spherical harmonic Y_lm(theta, phi) of the direction n (|n| > 0), m >= 0, built from
// the associated Legendre recurrence (Condon-Shortley phase included).
std::complex<double> spherical_harmonic(int l, int m, const Vec3& n);

// Steinhardt local bond order: q_lm(i) = mean over neighbours j (r_ij < range d) of Y_lm(r_ij),
// q_l(i) = sqrt(4 pi / (2l + 1) sum_m |q_lm(i)|^2). A particle without neighbours gets 0.
// Perfect lattices with nearest neighbours only: q6 = 0.5745 (FCC), 0.4848 (HCP), 0.6633 (ICO).
std::vector<double> steinhardt_q(const Positions& positions, const LeesEdwardsBox& box,
                                 double diameter, int l = 6,
                                 double range_diameters = neighbour_range_diameters);
// Mixed sizes: neighbours j of i with r_ij < range (a_i + a_j).
std::vector<double> steinhardt_q(const Positions& positions, const LeesEdwardsBox& box,
                                 const std::vector<double>& radii, int l = 6,
                                 double range_diameters = neighbour_range_diameters);

// ten Wolde-Frenkel crystalline particles: a bond i-j (r_ij < range d) is "connected" when the
// normalised product sum_m q6m(i) q6m(j)* / (|q6(i)| |q6(j)|) exceeds bond_threshold; a particle
// with at least min_connections connected bonds is crystalline.
struct CrystallinityOptions {
  double bond_threshold = 0.7;
  int min_connections = 7;
  double range_diameters = neighbour_range_diameters;
};
struct Crystallinity {
  std::vector<int> connections;  // per particle
  std::vector<bool> crystalline; // per particle
  double fraction = 0;           // of crystalline particles
};
Crystallinity crystallinity(const Positions& positions, const LeesEdwardsBox& box, double diameter,
                            const CrystallinityOptions& options = {});
// Mixed sizes: bonds i-j with r_ij < range (a_i + a_j).
Crystallinity crystallinity(const Positions& positions, const LeesEdwardsBox& box, const std::vector<double>& radii,
                            const CrystallinityOptions& options = {});

// Radial distribution g(r) in bins of width r_max / bins over [0, r_max), normalised by the ideal
// gas count (N/V) * shell volume per particle. r_max in length units, below half the smallest edge.
struct RadialDistribution {
  double bin_width = 0;
  std::vector<double> r;  // bin centres
  std::vector<double> g;
};
RadialDistribution radial_distribution(const Positions& positions, const LeesEdwardsBox& box,
                                       double r_max, int bins);

// The box means that a run or a configuration reports.
struct StructureSummary {
  double mean_correlation = 0;  // mean of local_correlation
  double mean_q6 = 0;
  double crystalline_fraction = 0;
};
StructureSummary summarize_structure(const Positions& positions, const LeesEdwardsBox& box,
                                     double diameter, const CrystallinityOptions& options = {});
StructureSummary summarize_structure(const Positions& positions, const LeesEdwardsBox& box,
                                     const std::vector<double>& radii, const CrystallinityOptions& options = {});

}  // namespace froth
