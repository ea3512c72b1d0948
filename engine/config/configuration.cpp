#include "engine/config/configuration.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/config/cell_grid.hpp"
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

// Uniform deviates whose values are fixed by the standard: mt19937_64's output is specified, and the
// 53 top bits make a double in [0, 1) exactly (std::uniform_real_distribution is not portable).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double u01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double symmetric() { return 2 * u01() - 1; }

 private:
  std::mt19937_64 engine_;
};

void validate(const ConfigurationRequest& r) {
  const auto fail = [](const std::string& message) {
    throw std::invalid_argument("configuration: " + message);
  };
  if (!(r.radius > 0) || !std::isfinite(r.radius))
    fail("radius must be positive and finite, got " + shortest(r.radius));
  if (!(r.phi > 0) || !std::isfinite(r.phi)) fail("phi must be positive, got " + shortest(r.phi));
  if (r.phi > max_random_phi)
    fail("phi = " + shortest(r.phi) + " is above " + shortest(max_random_phi) +
         ", the limit for random configurations (random close packing is about 0.64)");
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

LeesEdwardsBox cubic_box(double edge) { return LeesEdwardsBox(Vec3::Constant(edge), 0.0); }

Positions random_placement(int count, double edge, Random& random) {
  Positions positions(count);
  for (auto& x : positions)
    for (int d = 0; d < 3; ++d) x[d] = edge * random.u01();
  return positions;
}

// Orders particles by cell (x fastest), so that neighbours sit close in memory: the force loops are
// bound by memory access, and random placement leaves a random order (5x slower at N = 30k).
void sort_spatially(Positions& x, double edge) {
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
}

// Soft-potential forces; returns the smallest centre distance below the cutoff (the cutoff if none).
double soft_forces(detail::CellGrid& grid, const Positions& x, Positions& force) {
  grid.assign(x);
  double min_r2 = soft_cutoff * soft_cutoff;
  constexpr double amplitude = 1.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    Vec3 f = Vec3::Zero();
    grid.for_each_neighbour(grid.position(static_cast<int>(i)), static_cast<int>(i),
                            [&](int, const Vec3& dr, double r2) {
                              min_r2 = std::min(min_r2, r2);
                              const double r = std::sqrt(r2);
                              if (r > 0)  // -dE/dr along -dr: pushes i away from j
                                f -= amplitude * pi / soft_cutoff * std::sin(pi * r / soft_cutoff) / r * dr;
                              return true;
                            });
    force[i] = f;
  }
  return std::sqrt(min_r2);
}

double dot(const Positions& a, const Positions& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i].dot(b[i]);
  return sum;
}

// FIRE (Bitzek et al. 2006, with the velocity mixing after the Euler kick as in FIRE 2.0) until the
// closest pair is at least d apart. Returns the iterations used.
int remove_overlaps(Positions& x, double edge, int max_iterations) {
  detail::CellGrid grid(cubic_box(edge), soft_cutoff);
  constexpr double dt_start = 0.05, dt_max = 0.25, dt_min = 1e-3, max_step = 0.1;
  constexpr double alpha_start = 0.1, f_alpha = 0.99, f_inc = 1.1, f_dec = 0.5;
  constexpr int n_min = 5;
  Positions v(x.size(), Vec3::Zero()), f(x.size());
  double dt = dt_start, alpha = alpha_start, min_distance = soft_forces(grid, x, f);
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
    min_distance = soft_forces(grid, x, f);
  }
  if (min_distance >= hard_core) return max_iterations;
  throw std::runtime_error("configuration: the soft-potential minimiser did not remove the overlaps "
                           "within " + std::to_string(max_iterations) +
                           " iterations (closest pair at " + shortest(min_distance) +
                           " d); phi is too close to jamming or the iteration cap too low");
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

struct Randomisation {
  double mean_displacement = 0;  // in d
  int sweeps = 0;
  double acceptance = 0;
};

// Hard-sphere Monte Carlo moves that never create an overlap, sweeping particles in order, with the
// step size tuned between sweeps towards 30-50 % acceptance.
Randomisation randomise(Positions& x, double edge, const ConfigurationRequest& request,
                        Random& random) {
  Randomisation result;
  detail::CellGrid grid(cubic_box(edge), hard_core);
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
      const bool free = grid.for_each_neighbour(trial, id, [](int, const Vec3&, double) { return false; });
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

double min_centre_distance(const Positions& x, double edge) {
  const double search = std::min(1.5, 0.49 * edge);
  detail::CellGrid grid(cubic_box(edge), search);
  grid.assign(x);
  double min_r2 = search * search;
  for (std::size_t i = 0; i < x.size(); ++i)
    grid.for_each_neighbour(grid.position(static_cast<int>(i)), static_cast<int>(i),
                            [&](int, const Vec3&, double r2) {
                              min_r2 = std::min(min_r2, r2);
                              return true;
                            });
  return std::sqrt(min_r2);
}

}  // namespace

InitialConfiguration build_configuration(const ConfigurationRequest& request) {
  validate(request);
  const auto start = std::chrono::steady_clock::now();
  InitialConfiguration c;
  c.radius = request.radius;
  c.seed = request.seed;
  c.replicate = request.replicate;
  double base_edge = 0;
  if (request.count > 0) {
    c.base_count = request.count;
    base_edge = std::cbrt(request.count * reduced_sphere_volume / request.phi);
  } else {
    base_edge = request.box;
    const double exact = request.phi * std::pow(base_edge, 3) / reduced_sphere_volume;
    if (exact > std::numeric_limits<int>::max() / 2.0) throw std::invalid_argument("configuration: box too large");
    c.base_count = static_cast<int>(std::lround(exact));
    if (c.base_count < 1)
      throw std::invalid_argument("configuration: a base box of edge " + shortest(base_edge) +
                                  " d holds no sphere at phi = " + shortest(request.phi));
  }
  if (!(base_edge > 2 * soft_cutoff))
    throw std::invalid_argument("configuration: the base box edge " + shortest(base_edge) +
                                " d must exceed " + shortest(2 * soft_cutoff) +
                                " d (use more spheres or a larger box)");
  Random random(request.seed);
  Positions x = random_placement(c.base_count, base_edge, random);
  sort_spatially(x, base_edge);
  c.minimiser_iterations = remove_overlaps(x, base_edge, request.max_minimiser_iterations);
  const double edge = base_edge * request.replicate;
  if (request.replicate > 1) {
    x = replicate_box(x, base_edge, request.replicate);
    const Randomisation randomisation = randomise(x, edge, request, random);
    c.mean_displacement_diameters = randomisation.mean_displacement;
    c.randomise_sweeps = randomisation.sweeps;
    c.acceptance = randomisation.acceptance;
  }
  wrap_all(x, edge);
  const double diameter = 2 * request.radius;
  c.min_centre_distance = min_centre_distance(x, edge) * diameter;
  for (auto& p : x) p *= diameter;
  c.positions = std::move(x);
  c.box_lengths = Vec3::Constant(edge * diameter);
  c.phi = static_cast<double>(c.positions.size()) * sphere_volume(c.radius) / c.box_lengths.prod();
  if (edge > 2 * neighbour_range_diameters) {
    const StructureSummary s =
        summarize_structure(c.positions, LeesEdwardsBox(c.box_lengths, 0.0), diameter);
    c.mean_q6 = s.mean_q6;
    c.crystalline_fraction = s.crystalline_fraction;
  } else {
    c.mean_q6 = c.crystalline_fraction = std::numeric_limits<double>::quiet_NaN();
  }
  c.setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return c;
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
  return key.str();
}

}  // namespace froth
