// Scene `shear`: a Lees-Edwards box of bubbles or spheres under simple shear at flow.shear_rate.
// Physics: the case's lubrication model, far field and direct forces, all as resolved. It measures the
// particle stress every run.sample_every steps, reports the steady relative viscosity, writes an H5MD
// trajectory every output.trajectory_every steps and a checkpoint every output.checkpoint_every steps
// (and when asked to stop), and resumes from a checkpoint of the same case bit for bit.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "engine/dynamics/dynamics.hpp"
#include "engine/interactions/direct_force.hpp"
#include "engine/io/checkpoint.hpp"
#include "engine/io/h5md.hpp"
#include "engine/observables/structure.hpp"
#include "engine/observables/viscosity.hpp"
#include "engine/scenes/initial_positions.hpp"
#include "engine/scenes/progress.hpp"
#include "engine/scenes/result_common.hpp"
#include "engine/scenes/run_files.hpp"
#include "engine/scenes/scene.hpp"
#include "engine/version.hpp"

namespace froth {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

Json vector_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Eigen::VectorXd vector_from_json(const Json& j) {
  const auto values = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

ViscositySample sample_viscosity(const Dynamics& dynamics, const Case& c, double strain) {
  const double scale = c.flow.viscosity * c.flow.shear_rate;
  const StressParts& stress = dynamics.stress();
  ViscositySample sample;
  sample.strain = strain;
  sample.parts["solvent"] = 1.0;
  sample.parts["stresslet"] = stress.stresslet(0, 1) / scale;
  sample.parts["lubrication"] = stress.lubrication(0, 1) / scale;
  for (const DirectLawSchema& law : direct_law_schemas()) {  // every law has a part, 0 when off
    const auto it = stress.direct.find(law.name);
    sample.parts[law.name] = it == stress.direct.end() ? 0.0 : it->second(0, 1) / scale;
  }
  sample.eta_r = 1.0 + stress.total()(0, 1) / scale;
  return sample;
}

// Mixed radii: how many lubricated pairs had a coefficient set to zero (beyond the pair's own
// near-field validity inside h_cut, docs/polydispersity-laws.md), over the sampled steps.
class ZeroedCoefficientStatistics {
 public:
  void add(const PairStatistics& pairs) {
    ++samples_;
    total_ += pairs.pairs_with_zeroed_coefficient;
    max_ = std::max(max_, pairs.pairs_with_zeroed_coefficient);
  }
  Json to_json() const {
    return {{"max", max_}, {"mean", samples_ ? static_cast<double>(total_) / static_cast<double>(samples_) : 0.0}};
  }
  Json state() const { return {samples_, total_, max_}; }
  void restore(const Json& state) {
    samples_ = state.at(0);
    total_ = state.at(1);
    max_ = state.at(2);
  }

 private:
  std::int64_t samples_ = 0, total_ = 0;
  int max_ = 0;
};

// The state a trajectory frame shows: captured before the step that measures its stress.
struct FrameCapture {
  std::int64_t step;
  double time, strain, offset, tilt;
  Positions positions, velocities;
  std::vector<Eigen::Vector3i> images;
  std::vector<double> shift;
};

class ShearRun {
 public:
  ShearRun(const Case& c, const RunContext& context) : case_(c), context_(context), result_(base_result(c)) {}

  Json run() {
    const std::optional<Checkpoint> checkpoint = checkpoint_to_resume(context_.out_dir, case_.case_id);
    start(checkpoint);
    const auto run_start = Clock::now();
    const double cpu_start = process_cpu_seconds();
    try {
      while (dynamics_->step_count() < total_steps_ && !interrupted_) advance();
    } catch (const SimulationFailure& failure) {
      result_["status"] = "failed";
      result_["reason"] = failure.what();
    }
    wall_seconds_ += seconds_since(run_start);
    cpu_seconds_ += process_cpu_seconds() - cpu_start;
    if (interrupted_) {
      save_checkpoint();
      close_trajectory();
      return {{"status", "interrupted"}, {"case_id", case_.case_id}, {"step", dynamics_->step_count()}};
    }
    if (trajectory_) trajectory_->flush();
    Json result = finish();
    if (const auto warning = close_trajectory()) result["warnings"].push_back(*warning);
    return result;
  }

 private:
  void start(const std::optional<Checkpoint>& checkpoint) {
    const auto setup_start = Clock::now();
    StartingPositions start = starting_positions(case_, context_.config_cache_dir);
    setup_seconds_ = seconds_since(setup_start);
    dynamics_.emplace(case_, LeesEdwardsBox(start.box_lengths, case_.flow.shear_rate), std::move(start.positions),
                      std::move(start.radii));
    result_["configuration"] = start.summary;
    result_["active_terms"] = dynamics_->active_terms();
    total_steps_ = std::llround(case_.run.strain / (case_.flow.shear_rate * case_.run.dt));
    if (checkpoint) resume(*checkpoint);
    result_["resumed_from_step"] = checkpoint ? Json(checkpoint->step) : Json(nullptr);
    open_trajectory(checkpoint.has_value());
  }

  void open_trajectory(bool append) {
    if (case_.output.trajectory_every <= 0) return;
    const std::size_t n = dynamics_->positions().size();
    if (append) adopt_legacy_trajectory(context_.out_dir);
    trajectory_.emplace(trajectory_path(context_.out_dir), n, dynamics_->radii(),
                        std::vector<int>(n, case_.is_bubble() ? 0 : 1), engine_version(), append);
  }

  // Closes the trajectory and writes its XDMF sidecar (ParaView): a sidecar that cannot be written is
  // a warning, the run's results stand.
  std::optional<std::string> close_trajectory() {
    if (!trajectory_) return std::nullopt;
    trajectory_.reset();
    return write_sidecar_or_warning(trajectory_path(context_.out_dir));
  }

  void advance() {
    const std::int64_t step = dynamics_->step_count();
    const double strain = dynamics_->box().strain();
    const bool sampling = step % case_.run.sample_every == 0;
    const bool framing = trajectory_ && step % case_.output.trajectory_every == 0;
    std::optional<FrameCapture> frame;
    if (framing) frame = capture();
    dynamics_->step(/*measure_stress=*/sampling || framing);
    for (const SolveReport& solve : dynamics_->step_solves()) solver_.add(solve);
    if (sampling) record_sample(strain);
    if (frame) write_frame(*frame);
    const std::int64_t done = dynamics_->step_count();
    if (case_.output.checkpoint_every > 0 && done % case_.output.checkpoint_every == 0 && done < total_steps_)
      save_checkpoint();
    interrupted_ = context_.stop_requested();
  }

  void record_sample(double strain) {
    samples_.push_back(sample_viscosity(*dynamics_, case_, strain));
    overlaps_.add(dynamics_->pair_statistics(), dynamics_->radii());
    zeroed_.add(dynamics_->pair_statistics());
    if (!std::isfinite(samples_.back().eta_r))
      throw SimulationFailure("non-finite stress at strain " + std::to_string(strain));
    if (!context_.progress) return;
    char detail[96];
    std::snprintf(detail, sizeof detail, "strain %.3g  eta_r %.4g", strain, samples_.back().eta_r);
    context_.progress->update(static_cast<double>(dynamics_->step_count()) / total_steps_, detail);
  }

  FrameCapture capture() const {
    const LeesEdwardsBox& box = dynamics_->box();
    return {dynamics_->step_count(), dynamics_->time(), box.strain(), box.lees_edwards_offset(), box.tilt(),
            dynamics_->positions(), {}, dynamics_->images(), dynamics_->lees_edwards_shift()};
  }

  void write_frame(FrameCapture& frame) {
    frame.velocities = dynamics_->velocities();  // solved at the captured positions
    const ViscositySample sample = sample_viscosity(*dynamics_, case_, frame.strain);
    const std::vector<Mat3> particle_stress = dynamics_->particle_stress();
    TrajectoryFrame out;
    out.step = frame.step;
    out.time = frame.time;
    out.strain = frame.strain;
    out.lees_edwards_offset = frame.offset;
    out.tilt = frame.tilt;
    out.box_lengths = dynamics_->box().lengths();
    out.positions = &frame.positions;
    out.velocities = &frame.velocities;
    out.images = &frame.images;
    out.lees_edwards_shift = &frame.shift;
    out.stress = dynamics_->stress().total();
    out.eta_r = sample.eta_r;
    for (const auto& [name, value] : sample.parts) out.eta_r_parts.emplace_back(name, value);
    out.particle_stress = &particle_stress;
    trajectory_->write_frame(out);
  }

  Json statistics_state() const {
    Json samples = Json::array();
    for (const auto& s : samples_) samples.push_back({s.strain, s.eta_r, s.parts});
    return {{"samples", samples},
            {"solver", solver_.state()},
            {"overlaps", overlaps_.state()},
            {"zeroed_coefficients", zeroed_.state()},
            {"wall_seconds", wall_seconds_},
            {"cpu_seconds", cpu_seconds_}};
  }

  void save_checkpoint() {
    const DynamicsState state = dynamics_->state();
    Checkpoint checkpoint;
    checkpoint.case_id = case_.case_id;
    checkpoint.step = state.step;
    checkpoint.time = state.time;
    checkpoint.strain = state.strain;
    checkpoint.lees_edwards_offset = dynamics_->box().lees_edwards_offset();
    checkpoint.positions = state.positions;
    checkpoint.velocities = state.velocities;
    checkpoint.spins = state.spins;
    checkpoint.images = state.images;
    checkpoint.lees_edwards_shift = state.lees_edwards_shift;
    checkpoint.warm_start = state.warm_start;
    checkpoint.solve_history = state.solve_history;
    Json statistics = statistics_state();
    statistics["integrator_memory"] = vector_json(state.integrator_memory);
    checkpoint.statistics_json = statistics.dump();
    if (trajectory_) trajectory_->flush();  // frames up to here survive with the checkpoint
    write_checkpoint(checkpoint_path(context_.out_dir), checkpoint);
  }

  void resume(const Checkpoint& checkpoint) {
    const Json statistics = Json::parse(checkpoint.statistics_json);
    DynamicsState state;
    state.positions = checkpoint.positions;
    state.velocities = checkpoint.velocities;
    state.spins = checkpoint.spins;
    state.images = checkpoint.images;
    state.lees_edwards_shift = checkpoint.lees_edwards_shift;
    state.time = checkpoint.time;
    state.strain = checkpoint.strain;
    state.step = checkpoint.step;
    state.warm_start = checkpoint.warm_start;
    state.solve_history = checkpoint.solve_history;
    state.integrator_memory = vector_from_json(statistics.at("integrator_memory"));
    dynamics_->restore(state);
    for (const auto& s : statistics.at("samples"))
      samples_.push_back({s.at(0).get<double>(), s.at(1).get<double>(), s.at(2).get<std::map<std::string, double>>()});
    solver_.restore(statistics.at("solver"));
    overlaps_.restore(statistics.at("overlaps"));
    if (statistics.contains("zeroed_coefficients")) zeroed_.restore(statistics.at("zeroed_coefficients"));
    wall_seconds_ = statistics.at("wall_seconds");
    cpu_seconds_ = statistics.at("cpu_seconds");
  }

  Json finish() {
    const ViscosityEstimate estimate =
        steady_state_viscosity(samples_, case_.run.steady_from, case_.run.block_strain, case_.run.strain);
    result_["eta_r"] = finite_or_null(estimate.eta_r);
    result_["eta_r_stderr"] = estimate.eta_r_stderr ? finite_or_null(*estimate.eta_r_stderr) : Json(nullptr);
    Json parts = Json::object();
    for (const auto& [name, value] : estimate.parts) parts[name] = finite_or_null(value);
    result_["eta_r_parts"] = parts;
    result_["blocks"] = estimate.blocks;
    result_["samples"] = estimate.samples;
    for (const auto& warning : estimate.warnings) result_["warnings"].push_back(warning);
    result_["steps"] = dynamics_->step_count();
    result_["strain"] = dynamics_->box().strain();
    result_["min_gap"] = finite_or_null(overlaps_.min_gap());
    result_["overlaps"] = overlaps_.to_json(dynamics_->radii());
    result_["pairs_with_zeroed_coefficient"] = zeroed_.to_json();
    result_["solver"] = solver_.to_json();
    result_["neighbour_rebuilds"] = dynamics_->neighbour_rebuilds();
    result_["wall_seconds"] = wall_seconds_;
    result_["cpu_seconds"] = cpu_seconds_;
    result_["setup_seconds"] = setup_seconds_;
    result_["threads"] = context_.threads;
    if (case_.run.integrator == "inertial") {
      // Of the reference particle (radius a, the number mean) when the radii differ.
      const double mass = case_.run.density * sphere_volume(case_.particles.radius);
      result_["stokes_number"] = mass * case_.flow.shear_rate / (6 * pi * case_.flow.viscosity * case_.particles.radius);
    }
    Json series = Json::array();
    for (const auto& sample : samples_) series.push_back({sample.strain, finite_or_null(sample.eta_r)});
    result_["series"] = series;
    result_.update(final_structure());  // last: it frees the dynamics
    if (trajectory_ && trajectory_->set_aside_path())
      result_["warnings"].push_back("an unreadable trajectory was set aside as " + *trajectory_->set_aside_path());
    if (result_["status"] == "ok" && !std::isfinite(estimate.eta_r)) {
      result_["status"] = "failed";
      result_["reason"] = "no steady samples: eta_r undefined (run.steady_from >= run.strain?)";
    }
    // A failed run has no viscosity: samples taken before the failure may be the instability's onset.
    // The series stays, for diagnosis.
    if (result_["status"] == "failed") {
      result_["eta_r"] = nullptr;
      result_["eta_r_stderr"] = nullptr;
      for (auto& [name, value] : result_["eta_r_parts"].items()) value = nullptr;
    }
    return result_;
  }

  // physics.md 8 on the final configuration: dispersion (Eq. 6.1) and order (q6, crystallinity), with
  // neighbour ranges scaled by each pair's radii (1.5 d at equal radii).
  // The dynamics is released first: its solver's arrays and the structure's neighbour lists together
  // were the run's peak memory (bench/README.md "Where the memory goes").
  Json final_structure() {
    const Positions positions = dynamics_->positions();
    const LeesEdwardsBox box = dynamics_->box();
    const std::vector<double> radii = dynamics_->radii();
    dynamics_.reset();
    try {
      const StructureSummary s = summarize_structure(positions, box, radii);
      return {{"g_eta_mean", finite_or_null(s.mean_correlation)},
              {"q6_mean", finite_or_null(s.mean_q6)},
              {"crystalline_fraction", finite_or_null(s.crystalline_fraction)}};
    } catch (const std::invalid_argument& too_small) {
      // A box under 3 d cannot hold the 1.5 d neighbour shells without seeing images twice.
      return {{"g_eta_mean", nullptr}, {"q6_mean", nullptr}, {"crystalline_fraction", nullptr},
              {"note", too_small.what()}};
    }
  }

  const Case& case_;
  const RunContext& context_;
  Json result_;
  std::optional<Dynamics> dynamics_;
  std::optional<H5mdWriter> trajectory_;
  std::int64_t total_steps_ = 0;
  std::vector<ViscositySample> samples_;
  SolverStatistics solver_;
  OverlapStatistics overlaps_;
  ZeroedCoefficientStatistics zeroed_;
  double setup_seconds_ = 0, wall_seconds_ = 0, cpu_seconds_ = 0;
  bool interrupted_ = false;
};

}  // namespace

Json run_shear_scene(const Case& c, const RunContext& context) { return ShearRun(c, context).run(); }

}  // namespace froth
