// Scene `shear`: a Lees-Edwards box of bubbles or spheres under simple shear at flow.shear_rate.
// Physics: the case's lubrication model, far field and direct forces, all as resolved; measures the
// particle stress every run.sample_every steps and reports the steady relative viscosity.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/dynamics/dynamics.hpp"
#include "engine/observables/viscosity.hpp"
#include "engine/scenes/initial_positions.hpp"
#include "engine/scenes/progress.hpp"
#include "engine/scenes/result_common.hpp"
#include "engine/scenes/scene.hpp"

namespace froth {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

ViscositySample sample_viscosity(const Dynamics& dynamics, const Case& c, double strain) {
  const double scale = c.flow.viscosity * c.flow.shear_rate;
  const StressParts& stress = dynamics.stress();
  ViscositySample sample;
  sample.strain = strain;
  sample.parts["solvent"] = 1.0;
  sample.parts["stresslet"] = stress.stresslet(0, 1) / scale;
  sample.parts["lubrication"] = stress.lubrication(0, 1) / scale;
  for (const char* name : {"lj", "elastic", "repulsion"}) {
    const auto it = stress.direct.find(name);
    sample.parts[name] = it == stress.direct.end() ? 0.0 : it->second(0, 1) / scale;
  }
  sample.eta_r = 1.0 + stress.total()(0, 1) / scale;
  return sample;
}

std::int64_t step_count_for(const Case& c) {
  return static_cast<std::int64_t>(std::llround(c.run.strain / (c.flow.shear_rate * c.run.dt)));
}

}  // namespace

Json run_shear_scene(const Case& c, const RunContext& context) {
  Json result = base_result(c);
  const auto setup_start = Clock::now();
  StartingPositions start = starting_positions(c, context.config_cache_dir);
  const double setup_seconds = seconds_since(setup_start);

  const LeesEdwardsBox box(start.box_lengths, c.flow.shear_rate);
  Dynamics dynamics(c, box, std::move(start.positions));
  result["configuration"] = start.summary;
  result["active_terms"] = dynamics.active_terms();
  if (c.run.integrator == "inertial") {
    const double mass = c.run.density * sphere_volume(c.particles.radius);
    result["stokes_number"] = mass * c.flow.shear_rate / (6 * pi * c.flow.viscosity * c.particles.radius);
  }

  const std::int64_t steps = step_count_for(c);
  std::vector<ViscositySample> samples;
  SolverStatistics solver;
  OverlapStatistics overlaps;
  const auto run_start = Clock::now();
  const double cpu_start = process_cpu_seconds();
  try {
    while (dynamics.step_count() < steps) {
      const double strain = dynamics.box().strain();
      const bool sampling = dynamics.step_count() % c.run.sample_every == 0;
      solver.add(dynamics.step());
      if (sampling) {
        samples.push_back(sample_viscosity(dynamics, c, strain));
        overlaps.add(dynamics.pair_statistics(), c.particles.radius);
        if (!std::isfinite(samples.back().eta_r))
          throw SimulationFailure("non-finite stress at strain " + std::to_string(strain));
        if (context.progress) {
          char detail[96];
          std::snprintf(detail, sizeof detail, "strain %.3g  eta_r %.4g", strain, samples.back().eta_r);
          context.progress->update(static_cast<double>(dynamics.step_count()) / steps, detail);
        }
      }
    }
  } catch (const SimulationFailure& failure) {
    result["status"] = "failed";
    result["reason"] = failure.what();
  }
  const double end_strain = dynamics.box().strain();
  const ViscosityEstimate estimate =
      steady_state_viscosity(samples, c.run.steady_from, c.run.block_strain, c.run.strain);
  result["eta_r"] = finite_or_null(estimate.eta_r);
  result["eta_r_stderr"] = estimate.eta_r_stderr ? finite_or_null(*estimate.eta_r_stderr) : Json(nullptr);
  Json parts = Json::object();
  for (const auto& [name, value] : estimate.parts) parts[name] = finite_or_null(value);
  result["eta_r_parts"] = parts;
  result["blocks"] = estimate.blocks;
  result["samples"] = estimate.samples;
  for (const auto& warning : estimate.warnings) result["warnings"].push_back(warning);
  result["steps"] = dynamics.step_count();
  result["strain"] = end_strain;
  result["min_gap"] = finite_or_null(overlaps.min_gap());
  result["overlaps"] = overlaps.to_json(c.particles.radius);
  result["solver"] = solver.to_json();
  result["neighbour_rebuilds"] = dynamics.neighbour_rebuilds();
  result["wall_seconds"] = seconds_since(run_start);
  result["cpu_seconds"] = process_cpu_seconds() - cpu_start;
  result["setup_seconds"] = setup_seconds;
  result["threads"] = context.threads;
  Json series = Json::array();
  for (const auto& sample : samples) series.push_back({sample.strain, finite_or_null(sample.eta_r)});
  result["series"] = series;
  if (result["status"] == "ok" && !std::isfinite(estimate.eta_r)) {
    result["status"] = "failed";
    result["reason"] = "no steady samples: eta_r undefined (run.steady_from >= run.strain?)";
  }
  return result;
}

}  // namespace froth
