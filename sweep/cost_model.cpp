#include "sweep/cost_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

#include "engine/scenes/memory_estimate.hpp"

namespace froth::sweep {

namespace {

// CG iterations per solve at tolerance 1e-4: a + b phi, per kind and lubrication model ("*": any other).
struct IterationLine {
  std::string_view kind, lubrication;
  double a, b;
};
// One euler step, microseconds per particle: (e0 + e1 phi + iterations (i0 + i1 phi)) (N / 1000)^size_exponent
// (the caches: a sphere's 6x6 blocks leave them at smaller N than a bubble's 3x3).
struct StepCost {
  std::string_view kind;
  double e0, e1, i0, i1, size_exponent;
};
// Iterations x (1 + kappa) per decade of tolerance below 1e-4, + growth per decade of N above 1000
// (a larger system's worst cluster is worse); SSOR takes ssor_iterations of block Jacobi's iterations,
// each costing ssor_iteration_cost of one of block Jacobi's.
struct SolverCost {
  std::string_view kind;
  double kappa, growth, ssor_iterations, ssor_iteration_cost;
};
// midpoint: x euler at the same iterations (two evaluations and solves, the second warm-started);
// inertial: no solve, us per particle-step inertial0 + inertial1 phi.
struct IntegratorCost {
  std::string_view kind;
  double midpoint, inertial0, inertial1;
};

// ---- The coefficients: printed by bench/cost_model/calibrate.py (its docstring derives the model) ----
// Fitted 2026-12-23 (eighth session) by `calibrate.py /work/runs/calib/calib.db /work/runs/cost-check.db
// --keep-lines` to the one-thread runs of campaigns/cost-calibration.json (120 cases: N 1000, 8000 and
// 27 000, the three integrators, tolerances 1e-4 and 1e-6, block Jacobi and SSOR; engine 5fa095c) and
// of figure10-quick, fidelity-quick and errata-ladder on f0f0248 (168 cases). In sample, 95 % of the
// 288 cases within x1.25 (0.73-1.40); each database under the fit to the other: sums x0.93 and x0.88.
// The iteration lines' levels are the 2026-12-16 fit to the 484 steady euler cases of the Figure 10
// study's databases (calibrate.py KEPT_LINES: the calibration's short runs have fewer iterations than a
// steady run); kappa, the growth with N and SSOR's factors come from the calibration's twins.
constexpr IterationLine iteration_lines[] = {
    {"bubble", "*", 3.112, 10.19},
    {"bubble", "exact", 2.773, 9.004},
    {"bubble", "published", 3.434, 14.72},
    {"sphere", "*", 4.227, 16.49},
    {"sphere", "full", 4.589, 14.5},
    {"sphere", "published", 3.882, 18.44},
};
constexpr StepCost step_costs[] = {
    {"bubble", 0.05984, 1.318, 0.01288, 0.03336, 0},
    {"sphere", 0.1334, 1.135, 0.02069, 0.07174, 0.09},
};
constexpr SolverCost solver_costs[] = {
    {"bubble", 0.4325, 0.6587, 0.5078, 0.9918},
    {"sphere", 0.7721, 1.669, 0.4734, 1.713},
};
constexpr IntegratorCost integrator_costs[] = {
    {"bubble", 1.875, 0.01706, 1.011},
    {"sphere", 1.912, 0.03046, 0.4811},
};
constexpr double step_seconds = 2.2e-05;     // per-step overhead (calibrate.py --measure-frames)
constexpr double frame_seconds = 9e-05, frame_seconds_per_particle = 1.2e-06;  // a trajectory/checkpoint frame
constexpr double build_us_per_particle = 15.79, build_us_per_particle_phi = 141.8;  // configuration built
constexpr double cached_us_per_particle = 4.876;                                    // read from the cache
// Mixed sizes: a step costs 1 + o0 + o1 phi + (s0 + s1 phi) (rho^3 - 1) times one size's, rho the
// expected largest radius over the reference radius (the largest pair sizes the culling). Fitted
// 2026-12-23 to bench/cost_model/polydisperse.py (N 1000, lognormal sd/mean 0.05-0.3, phi 0.3 and 0.5)
// on the engine with per-pair neighbour ranges (a8855ae): within 3 % of each measured ratio. (Before
// them, at 04f6019, bubbles cost 1.5-3.5x one size; now 1.3-1.8x.)
struct SpreadCost {
  std::string_view kind;
  double o0, o1, s0, s1;
};
constexpr SpreadCost spread_costs[] = {
    {"bubble", 0.3361, -0.1116, 0.03242, -0.02009},
    {"sphere", 0.07935, -0.09024, -0.002542, 0.01361},
};
// ---- end of the fitted table ----

// Scenes that decide their own length: typical step counts (their defaults measured 2026-12-16:
// squeeze 5010 steps to contact; push 5000 steps to pass the gate) and frames (push keeps 200-400).
constexpr std::int64_t typical_scene_steps = 5000;
constexpr std::int64_t push_default_frames = 400;


std::string_view kind_name(const Case& c) { return c.is_bubble() ? "bubble" : "sphere"; }

const IterationLine& iteration_line(const Case& c) {
  const std::string_view lubrication = c.is_bubble() ? c.model.bubble_squeeze : c.model.lubrication;
  const IterationLine* fallback = nullptr;
  for (const IterationLine& line : iteration_lines) {
    if (line.kind != kind_name(c)) continue;
    if (line.lubrication == lubrication) return line;
    if (line.lubrication == "*") fallback = &line;
  }
  return *fallback;
}

// The row of a per-kind table (each table has a row per kind).
template <typename Row, std::size_t Size>
const Row& row_of_kind(const Row (&table)[Size], const Case& c) {
  for (const Row& row : table)
    if (row.kind == kind_name(c)) return row;
  return table[0];
}

bool uses_ssor(const Case& c) { return c.solver.preconditioner == "ssor"; }

double iterations_at(const Case& c, double tolerance) {
  const IterationLine& line = iteration_line(c);
  const SolverCost& solver = row_of_kind(solver_costs, c);
  const double decades = std::log10(1e-4 / tolerance);
  const double size_decades = std::log10(std::max<double>(1, static_cast<double>(c.particle_count())) / 1000.0);
  double iterations =
      (line.a + line.b * estimated_volume_fraction(c)) * (1 + solver.kappa * decades) + solver.growth * size_decades;
  if (uses_ssor(c)) iterations *= solver.ssor_iterations;
  return std::clamp(iterations, 1.0, static_cast<double>(std::max(1, c.solver.max_iterations)));
}

// The standard normal quantile, by bisection on erfc (a dry run asks for a handful).
double normal_quantile(double p) {
  double low = -10, high = 10;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (low + high);
    (0.5 * std::erfc(-mid / std::numbers::sqrt2) < p ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

// The expected largest radius over the reference radius: 1 for one size; a lognormal's median
// largest of N draws (quantile 1 - ln 2 / N); a bidisperse mix's larger radius; explicit radii's.
double largest_radius_ratio(const Case& c) {
  const SizeDistribution& sizes = c.particles.size_distribution;
  const double reference = c.particles.radius;
  if (!c.particles.radii.empty())
    return *std::max_element(c.particles.radii.begin(), c.particles.radii.end()) / reference;
  if (sizes.kind == SizeDistributionKind::bidisperse) return sizes.radii[1] / reference;
  if (sizes.kind != SizeDistributionKind::lognormal || sizes.sd <= 0) return 1;
  const double variance = std::log1p(std::pow(sizes.sd / sizes.mean, 2));
  const double count = std::max<double>(2, static_cast<double>(c.particle_count()));
  const double z = normal_quantile(1 - std::numbers::ln2 / count);
  return sizes.mean * std::exp(-0.5 * variance + std::sqrt(variance) * z) / reference;
}

// The cost of mixed sizes relative to one size: exactly 1 when every particle has the same radius.
double spread_factor(const Case& c) {
  const double rho = largest_radius_ratio(c);
  if (rho <= 1) return 1;
  const SpreadCost* cost = &spread_costs[0];
  for (const SpreadCost& line : spread_costs)
    if (line.kind == kind_name(c)) cost = &line;
  const double phi = estimated_volume_fraction(c);
  return 1 + cost->o0 + cost->o1 * phi + (cost->s0 + cost->s1 * phi) * (rho * rho * rho - 1);
}

// The per-particle cost's growth with N (caches) and with a spread of sizes.
double size_factor(const Case& c) {
  const double count = std::max<double>(1, static_cast<double>(c.particle_count()));
  return std::pow(count / 1000.0, row_of_kind(step_costs, c).size_exponent) * spread_factor(c);
}

// One euler step with `iterations` per solve, microseconds per particle.
double euler_step_microseconds(const Case& c, double iterations) {
  const StepCost& cost = row_of_kind(step_costs, c);
  const double phi = estimated_volume_fraction(c);
  const double iteration_cost = uses_ssor(c) ? row_of_kind(solver_costs, c).ssor_iteration_cost : 1.0;
  return (cost.e0 + cost.e1 * phi + iterations * iteration_cost * (cost.i0 + cost.i1 * phi)) * size_factor(c);
}

// One inertial step, microseconds per particle: no solve, the pair forces straight from the velocities.
double inertial_step_microseconds(const Case& c) {
  const IntegratorCost& cost = row_of_kind(integrator_costs, c);
  return (cost.inertial0 + cost.inertial1 * estimated_volume_fraction(c)) * size_factor(c);
}

struct Length {
  std::int64_t steps = 0;
  bool known = true;
};

Length run_length(const Case& c) {
  if (c.scene == "shear")  // as the shear scene counts them (engine/scenes/shear.cpp)
    return {std::llround(c.run.strain / (c.flow.shear_rate * c.run.dt)), true};
  const auto duration = c.scene_params.find("duration");
  if (c.scene == "push" && duration != c.scene_params.end() && duration->is_number())
    return {static_cast<std::int64_t>(std::ceil(duration->get<double>() / c.run.dt - 1e-9)), true};
  return {typical_scene_steps, false};
}

std::int64_t frames(const Case& c, std::int64_t steps) {
  std::int64_t count = 0;
  for (const int every : {c.output.trajectory_every, c.output.checkpoint_every})
    if (every > 0) count += steps / every;
  if (c.scene == "push" && c.output.trajectory_every <= 0) count += std::min(steps, push_default_frames);
  return count;
}

double setup_seconds(const Case& c, bool configuration_cached) {
  if (c.scene != "shear" || !c.particles.positions.empty()) return 0;  // bodies placed by the scene or given
  const double per_particle = configuration_cached || c.particles.from
                                  ? cached_us_per_particle
                                  : build_us_per_particle + build_us_per_particle_phi * estimated_volume_fraction(c);
  return static_cast<double>(c.particle_count()) * per_particle * 1e-6;
}

}  // namespace

double estimated_iterations(const Case& c) { return iterations_at(c, c.solver.tolerance); }

CaseCost estimate_case_cost(const Case& c, bool configuration_cached, int threads) {
  CaseCost cost;
  const Length length = run_length(c);
  cost.steps = std::max<std::int64_t>(0, length.steps);
  cost.length_known = length.known;
  const std::int64_t count = c.particle_count();
  double per_particle = 0;
  if (c.run.integrator == "inertial") {
    per_particle = inertial_step_microseconds(c);
  } else {
    cost.iterations_per_solve = estimated_iterations(c);
    per_particle = euler_step_microseconds(c, cost.iterations_per_solve);
    if (c.run.integrator == "midpoint") per_particle *= row_of_kind(integrator_costs, c).midpoint;
  }
  const double steps = static_cast<double>(cost.steps);
  cost.cpu_seconds = steps * (step_seconds + static_cast<double>(count) * per_particle * 1e-6) +
                     static_cast<double>(frames(c, cost.steps)) *
                         (frame_seconds + frame_seconds_per_particle * static_cast<double>(count));
  cost.setup_seconds = setup_seconds(c, configuration_cached);
  cost.memory_bytes = estimated_memory_bytes(c, threads);
  return cost;
}

}  // namespace froth::sweep
