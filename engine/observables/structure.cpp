#include "engine/observables/structure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/config/cell_grid.hpp"

namespace froth {
namespace {

using Complex = std::complex<double>;

void require_positive(double value, const char* what) {
  if (!(value > 0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("structure: ") + what + " must be positive and finite");
}

double number_density(const Positions& positions, const LeesEdwardsBox& box) {
  return static_cast<double>(positions.size()) / box.volume();
}

// Every neighbour vector within `cutoff`, per particle.
std::vector<std::vector<Vec3>> neighbour_vectors(const Positions& positions,
                                                 const LeesEdwardsBox& box, double cutoff) {
  detail::CellGrid grid(box, cutoff);
  grid.assign(positions);
  std::vector<std::vector<Vec3>> neighbours(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    grid.for_each_neighbour(grid.position(static_cast<int>(i)), static_cast<int>(i),
                            [&](int, const Vec3& dr, double) {
                              neighbours[i].push_back(dr);
                              return true;
                            });
  return neighbours;
}

// Y_lm(n) for m = 0..l. With s = sin(theta), P_l^m(cos theta) = s^m Q_l^m(cos theta) where Q obeys
// the same three-term recurrence in l as P, starting from Q_m^m = (-1)^m (2m-1)!!, and
// s^m e^{i m phi} = ((x + i y) / r)^m: no angles, no poles.
void harmonics(int l, const Vec3& n, std::vector<Complex>& out) {
  const double r = n.norm();
  const double c = n.z() / r;
  const Complex e(n.x() / r, n.y() / r);
  out.assign(static_cast<std::size_t>(l) + 1, Complex(0, 0));
  Complex e_power(1, 0);
  double q_mm = 1;  // Q_m^m
  for (int m = 0; m <= l; ++m) {
    if (m > 0) {
      q_mm *= -(2.0 * m - 1);
      e_power *= e;
    }
    double q_prev = 0, q = q_mm;  // Q_{m-1}^m = 0, Q_m^m
    for (int k = m + 1; k <= l; ++k) {
      const double q_next = ((2.0 * k - 1) * c * q - (k + m - 1.0) * q_prev) / (k - m);
      q_prev = q;
      q = q_next;
    }
    double ratio = 1;  // (l-m)! / (l+m)!
    for (int k = l - m + 1; k <= l + m; ++k) ratio /= k;
    out[m] = std::sqrt((2.0 * l + 1) / (4 * pi) * ratio) * q * e_power;
  }
}

// q_lm(i) for m = 0..l (negative m follow from q_l,-m = (-1)^m conj(q_lm)).
std::vector<std::vector<Complex>> bond_order_vectors(const std::vector<std::vector<Vec3>>& neighbours,
                                                     int l) {
  std::vector<std::vector<Complex>> q(neighbours.size(),
                                      std::vector<Complex>(static_cast<std::size_t>(l) + 1));
  std::vector<Complex> y;
  for (std::size_t i = 0; i < neighbours.size(); ++i) {
    if (neighbours[i].empty()) continue;
    for (const Vec3& dr : neighbours[i]) {
      harmonics(l, dr, y);
      for (int m = 0; m <= l; ++m) q[i][m] += y[m];
    }
    for (auto& value : q[i]) value /= static_cast<double>(neighbours[i].size());
  }
  return q;
}

// sum over m = -l..l of a_m conj(b_m), real because both obey the (-1)^m conjugate symmetry.
double full_dot(const std::vector<Complex>& a, const std::vector<Complex>& b) {
  double sum = (a[0] * std::conj(b[0])).real();
  for (std::size_t m = 1; m < a.size(); ++m) sum += 2 * (a[m] * std::conj(b[m])).real();
  return sum;
}

}  // namespace

std::complex<double> spherical_harmonic(int l, int m, const Vec3& n) {
  if (l < 0 || m < 0 || m > l) throw std::invalid_argument("spherical_harmonic: need 0 <= m <= l");
  if (!(n.norm() > 0)) throw std::invalid_argument("spherical_harmonic: zero direction");
  std::vector<Complex> y;
  harmonics(l, n, y);
  return y[m];
}

std::vector<double> local_correlation(const Positions& positions, const LeesEdwardsBox& box,
                                      double diameter, double range_diameters) {
  require_positive(diameter, "diameter");
  require_positive(range_diameters, "range");
  const double range = range_diameters * diameter;
  const auto neighbours = neighbour_vectors(positions, box, range);
  const double ideal = number_density(positions, box) * sphere_volume(range);
  std::vector<double> correlation(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    correlation[i] = static_cast<double>(neighbours[i].size()) / ideal;
  return correlation;
}

ShellCorrelation shell_correlation(const Positions& positions, const LeesEdwardsBox& box,
                                   double diameter, double shell_diameters,
                                   double range_diameters) {
  require_positive(diameter, "diameter");
  require_positive(shell_diameters, "shell width");
  require_positive(range_diameters, "range");
  const int shells = static_cast<int>(std::lround(range_diameters / shell_diameters));
  if (shells < 1) throw std::invalid_argument("structure: range must hold at least one shell");
  ShellCorrelation result;
  result.shell_width = shell_diameters * diameter;
  const double range = shells * result.shell_width;
  const auto neighbours = neighbour_vectors(positions, box, range);
  const double density = number_density(positions, box);
  std::vector<double> ideal(shells);
  for (int k = 0; k < shells; ++k) {
    const double outer = (k + 1) * result.shell_width;
    result.shell_outer_radius.push_back(outer);
    ideal[k] = density * (sphere_volume(outer) - sphere_volume(k * result.shell_width));
  }
  result.per_particle.assign(positions.size(), std::vector<double>(shells, 0.0));
  result.mean.assign(shells, 0.0);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (const Vec3& dr : neighbours[i]) {
      const int k = std::min(shells - 1, static_cast<int>(dr.norm() / result.shell_width));
      result.per_particle[i][k] += 1;
    }
    for (int k = 0; k < shells; ++k) {
      result.per_particle[i][k] /= ideal[k];
      result.mean[k] += result.per_particle[i][k] / static_cast<double>(positions.size());
    }
  }
  return result;
}

std::vector<double> steinhardt_q(const Positions& positions, const LeesEdwardsBox& box,
                                 double diameter, int l, double range_diameters) {
  require_positive(diameter, "diameter");
  require_positive(range_diameters, "range");
  if (l < 0) throw std::invalid_argument("steinhardt_q: l must be >= 0");
  const auto q = bond_order_vectors(neighbour_vectors(positions, box, range_diameters * diameter), l);
  std::vector<double> result(positions.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    result[i] = std::sqrt(4 * pi / (2 * l + 1) * full_dot(q[i], q[i]));
  return result;
}

Crystallinity crystallinity(const Positions& positions, const LeesEdwardsBox& box, double diameter,
                            const CrystallinityOptions& options) {
  require_positive(diameter, "diameter");
  require_positive(options.range_diameters, "range");
  constexpr int l = 6;
  const double range = options.range_diameters * diameter;
  detail::CellGrid grid(box, range);
  grid.assign(positions);
  std::vector<std::vector<int>> partners(positions.size());
  std::vector<std::vector<Vec3>> neighbours(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    grid.for_each_neighbour(grid.position(static_cast<int>(i)), static_cast<int>(i),
                            [&](int j, const Vec3& dr, double) {
                              partners[i].push_back(j);
                              neighbours[i].push_back(dr);
                              return true;
                            });
  const auto q = bond_order_vectors(neighbours, l);
  std::vector<double> norm(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) norm[i] = std::sqrt(full_dot(q[i], q[i]));

  Crystallinity result;
  result.connections.assign(positions.size(), 0);
  result.crystalline.assign(positions.size(), false);
  std::size_t crystalline = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (int j : partners[i]) {
      if (norm[i] == 0 || norm[j] == 0) continue;
      if (full_dot(q[i], q[j]) / (norm[i] * norm[j]) > options.bond_threshold)
        ++result.connections[i];
    }
    result.crystalline[i] = result.connections[i] >= options.min_connections;
    crystalline += result.crystalline[i] ? 1 : 0;
  }
  result.fraction =
      positions.empty() ? 0.0 : static_cast<double>(crystalline) / static_cast<double>(positions.size());
  return result;
}

RadialDistribution radial_distribution(const Positions& positions, const LeesEdwardsBox& box,
                                       double r_max, int bins) {
  require_positive(r_max, "r_max");
  if (bins < 1) throw std::invalid_argument("radial_distribution: bins must be >= 1");
  RadialDistribution result;
  result.bin_width = r_max / bins;
  std::vector<double> counts(bins, 0.0);
  const auto neighbours = neighbour_vectors(positions, box, r_max);
  for (const auto& list : neighbours)
    for (const Vec3& dr : list)
      counts[std::min(bins - 1, static_cast<int>(dr.norm() / result.bin_width))] += 1;
  const double density = number_density(positions, box);
  const double n = static_cast<double>(positions.size());
  for (int k = 0; k < bins; ++k) {
    const double inner = k * result.bin_width, outer = (k + 1) * result.bin_width;
    result.r.push_back(0.5 * (inner + outer));
    const double ideal = n * density * (sphere_volume(outer) - sphere_volume(inner));
    result.g.push_back(n > 0 ? counts[k] / ideal : 0.0);
  }
  return result;
}

StructureSummary summarize_structure(const Positions& positions, const LeesEdwardsBox& box,
                                     double diameter, const CrystallinityOptions& options) {
  StructureSummary summary;
  if (positions.empty()) return summary;
  const auto mean = [](const std::vector<double>& values) {
    double sum = 0;
    for (double v : values) sum += v;
    return sum / static_cast<double>(values.size());
  };
  summary.mean_correlation = mean(local_correlation(positions, box, diameter, options.range_diameters));
  summary.mean_q6 = mean(steinhardt_q(positions, box, diameter, 6, options.range_diameters));
  summary.crystalline_fraction = crystallinity(positions, box, diameter, options).fraction;
  return summary;
}

}  // namespace froth
