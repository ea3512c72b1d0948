#include "engine/config/configuration.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/config/cell_grid.hpp"
#include "engine/config/uniform_random.hpp"
#include "engine/geometry/box.hpp"
#include "engine/observables/structure.hpp"

namespace froth {
namespace {

// Bump when the construction changes, so cached configurations are rebuilt.
constexpr int builder_version = 1;

// Reduced units: d = 1.
constexpr double reduced_sphere_volume = pi / 6;
constexpr double soft_cutoff = 1.01;  // r_c of the soft potential (physics.md 6)
// Hard core kept in reduced units, a hair above d so that scaling by d cannot round a contact below 2a.
constexpr double hard_core = 1.0 + 1e-9;

std::string shortest(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

using Random = detail::UniformRandom;

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument("configuration: " + message); }

// Everything but the phi ceiling (configuration_layout serves case resolution, which has its own).
void validate_shape(const ConfigurationRequest& r) {
  if (!(r.radius > 0) || !std::isfinite(r.radius))
    fail("radius must be positive and finite, got " + shortest(r.radius));
  r.sizes.validate();
  if (!r.sizes.monodisperse() && !(std::abs(r.sizes.number_mean_radius() - r.radius) <= 1e-12 * r.radius))
    fail("radius " + shortest(r.radius) + " is not the number mean " + shortest(r.sizes.number_mean_radius()) +
         " of the size distribution");
  if (!(r.phi > 0) || !std::isfinite(r.phi)) fail("phi must be positive, got " + shortest(r.phi));
  const bool by_count = r.count > 0, by_box = r.box > 0;
  if (by_count == by_box) fail("give exactly one of count > 0 or box > 0");
  if (r.count < 0) fail("count must be positive, got " + std::to_string(r.count));
  if (r.replicate < 1) fail("replicate must be >= 1, got " + std::to_string(r.replicate));
  if (by_count && r.replicate != 1) fail("replicate needs box, not count");
  if (by_box && !std::isfinite(r.box)) fail("box must be finite");
  if (r.max_sweeps < 0) fail("max_sweeps must be >= 0");
  if (!(r.target_displacement_diameters >= 0)) fail("target displacement must be >= 0");
  if (r.max_minimiser_iterations < 1) fail("max_minimiser_iterations must be >= 1");
}

void validate(const ConfigurationRequest& r) {
  validate_shape(r);
  if (r.phi > max_random_phi)
    fail("phi = " + shortest(r.phi) + " is above " + shortest(max_random_phi) +
         ", the limit for random configurations (random close packing is about 0.64)");
}

// Contact distances a_i + a_j in reduced units: 1 (= d) for every pair when monodisperse (no radii).
class Contacts {
 public:
  explicit Contacts(const std::vector<double>& reduced_radii) : radii_(reduced_radii) {
    if (!radii_.empty()) largest_ = 2 * *std::max_element(radii_.begin(), radii_.end());
  }
  double operator()(int i, int j) const { return radii_.empty() ? 1.0 : radii_[i] + radii_[j]; }
  double largest() const { return largest_; }  // of any pair

 private:
  const std::vector<double>& radii_;
  double largest_ = 1.0;
};

// The base box: its count, edge (in d) and radii, drawn first from `random` (nothing is drawn when
// monodisperse, so the positions that follow are those of the monodisperse builder).
ConfigurationLayout plan(const ConfigurationRequest& request, Random& random) {
  ConfigurationLayout layout;
  const bool monodisperse = request.sizes.monodisperse();
  if (request.count > 0) {
    layout.base_count = request.count;
    if (!monodisperse) layout.reduced_radii = sample_reduced_radii(request.sizes, request.radius, request.count, random);
    const double volume =
        monodisperse ? request.count * reduced_sphere_volume : total_sphere_volume(layout.reduced_radii);
    layout.base_edge = std::cbrt(volume / request.phi);
    return layout;
  }
  layout.base_edge = request.box;
  const double exact = request.phi * std::pow(layout.base_edge, 3) / reduced_sphere_volume;
  const double per_sphere = monodisperse ? 1.0 : request.sizes.mean_volume_ratio();
  if (exact / per_sphere > std::numeric_limits<int>::max() / 2.0) fail("box too large");
  layout.base_count = static_cast<int>(std::lround(monodisperse ? exact : exact / per_sphere));
  if (!monodisperse) layout.reduced_radii = sample_reduced_radii(request.sizes, request.radius, layout.base_count, random);
  return layout;
}

LeesEdwardsBox cubic_box(double edge) { return LeesEdwardsBox(Vec3::Constant(edge), 0.0); }

Positions random_placement(int count, double edge, Random& random) {
  Positions positions(count);
  for (auto& x : positions)
    for (int d = 0; d < 3; ++d) x[d] = edge * random.u01();
  return positions;
}

// Orders particles by cell (x fastest), so that neighbours sit close in memory: the force loops are
// bound by memory access, and random placement leaves a random order (5x slower at N = 30k).
void sort_spatially(Positions& x, std::vector<double>& radii, double edge) {
  const int cells = std::max(1, static_cast<int>(edge));
  const auto cell_of = [&](const Vec3& p) {
    long long index = 0;
    for (int d = 2; d >= 0; --d)
      index = index * cells + std::min(cells - 1, static_cast<int>(p[d] / edge * cells));
    return index;
  };
  std::vector<std::pair<long long, int>> order(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) order[i] = {cell_of(x[i]), static_cast<int>(i)};
  std::sort(order.begin(), order.end());
  Positions sorted(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) sorted[i] = x[order[i].second];
  x = std::move(sorted);
  if (radii.empty()) return;
  std::vector<double> sorted_radii(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i) sorted_radii[i] = radii[order[i].second];
  radii = std::move(sorted_radii);
}

// Soft-potential forces, r_c = 1.01 (a_i + a_j) per pair; returns the smallest r / (a_i + a_j) below
// the cutoff (the cutoff factor if none): at equal radii the smallest centre distance in d.
double soft_forces(detail::CellGrid& grid, const Positions& x, const Contacts& contacts, Positions& force) {
  grid.assign(x);
  double min_ratio2 = soft_cutoff * soft_cutoff;
  constexpr double amplitude = 1.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int id = static_cast<int>(i);
    Vec3 f = Vec3::Zero();
    grid.for_each_neighbour(grid.position(id), id, [&](int j, const Vec3& dr, double r2) {
      const double contact = contacts(id, j), cutoff = soft_cutoff * contact;
      if (r2 >= cutoff * cutoff) return true;  // within the grid's range (the largest pair's), not this pair's
      min_ratio2 = std::min(min_ratio2, r2 / (contact * contact));
      const double r = std::sqrt(r2);
      if (r > 0)  // -dE/dr along -dr: pushes i away from j
        f -= amplitude * pi / cutoff * std::sin(pi * r / cutoff) / r * dr;
      return true;
    });
    force[i] = f;
  }
  return std::sqrt(min_ratio2);
}

double dot(const Positions& a, const Positions& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i].dot(b[i]);
  return sum;
}

// FIRE (Bitzek et al. 2006, with the velocity mixing after the Euler kick as in FIRE 2.0) until every
// pair is at least a_i + a_j apart. Returns the iterations used.
int remove_overlaps(Positions& x, const Contacts& contacts, double edge, int max_iterations) {
  detail::CellGrid grid(cubic_box(edge), soft_cutoff * contacts.largest());
  constexpr double dt_start = 0.05, dt_max = 0.25, dt_min = 1e-3, max_step = 0.1;
  constexpr double alpha_start = 0.1, f_alpha = 0.99, f_inc = 1.1, f_dec = 0.5;
  constexpr int n_min = 5;
  Positions v(x.size(), Vec3::Zero()), f(x.size());
  double dt = dt_start, alpha = alpha_start, min_distance = soft_forces(grid, x, contacts, f);
  int positive_steps = 0;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    if (min_distance >= hard_core) return iteration;
    if (dot(f, v) > 0) {
      if (++positive_steps > n_min) {
        dt = std::min(dt * f_inc, dt_max);
        alpha *= f_alpha;
      }
    } else {
      positive_steps = 0;
      dt = std::max(dt * f_dec, dt_min);
      alpha = alpha_start;
      for (auto& vi : v) vi.setZero();
    }
    for (std::size_t i = 0; i < x.size(); ++i) v[i] += dt * f[i];
    const double f_norm = std::sqrt(dot(f, f)), v_norm = std::sqrt(dot(v, v));
    const double mix = f_norm > 0 ? alpha * v_norm / f_norm : 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      v[i] = (1 - alpha) * v[i] + mix * f[i];
      Vec3 step = dt * v[i];
      const double length = step.norm();
      if (length > max_step) step *= max_step / length;
      x[i] += step;
    }
    min_distance = soft_forces(grid, x, contacts, f);
  }
  if (min_distance >= hard_core) return max_iterations;
  throw std::runtime_error("configuration: the soft-potential minimiser did not remove the overlaps "
                           "within " + std::to_string(max_iterations) +
                           " iterations (closest pair at " + shortest(min_distance) +
                           " of its contact distance a_i + a_j, = d at equal radii); phi is too close to "
                           "jamming or the iteration cap too low");
}

Positions replicate_box(const Positions& base, double edge, int copies) {
  Positions result;
  result.reserve(base.size() * copies * copies * copies);
  for (int k = 0; k < copies; ++k)
    for (int j = 0; j < copies; ++j)
      for (int i = 0; i < copies; ++i)
        for (const auto& x : base) result.push_back(x + edge * Vec3(i, j, k));
  return result;
}

// The radii of replicate_box's copies, in its order.
std::vector<double> replicate_radii(const std::vector<double>& base, int copies) {
  std::vector<double> result;
  result.reserve(base.size() * copies * copies * copies);
  for (int n = 0; n < copies * copies * copies; ++n) result.insert(result.end(), base.begin(), base.end());
  return result;
}

struct Randomisation {
  double mean_displacement = 0;  // in d
  int sweeps = 0;
  double acceptance = 0;
};

// Hard-sphere Monte Carlo moves that never create an overlap, sweeping particles in order, with the
// step size tuned between sweeps towards 30-50 % acceptance.
Randomisation randomise(Positions& x, const Contacts& contacts, double edge, const ConfigurationRequest& request,
                        Random& random) {
  Randomisation result;
  detail::CellGrid grid(cubic_box(edge), hard_core * contacts.largest());
  grid.assign(x);
  Positions displacement(x.size(), Vec3::Zero());
  double step = 0.1;
  long long accepted = 0, attempted = 0;
  while (result.sweeps < request.max_sweeps &&
         result.mean_displacement < request.target_displacement_diameters) {
    long long accepted_this_sweep = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const int id = static_cast<int>(i);
      const Vec3 move(step * random.symmetric(), step * random.symmetric(), step * random.symmetric());
      const Vec3 trial = grid.position(id) + move;
      const bool free = grid.for_each_neighbour(trial, id, [&](int j, const Vec3&, double r2) {
        const double closest = hard_core * contacts(id, j);
        return r2 >= closest * closest;  // false (stop: not free) for a pair closer than its hard core
      });
      if (!free) continue;
      grid.move(id, trial);
      displacement[i] += move;
      ++accepted_this_sweep;
    }
    accepted += accepted_this_sweep;
    attempted += static_cast<long long>(x.size());
    const double acceptance = static_cast<double>(accepted_this_sweep) / static_cast<double>(x.size());
    if (acceptance > 0.5) step = std::min(step * 1.1, 0.5);
    if (acceptance < 0.3) step *= 0.9;
    double sum = 0;
    for (const auto& u : displacement) sum += u.norm();
    result.mean_displacement = sum / static_cast<double>(x.size());
    ++result.sweeps;
  }
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = grid.position(static_cast<int>(i));
  result.acceptance = attempted > 0 ? static_cast<double>(accepted) / static_cast<double>(attempted) : 0;
  return result;
}

void wrap_all(Positions& x, double edge) {
  for (auto& p : x)
    for (int d = 0; d < 3; ++d) {
      p[d] -= std::floor(p[d] / edge) * edge;
      if (p[d] >= edge) p[d] -= edge;
    }
}

struct Separations {
  double min_centre_distance = 0;  // in d
  double min_surface_gap = 0;      // min of r - a_i - a_j, in d
};

// Over pairs within 1.5 of the largest contact distance (or just under half the box).
Separations separations(const Positions& x, const Contacts& contacts, double edge) {
  const double search = std::min(1.5 * contacts.largest(), 0.49 * edge);
  detail::CellGrid grid(cubic_box(edge), search);
  grid.assign(x);
  double min_r2 = search * search, min_gap = search;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int id = static_cast<int>(i);
    grid.for_each_neighbour(grid.position(id), id, [&](int j, const Vec3&, double r2) {
      min_r2 = std::min(min_r2, r2);
      min_gap = std::min(min_gap, std::sqrt(r2) - contacts(id, j));
      return true;
    });
  }
  return {std::sqrt(min_r2), min_gap};
}

}  // namespace

InitialConfiguration build_configuration(const ConfigurationRequest& request) {
  validate(request);
  const auto start = std::chrono::steady_clock::now();
  InitialConfiguration c;
  c.radius = request.radius;
  c.seed = request.seed;
  c.replicate = request.replicate;
  Random random(request.seed);
  ConfigurationLayout layout = plan(request, random);
  c.base_count = layout.base_count;
  const double base_edge = layout.base_edge;
  if (c.base_count < 1)
    throw std::invalid_argument("configuration: a base box of edge " + shortest(base_edge) +
                                " d holds no sphere at phi = " + shortest(request.phi));
  std::vector<double> radii = std::move(layout.reduced_radii);
  const Contacts base_contacts(radii);
  if (!(base_edge > 2 * soft_cutoff * base_contacts.largest()))
    throw std::invalid_argument("configuration: the base box edge " + shortest(base_edge) +
                                " d must exceed " + shortest(2 * soft_cutoff * base_contacts.largest()) +
                                " d (use more spheres or a larger box)");
  Positions x = random_placement(c.base_count, base_edge, random);
  sort_spatially(x, radii, base_edge);
  c.minimiser_iterations = remove_overlaps(x, Contacts(radii), base_edge, request.max_minimiser_iterations);
  const double edge = base_edge * request.replicate;
  if (request.replicate > 1) {
    x = replicate_box(x, base_edge, request.replicate);
    radii = replicate_radii(radii, request.replicate);
    const Randomisation randomisation = randomise(x, Contacts(radii), edge, request, random);
    c.mean_displacement_diameters = randomisation.mean_displacement;
    c.randomise_sweeps = randomisation.sweeps;
    c.acceptance = randomisation.acceptance;
  }
  wrap_all(x, edge);
  const double diameter = 2 * request.radius;
  const Contacts contacts(radii);
  const Separations closest = separations(x, contacts, edge);
  c.min_centre_distance = closest.min_centre_distance * diameter;
  c.min_surface_gap = closest.min_surface_gap * diameter;
  for (auto& p : x) p *= diameter;
  for (auto& r : radii) r *= diameter;
  c.positions = std::move(x);
  c.radii = std::move(radii);
  c.box_lengths = Vec3::Constant(edge * diameter);
  c.phi = c.radii.empty() ? static_cast<double>(c.positions.size()) * sphere_volume(c.radius) / c.box_lengths.prod()
                          : total_sphere_volume(c.radii) / c.box_lengths.prod();
  if (edge > 2 * neighbour_range_diameters * contacts.largest()) {
    const LeesEdwardsBox box(c.box_lengths, 0.0);
    const StructureSummary s = c.radii.empty() ? summarize_structure(c.positions, box, diameter)
                                               : summarize_structure(c.positions, box, c.radii);
    c.mean_q6 = s.mean_q6;
    c.crystalline_fraction = s.crystalline_fraction;
  } else {
    c.mean_q6 = c.crystalline_fraction = std::numeric_limits<double>::quiet_NaN();
  }
  c.setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return c;
}

ConfigurationLayout configuration_layout(const ConfigurationRequest& request) {
  validate_shape(request);
  Random random(request.seed);
  return plan(request, random);
}

double configuration_box_edge(const ConfigurationRequest& request) {
  return configuration_layout(request).base_edge * request.replicate * (2 * request.radius);
}

std::string configuration_cache_key(const ConfigurationRequest& request) {
  validate(request);
  std::ostringstream key;
  key << "config-v" << builder_version << "-a" << shortest(request.radius) << "-phi"
      << shortest(request.phi);
  if (request.count > 0)
    key << "-n" << request.count;
  else
    key << "-box" << shortest(request.box) << "-rep" << request.replicate;
  key << "-seed" << request.seed;
  if (request.replicate > 1)
    key << "-disp" << shortest(request.target_displacement_diameters) << "-sweeps"
        << request.max_sweeps;
  if (!request.sizes.monodisperse()) key << "-" << request.sizes.key();
  return key.str();
}

}  // namespace froth
