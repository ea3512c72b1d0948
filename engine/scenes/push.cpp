// Scene `push` (the paper's Figs 6-8, physics.md 13): four bubbles in a periodic 8 x 4 x 4 d box, no
// shear. Body 0 is pushed along +x by scene_params.force into body 1; bodies 2 and 3 form a gate at
// surface gap 0.1 d that the pair has to squeeze through. The LJ, elastic and squeeze laws decide
// whether the pair slips through like hard spheres, overlaps, or pulls the gate shut behind it.
// Runs until both pushed bubbles are more than a beyond the gate's mean x, or scene_params.duration.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/case/presets.hpp"
#include "engine/dynamics/dynamics.hpp"
#include "engine/interactions/elastic.hpp"
#include "engine/io/h5md.hpp"
#include "engine/scenes/progress.hpp"
#include "engine/scenes/result_common.hpp"
#include "engine/scenes/run_files.hpp"
#include "engine/scenes/scene.hpp"
#include "engine/version.hpp"

namespace froth {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::int64_t max_push_steps = 10'000'000;
constexpr std::size_t default_frame_count = 200;
constexpr std::array<std::array<int, 2>, 6> body_pairs = {{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};
constexpr std::size_t gate_pair = 5;  // bodies 2 and 3

// One output frame: the state after `step` and the extremes over the steps since the last frame.
struct PushFrame {
  std::int64_t step = 0;
  double time = 0;
  Positions positions, velocities;
  std::vector<Eigen::Vector3i> images;
  std::array<double, 6> pair_min_distance{};
  double max_deflection = 0;
  bool passed_through = false;
  double gate_closest_approach = INFINITY;  // since the start

  void absorb_earlier(const PushFrame& earlier) {
    for (std::size_t k = 0; k < pair_min_distance.size(); ++k)
      pair_min_distance[k] = std::min(pair_min_distance[k], earlier.pair_min_distance[k]);
    max_deflection = std::max(max_deflection, earlier.max_deflection);
  }
};

// The elastic law's deflection cap, or none when the law is off.
double elastic_delta_max(const Case& c) {
  const Json* elastic = c.model.direct_force(ElasticDeflection::name);
  return elastic ? elastic->at("delta_max").get<double>() : INFINITY;
}

// Distances and the deflection of one state.
struct PushGeometry {
  std::array<double, 6> distance{};
  double max_deflection = 0;
  bool passed_through = false;
};

class PushMeasure {
 public:
  explicit PushMeasure(const Case& c)
      : a_(c.particles.radius), h_min_(c.model.h_min),
        delta_max_(elastic_delta_max(c)) {}

  PushGeometry measure(const Dynamics& dynamics) const {
    const Positions& x = dynamics.positions();
    const LeesEdwardsBox& box = dynamics.box();
    PushGeometry g;
    for (std::size_t k = 0; k < body_pairs.size(); ++k) {
      const auto [i, j] = body_pairs[k];
      g.distance[k] = box.minimum_image(x[j] - x[i]).norm();
      // The elastic law's surface deflection (physics.md 6), whether or not the law is on.
      g.max_deflection = std::max(g.max_deflection, std::clamp((2 * a_ + h_min_ - g.distance[k]) / 2, 0.0, delta_max_));
    }
    // Unwrapped x relative to the gate: the pair must leave the gate behind by a, wherever it is.
    const auto unwrapped_x = [&](int i) { return x[i].x() + dynamics.images()[i].x() * box.lengths().x(); };
    const double gate_x = 0.5 * (unwrapped_x(2) + unwrapped_x(3));
    g.passed_through = unwrapped_x(0) - gate_x > a_ && unwrapped_x(1) - gate_x > a_;
    return g;
  }

 private:
  double a_, h_min_, delta_max_;
};

// The frames of the run: every `every` steps if given, else thinned by halves to about
// default_frame_count frames spread over a run of unknown length.
class FrameLog {
 public:
  explicit FrameLog(int every) : stride_(every > 0 ? every : 1), thin_(every <= 0) {}

  void observe(const Dynamics& dynamics, const PushGeometry& g) {
    for (std::size_t k = 0; k < g.distance.size(); ++k)
      pending_.pair_min_distance[k] = std::min(pending_.pair_min_distance[k], g.distance[k]);
    pending_.max_deflection = std::max(pending_.max_deflection, g.max_deflection);
    gate_closest_ = std::min(gate_closest_, g.distance[gate_pair]);
    if (dynamics.step_count() % stride_ == 0) record(dynamics, g);
  }

  // The final state, if it is not already the last frame.
  void finish(const Dynamics& dynamics, const PushGeometry& g) {
    if (frames_.empty() || frames_.back().step != dynamics.step_count()) record(dynamics, g);
  }

  const std::vector<PushFrame>& frames() const { return frames_; }

 private:
  void record(const Dynamics& dynamics, const PushGeometry& g) {
    PushFrame frame = pending_;
    frame.step = dynamics.step_count();
    frame.time = dynamics.time();
    frame.positions = dynamics.positions();
    frame.velocities = dynamics.velocities();
    frame.images = dynamics.images();
    frame.passed_through = g.passed_through;
    frame.gate_closest_approach = gate_closest_;
    frames_.push_back(std::move(frame));
    pending_ = PushFrame{};
    pending_.pair_min_distance.fill(INFINITY);
    if (thin_ && frames_.size() >= 2 * default_frame_count) halve();
  }

  // Keeps frames 0, 2, 4, ...; each kept frame takes over the extremes of the dropped one before it.
  void halve() {
    std::vector<PushFrame> kept;
    for (std::size_t i = 0; i < frames_.size(); i += 2) {
      PushFrame frame = std::move(frames_[i]);
      if (i > 0) frame.absorb_earlier(frames_[i - 1]);
      kept.push_back(std::move(frame));
    }
    // A dropped last frame hands its extremes on to the next one.
    if (frames_.size() % 2 == 0) pending_.absorb_earlier(frames_.back());
    frames_.swap(kept);
    stride_ *= 2;
  }

  std::int64_t stride_;
  bool thin_;
  std::vector<PushFrame> frames_;
  PushFrame pending_ = [] {
    PushFrame f;
    f.pair_min_distance.fill(INFINITY);
    return f;
  }();
  double gate_closest_ = INFINITY;
};

Positions push_start_positions(const Case& c) {
  const double d = 2 * c.particles.radius;
  const Vec3 centre = 0.5 * Vec3(c.particles.box_lengths[0], c.particles.box_lengths[1], c.particles.box_lengths[2]);
  Positions x;
  for (const auto& p : push_positions_in_diameters) x.push_back(centre + d * Vec3(p[0], p[1], p[2]));
  return x;
}

void write_trajectory(const std::string& path, const Case& c, const std::vector<PushFrame>& frames) {
  const std::size_t n = push_positions_in_diameters.size();
  H5mdWriter writer(path, n, std::vector<double>(n, c.particles.radius), std::vector<int>(n, 0), engine_version(),
                    /*append=*/false);
  const Vec3 lengths(c.particles.box_lengths[0], c.particles.box_lengths[1], c.particles.box_lengths[2]);
  for (const PushFrame& f : frames) {
    TrajectoryFrame frame;
    frame.step = f.step;
    frame.time = f.time;
    frame.box_lengths = lengths;
    frame.positions = &f.positions;
    frame.velocities = &f.velocities;
    frame.images = &f.images;
    writer.write_frame(frame);
  }
  writer.flush();
}

Json frame_json(const PushFrame& f, double d) {
  Json distances = Json::object();
  for (std::size_t k = 0; k < body_pairs.size(); ++k)
    distances[std::to_string(body_pairs[k][0]) + "-" + std::to_string(body_pairs[k][1])] =
        finite_or_null(f.pair_min_distance[k]);
  return {{"step", f.step},
          {"time", f.time},
          {"pair_min_distance", distances},
          {"max_deflection", f.max_deflection},
          {"passed_through", f.passed_through},
          {"gate_closest_approach", finite_or_null(f.gate_closest_approach)},
          {"gate_closest_approach_d", finite_or_null(f.gate_closest_approach / d)}};
}

// Minimum centre distance below which the pair is judged to overlap unphysically (paper Fig. 6).
constexpr double too_much_overlap_d = 0.9;

Json outcome_json(const std::vector<PushFrame>& frames, double d) {
  double min_distance = INFINITY, gate_min = INFINITY;
  for (const PushFrame& f : frames) {
    for (const double r : f.pair_min_distance) min_distance = std::min(min_distance, r);
    gate_min = std::min(gate_min, f.pair_min_distance[gate_pair]);
  }
  const bool passed = !frames.empty() && frames.back().passed_through;
  const bool gate_touched = gate_min <= d;
  const std::string classification = min_distance < too_much_overlap_d * d ? "overlap too much"
                                     : gate_touched                        ? "attracts the gate shut"
                                                                           : "hard-sphere like";
  return {{"passed_through", passed},
          {"max_overlap_depth", finite_or_null(std::max(0.0, d - min_distance) / d)},
          {"outer_pair_touched", gate_touched},
          {"min_distance_ever", finite_or_null(min_distance / d)},
          {"gate_min_distance", finite_or_null(gate_min / d)},
          {"classification", classification}};
}

}  // namespace

Json run_push_scene(const Case& c, const RunContext& context) {
  Json result = base_result(c);
  const double d = 2 * c.particles.radius;
  const double force = c.scene_params.at("force").get<double>();
  const Json& duration_value = c.scene_params.at("duration");
  const bool has_duration = !duration_value.is_null();
  const double duration = has_duration ? duration_value.get<double>() : INFINITY;
  const Vec3 lengths(c.particles.box_lengths[0], c.particles.box_lengths[1], c.particles.box_lengths[2]);
  Dynamics dynamics(c, LeesEdwardsBox(lengths, 0.0), push_start_positions(c));
  std::vector<Vec3> forces(push_positions_in_diameters.size(), Vec3::Zero());
  forces[0] = Vec3(force, 0, 0);
  dynamics.set_external_forces(forces);
  result["active_terms"] = dynamics.active_terms();

  const PushMeasure measure(c);
  FrameLog log(c.output.trajectory_every);
  SolverStatistics solver;
  OverlapStatistics overlaps;
  PushGeometry geometry = measure.measure(dynamics);
  log.observe(dynamics, geometry);
  const auto run_start = Clock::now();
  const double cpu_start = process_cpu_seconds();
  const std::int64_t duration_steps =
      has_duration ? static_cast<std::int64_t>(std::ceil(duration / c.run.dt - 1e-9)) : max_push_steps;
  try {
    while (dynamics.step_count() < duration_steps && !(!has_duration && geometry.passed_through)) {
      if (context.stop_requested()) throw SimulationFailure("stopped by signal at t = " + std::to_string(dynamics.time()));
      if (dynamics.step_count() >= max_push_steps)
        throw SimulationFailure("the pushed bubbles did not pass the gate in " + std::to_string(max_push_steps) +
                                " steps (set scene_params.duration)");
      dynamics.step();
      for (const SolveReport& solve : dynamics.step_solves()) solver.add(solve);
      overlaps.add(dynamics.pair_statistics(), c.particles.radius);
      geometry = measure.measure(dynamics);
      log.observe(dynamics, geometry);
      if (context.progress && dynamics.step_count() % 1000 == 0) {
        char detail[96];
        std::snprintf(detail, sizeof detail, "t %.4g", dynamics.time());
        const double done = has_duration ? dynamics.time() / duration : 0.0;
        context.progress->update(std::clamp(done, 0.0, 1.0), detail);
      }
    }
  } catch (const SimulationFailure& failure) {
    result["status"] = "failed";
    result["reason"] = failure.what();
  }
  log.finish(dynamics, geometry);
  Json frames = Json::array();
  for (const PushFrame& f : log.frames()) frames.push_back(frame_json(f, d));
  result["frames"] = frames;
  result["outcome"] = outcome_json(log.frames(), d);
  result["steps"] = dynamics.step_count();
  result["final_time"] = dynamics.time();
  result["min_gap"] = finite_or_null(overlaps.min_gap());
  result["overlaps"] = overlaps.to_json(c.particles.radius);
  result["solver"] = solver.to_json();
  result["wall_seconds"] = std::chrono::duration<double>(Clock::now() - run_start).count();
  result["cpu_seconds"] = process_cpu_seconds() - cpu_start;
  result["threads"] = context.threads;
  if (!context.out_dir.empty()) {
    const std::string path = trajectory_path(context.out_dir);
    write_trajectory(path, c, log.frames());
    result["trajectory"] = {{"path", path}, {"frames", log.frames().size()}};
    if (const auto warning = write_sidecar_or_warning(path)) result["warnings"].push_back(*warning);
  }
  return result;
}

}  // namespace froth
