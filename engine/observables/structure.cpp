#include "engine/observables/structure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/config/cell_grid.hpp"
#include "engine/config/size_distribution.hpp"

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

// Each particle's neighbours within `cutoff` that `keep(i, j, r2)` accepts: partner indices and pair
// vectors, in the grid's order.
struct Neighbourhood {
  std::vector<std::vector<int>> partners;
  std::vector<std::vector<Vec3>> vectors;
};

template <class Keep>
Neighbourhood gather_neighbours(const Positions& positions, const LeesEdwardsBox& box, double cutoff, Keep keep) {
  detail::CellGrid grid(box, cutoff);
  grid.assign(positions);
  Neighbourhood n;
  n.partners.resize(positions.size());
  n.vectors.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const int id = static_cast<int>(i);
    grid.for_each_neighbour(grid.position(id), id, [&](int j, const Vec3& dr, double r2) {
      if (!keep(id, j, r2)) return true;
      n.partners[i].push_back(j);
      n.vectors[i].push_back(dr);
      return true;
    });
  }
  return n;
}

// Every neighbour within `cutoff`.
Neighbourhood neighbours_within(const Positions& positions, const LeesEdwardsBox& box, double cutoff) {
  return gather_neighbours(positions, box, cutoff, [](int, int, double) { return true; });
}

std::vector<std::vector<Vec3>> neighbour_vectors(const Positions& positions,
                                                 const LeesEdwardsBox& box, double cutoff) {
  return neighbours_within(positions, box, cutoff).vectors;
}

void require_radii(const std::vector<double>& radii, const Positions& positions) {
  if (radii.size() != positions.size())
    throw std::invalid_argument("structure: " + std::to_string(radii.size()) + " radii for " +
                                std::to_string(positions.size()) + " particles");
  for (double r : radii) require_positive(r, "every radius");
}

// Mixed sizes: neighbours with r_ij < range (a_i + a_j).
Neighbourhood pair_scaled_neighbours(const Positions& positions, const LeesEdwardsBox& box,
                                     const std::vector<double>& radii, double range_diameters) {
  require_positive(range_diameters, "range");
  const double largest = *std::max_element(radii.begin(), radii.end());
  return gather_neighbours(positions, box, range_diameters * 2 * largest, [&](int i, int j, double r2) {
    const double range = range_diameters * (radii[i] + radii[j]);
    return r2 < range * range;
  });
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

// ten Wolde-Frenkel crystallinity over the given bonds.
Crystallinity connected_bonds(const Neighbourhood& neighbours, const CrystallinityOptions& options) {
  constexpr int l = 6;
  const std::size_t n = neighbours.partners.size();
  const auto q = bond_order_vectors(neighbours.vectors, l);
  std::vector<double> norm(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) norm[i] = std::sqrt(full_dot(q[i], q[i]));

  Crystallinity result;
  result.connections.assign(n, 0);
  result.crystalline.assign(n, false);
  std::size_t crystalline = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int j : neighbours.partners[i]) {
      if (norm[i] == 0 || norm[j] == 0) continue;
      if (full_dot(q[i], q[j]) / (norm[i] * norm[j]) > options.bond_threshold)
        ++result.connections[i];
    }
    result.crystalline[i] = result.connections[i] >= options.min_connections;
    crystalline += result.crystalline[i] ? 1 : 0;
  }
  result.fraction = n == 0 ? 0.0 : static_cast<double>(crystalline) / static_cast<double>(n);
  return result;
}

std::vector<double> q_magnitudes(const std::vector<std::vector<Vec3>>& neighbours, int l) {
  if (l < 0) throw std::invalid_argument("steinhardt_q: l must be >= 0");
  const auto q = bond_order_vectors(neighbours, l);
  std::vector<double> result(q.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    result[i] = std::sqrt(4 * pi / (2 * l + 1) * full_dot(q[i], q[i]));
  return result;
}

double mean_of(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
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
  return q_magnitudes(neighbour_vectors(positions, box, range_diameters * diameter), l);
}

std::vector<double> steinhardt_q(const Positions& positions, const LeesEdwardsBox& box,
                                 const std::vector<double>& radii, int l, double range_diameters) {
  require_radii(radii, positions);
  if (equal_radii(radii)) return steinhardt_q(positions, box, radii.empty() ? 1.0 : 2 * radii.front(), l, range_diameters);
  if (l < 0) throw std::invalid_argument("steinhardt_q: l must be >= 0");
  return q_magnitudes(pair_scaled_neighbours(positions, box, radii, range_diameters).vectors, l);
}

std::vector<double> local_correlation(const Positions& positions, const LeesEdwardsBox& box,
                                      const std::vector<double>& radii, double range_diameters) {
  require_radii(radii, positions);
  if (equal_radii(radii))
    return local_correlation(positions, box, radii.empty() ? 1.0 : 2 * radii.front(), range_diameters);
  const Neighbourhood neighbours = pair_scaled_neighbours(positions, box, radii, range_diameters);
  // sum_j (a_i + a_j)^3 = N a_i^3 + 3 a_i^2 S1 + 3 a_i S2 + S3, S_k = sum_j a_j^k (j = i included).
  double s1 = 0, s2 = 0, s3 = 0;
  for (double a : radii) {
    s1 += a;
    s2 += a * a;
    s3 += a * a * a;
  }
  const double n = static_cast<double>(radii.size());
  const double scale = sphere_volume(range_diameters) / box.volume();
  std::vector<double> correlation(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double a = radii[i];
    const double ideal = scale * (n * a * a * a + 3 * a * a * s1 + 3 * a * s2 + s3);
    correlation[i] = static_cast<double>(neighbours.vectors[i].size()) / ideal;
  }
  return correlation;
}

Crystallinity crystallinity(const Positions& positions, const LeesEdwardsBox& box, const std::vector<double>& radii,
                            const CrystallinityOptions& options) {
  require_radii(radii, positions);
  if (equal_radii(radii)) return crystallinity(positions, box, radii.empty() ? 1.0 : 2 * radii.front(), options);
  return connected_bonds(pair_scaled_neighbours(positions, box, radii, options.range_diameters), options);
}

Crystallinity crystallinity(const Positions& positions, const LeesEdwardsBox& box, double diameter,
                            const CrystallinityOptions& options) {
  require_positive(diameter, "diameter");
  require_positive(options.range_diameters, "range");
  return connected_bonds(neighbours_within(positions, box, options.range_diameters * diameter), options);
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

namespace {

// `sizes`: one diameter, or one radius per particle.
template <class Sizes>
StructureSummary summarize(const Positions& positions, const LeesEdwardsBox& box, const Sizes& sizes,
                           const CrystallinityOptions& options) {
  StructureSummary summary;
  if (positions.empty()) return summary;
  summary.mean_correlation = mean_of(local_correlation(positions, box, sizes, options.range_diameters));
  summary.mean_q6 = mean_of(steinhardt_q(positions, box, sizes, 6, options.range_diameters));
  summary.crystalline_fraction = crystallinity(positions, box, sizes, options).fraction;
  return summary;
}

}  // namespace

StructureSummary summarize_structure(const Positions& positions, const LeesEdwardsBox& box,
                                     double diameter, const CrystallinityOptions& options) {
  return summarize(positions, box, diameter, options);
}

StructureSummary summarize_structure(const Positions& positions, const LeesEdwardsBox& box,
                                     const std::vector<double>& radii, const CrystallinityOptions& options) {
  return summarize(positions, box, radii, options);
}

}  // namespace froth
