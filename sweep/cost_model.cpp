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
// One euler step, microseconds per particle: e0 + e1 phi + iterations (i0 + i1 phi).
struct StepCost {
  std::string_view kind;
  double e0, e1, i0, i1;
};

// ---- The coefficients: printed by bench/cost_model/calibrate.py (its docstring derives the model) ----
// Fitted 2026-12-16 20:18 UTC to the cpu_seconds (process CPU of the stepping loop, one thread) and
// solver.iterations_mean of the 484 done euler cases of /work/runs/{figure10, reference, ladder,
// ladder-spheres, elastic, overlapping}.db (bubbles and spheres, N 1000 and 4000, phi 0.1-0.5,
// tolerance 1e-4; read-only copies). In-sample error per campaign: median estimate/measured
// 0.84-1.01, 95 % of the cases within x1.25 (docs/campaigns.md "Cost before it runs").
// The other constants come from where the databases hold nothing (calibrate.py SOURCES):
constexpr IterationLine iteration_lines[] = {
    {"bubble", "*", 3.112, 10.19},
    {"bubble", "exact", 2.773, 9.004},
    {"bubble", "published", 3.434, 14.72},
    {"sphere", "*", 4.227, 16.49},
    {"sphere", "full", 4.589, 14.5},
    {"sphere", "published", 3.882, 18.44},
};
// The step costs and the size exponent were refitted 2026-12-23 (seventh session) after the branch-free
// pair pass (f0f0248: bubbles 20 % cheaper per step) to the 84 one-thread euler cases of figure10-quick
// and errata-ladder run on that engine (/work/runs/cost-check.db; with their measured iterations
// est/measured 0.90-1.07); the iteration lines above are the 484-case fit (the iterations did not
// change: results are bit for bit those of before).
constexpr StepCost step_costs[] = {
    {"bubble", 0.07577, 1.296, 0.01583, 0.03365},
    {"sphere", 0.2455, 0.6484, 0.009989, 0.1209},
};
constexpr double size_exponent = 0.05;       // x (N / 1000)^this: caches (speed.py N 1000 -> 8000: 0.01-0.06)
constexpr double tolerance_kappa = 0.5556;   // iterations x (1 + this per decade below 1e-4): 9 -> 19 at 1e-6
constexpr double midpoint_factor = 2;        // two evaluations and solves per step (bench: 1.65-2.26 x euler)
constexpr double inertial_factor = 0.26;     // x euler at 1e-4 (bench/README.md, same-run ratio)
constexpr double step_seconds = 2.2e-05;     // per-step overhead (calibrate.py --measure-frames)
constexpr double frame_seconds = 9e-05, frame_seconds_per_particle = 1.2e-06;  // a trajectory/checkpoint frame
constexpr double build_us_per_particle = 18.16, build_us_per_particle_phi = 107;  // configuration built
constexpr double cached_us_per_particle = 7.733;                                   // read from the cache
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

std::int64_t particle_count(const Case& c) {
  return c.particles.count.value_or(static_cast<int>(c.particles.positions.size()));
}

// The case's phi, or the one its inline positions and box give: the memory estimate's.
double volume_fraction(const Case& c) { return estimated_volume_fraction(c); }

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

const StepCost& step_cost(const Case& c) {
  for (const StepCost& cost : step_costs)
    if (cost.kind == kind_name(c)) return cost;
  return step_costs[0];
}

double iterations_at(const Case& c, double tolerance) {
  const IterationLine& line = iteration_line(c);
  const double decades = std::log10(1e-4 / tolerance);
  const double iterations = (line.a + line.b * volume_fraction(c)) * (1 + tolerance_kappa * decades);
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
  const double count = std::max<double>(2, static_cast<double>(particle_count(c)));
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
  const double phi = volume_fraction(c);
  return 1 + cost->o0 + cost->o1 * phi + (cost->s0 + cost->s1 * phi) * (rho * rho * rho - 1);
}

// One euler step with `iterations` per solve, microseconds per particle.
double euler_step_microseconds(const Case& c, double iterations) {
  const StepCost& cost = step_cost(c);
  const double phi = volume_fraction(c);
  const double size = std::pow(std::max<double>(1, static_cast<double>(particle_count(c))) / 1000.0, size_exponent);
  return (cost.e0 + cost.e1 * phi + iterations * (cost.i0 + cost.i1 * phi)) * size * spread_factor(c);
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
                                  : build_us_per_particle + build_us_per_particle_phi * volume_fraction(c);
  return static_cast<double>(particle_count(c)) * per_particle * 1e-6;
}

}  // namespace

double estimated_iterations(const Case& c) { return iterations_at(c, c.solver.tolerance); }

CaseCost estimate_case_cost(const Case& c, bool configuration_cached, int threads) {
  CaseCost cost;
  const Length length = run_length(c);
  cost.steps = std::max<std::int64_t>(0, length.steps);
  cost.length_known = length.known;
  const std::int64_t count = particle_count(c);
  double per_particle = 0;
  if (c.run.integrator == "inertial") {
    per_particle = inertial_factor * euler_step_microseconds(c, iterations_at(c, 1e-4));
  } else {
    cost.iterations_per_solve = estimated_iterations(c);
    per_particle = euler_step_microseconds(c, cost.iterations_per_solve);
    if (c.run.integrator == "midpoint") per_particle *= midpoint_factor;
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
