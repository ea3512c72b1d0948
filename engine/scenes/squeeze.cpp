// Scene `squeeze` (physics.md 10, 13): two bodies on the x axis in an open box, pushed together by
// equal and opposite constant forces. Their radii are particles.radii ([a1, a2], body 0 and body 1)
// or both particles.radius; unequal bodies take the two-radius laws (docs/polydispersity-laws.md). Only the squeeze term acts (head on, nothing slides, pumps or
// twists); the far field and direct forces are as resolved (defaults: none). The run ends at
// scene_params.duration, else at contact (bubbles) or below scene_params.end_gap (spheres).
//
// Stepping is the scene's own: the gap closes like exp(-t) for spheres and ever faster for bubbles,
// so a fixed step either wastes millions of steps far out or jumps through the last gaps. Each step
// takes dt = 2^-k run.dt (run.dt capped at duration / 400) with the smallest k at which |dh| per
// step stays below gap_fraction_per_step of max(|h|, h_min) (|h|: the overlap depth after contact),
// judged from the last step's rate; a step that moved twice as far is undone and retaken smaller.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "engine/dynamics/dynamics.hpp"
#include "engine/interactions/direct_force.hpp"
#include "engine/interactions/far_field.hpp"
#include "engine/interactions/lubrication.hpp"
#include "engine/scenes/progress.hpp"
#include "engine/scenes/result_common.hpp"
#include "engine/scenes/scene.hpp"

namespace froth {

namespace {

using Clock = std::chrono::steady_clock;

struct BodyRadii {
  double first, second;
  bool equal() const { return first == second; }
  double contact() const { return first + second; }
};

// particles.radii (resolved: present only when the two differ), else both particles.radius.
BodyRadii body_radii(const Case& c) {
  const std::vector<double>& radii = c.particles.radii;
  if (radii.empty()) return {c.particles.radius, c.particles.radius};
  if (radii.size() != 2)
    throw CaseError("particles.radii", "the squeeze scene takes the radii of its two bodies, [a1, a2]");
  return {radii[0], radii[1]};
}

// |dh| per step as a fraction of the (floored) gap: Euler's error in t(h) is about half of it.
constexpr double gap_fraction_per_step = 0.002;
constexpr std::int64_t max_squeeze_steps = 10'000'000;
constexpr int finest_level = 60;           // dt >= 2^-60 run.dt
constexpr std::size_t series_capacity = 4096;
constexpr std::size_t reported_samples = 400;

// How the gap advances by one step of dt; restore() undoes steps since save().
class GapStepper {
 public:
  virtual ~GapStepper() = default;
  virtual SolveReport step(double dt) = 0;
  virtual double gap() const = 0;
  virtual void save() = 0;
  virtual void restore() = 0;
  virtual const PairStatistics& pair_statistics() const = 0;
  virtual Json active_terms() const = 0;
};

// The engine's FLD step. Its time step is the case's run.dt, so a new dt is a new Dynamics continuing
// from the old one's exact state.
class DynamicsGapStepper final : public GapStepper {
 public:
  DynamicsGapStepper(const Case& c, Positions positions, std::vector<Vec3> forces)
      : case_(c),
        radii_(body_radii(c)),
        forces_(std::move(forces)),
        dynamics_(c, LeesEdwardsBox::open(), std::move(positions), {radii_.first, radii_.second}) {
    dynamics_.set_external_forces(forces_);
    saved_ = dynamics_.state();
  }

  SolveReport step(double dt) override {
    if (dt != case_.run.dt) {
      const DynamicsState state = dynamics_.state();
      case_.run.dt = dt;
      dynamics_ = Dynamics(case_, LeesEdwardsBox::open(), state.positions, {radii_.first, radii_.second});
      dynamics_.restore(state);
      dynamics_.set_external_forces(forces_);
    }
    return dynamics_.step();
  }
  double gap() const override {
    const Positions& x = dynamics_.positions();
    return (x[1] - x[0]).norm() - radii_.contact();
  }
  void save() override { saved_ = dynamics_.state(); }
  void restore() override { dynamics_.restore(saved_); }
  const PairStatistics& pair_statistics() const override { return dynamics_.pair_statistics(); }
  Json active_terms() const override {
    Json terms = dynamics_.active_terms();
    terms["integration"] = "dynamics";
    return terms;
  }

 private:
  Case case_;
  BodyRadii radii_;
  std::vector<Vec3> forces_;
  Dynamics dynamics_;
  DynamicsState saved_;
};

// Without a far field the FLD system of an isolated pair is singular (its centre of mass moves
// freely, and the block-Jacobi preconditioner cannot invert a bubble's rank-one diagonal block), so
// the engine's solver refuses it. Head on, the problem is one equation: the relative force balance
// 2 (f - F_direct) = (2 a_sq + R0) (-dh/dt), stepped with Euler like the engine; with unequal bodies
// (f - F_direct) = (a_sq + R*) (-dh/dt), R* = R0_1 R0_2 / (R0_1 + R0_2) their drags in series.
class PairGapStepper final : public GapStepper {
 public:
  PairGapStepper(const Case& c, double initial_gap, double force)
      : case_(c), radii_(body_radii(c)), force_(force), gap_(initial_gap), saved_gap_(initial_gap),
        lubrication_(make_lubrication_model(c)), gap_floor_(gap_floor_from_name(c.model.gap_floor)), direct_(c),
        drag_(pair_drag(c, radii_)) {
    note_statistics();
  }

  SolveReport step(double dt) override {
    const double r = radii_.contact() + gap_;
    const double a_1 = radii_.first, a_2 = radii_.second;
    const double floored = floored_gap(r, a_1, a_2, case_.model.h_min, gap_floor_);
    double direct = 0;
    direct_.for_each([&](const auto& law, std::size_t) {
      if (r < law.cutoff(a_1, a_2)) direct += law.normal_force(r, a_1, a_2);
    });
    const double resistance = 2 * lubrication_->coefficients(PairGeometry{r, floored, a_1, a_2}).squeeze + drag_;
    gap_ -= dt * 2 * (force_ - direct) / resistance;
    note_statistics();
    SolveReport report;
    report.converged = std::isfinite(gap_) && resistance > 0;
    report.finite = std::isfinite(gap_);
    if (!report.converged) throw SimulationFailure("squeeze pair resistance " + std::to_string(resistance) + " is not positive");
    return report;
  }
  double gap() const override { return gap_; }
  void save() override { saved_gap_ = gap_; }
  void restore() override {
    gap_ = saved_gap_;
    note_statistics();
  }
  const PairStatistics& pair_statistics() const override { return statistics_; }
  Json active_terms() const override {
    Json terms = {{"lubrication", lubrication_->name()}, {"far_field", case_.model.far_field}, {"integration", "pair"}};
    for (const DirectLawSchema& law : direct_law_schemas()) terms[law.name] = direct_.has(law.name);
    return terms;
  }

 private:
  // Twice the drag in series: the one-radius form's R0 at equal bodies.
  static double pair_drag(const Case& c, const BodyRadii& radii) {
    const auto drag = [&](double a) {
      return far_field_coefficients(c.model.far_field, a, c.flow.viscosity, c.particles.phi).drag;
    };
    if (radii.equal()) return drag(radii.first);
    const double r0_1 = drag(radii.first), r0_2 = drag(radii.second);
    return r0_1 + r0_2 > 0 ? 2 * r0_1 * r0_2 / (r0_1 + r0_2) : 0.0;
  }

  void note_statistics() {
    const double contact = radii_.contact();
    const double r = contact + gap_;
    statistics_ = PairStatistics{};
    statistics_.min_centre_distance = r;
    statistics_.closest_i = statistics_.contact_closest_i = 0;
    statistics_.closest_j = statistics_.contact_closest_j = 1;
    statistics_.min_contact_ratio = r / contact;
    statistics_.overlapping_pairs = r < contact ? 1 : 0;
    statistics_.deepest_overlap = std::max(0.0, contact - r);
    direct_.for_each([&](const auto& law, std::size_t) {
      if (law.at_cap(r, radii_.first, radii_.second)) statistics_.pairs_at_cap = 1;
    });
  }

  const Case& case_;
  BodyRadii radii_;
  double force_, gap_, saved_gap_;
  std::unique_ptr<LubricationModel> lubrication_;
  GapFloor gap_floor_;
  DirectForceSet direct_;
  double drag_;
  PairStatistics statistics_;
};

// Unequal bodies: no active coefficient may be <= 0 at the initial gap, the largest gap evaluated
// (physics.md 13; resolve checks the reference radius, the pair's own ratio is checked here).
void check_pair_at_initial_gap(const Case& c, const BodyRadii& radii, double initial_gap) {
  if (radii.equal()) return;
  const auto model = make_lubrication_model(c);
  if (const auto refusal = model->mixed_radii_refusal()) throw CaseError(refusal->path, refusal->reason);
  const double r = radii.contact() + initial_gap;
  const double gap = floored_gap(r, radii.first, radii.second, c.model.h_min, c.model.gap_floor);
  if (model->coefficients(PairGeometry{r, gap, radii.first, radii.second}).squeeze > 0) return;
  throw CaseError("scene_params.initial_gap", "must be below the gap at which the " + model->name() +
                                                  " squeeze coefficient of bodies of radii " +
                                                  std::to_string(radii.first) + " and " + std::to_string(radii.second) +
                                                  " turns <= 0 (got " + std::to_string(initial_gap) + ")");
}

// Body 0 at -(a_1 + h0/2), body 1 at +(a_2 + h0/2): surface gap h0.
std::unique_ptr<GapStepper> make_gap_stepper(const Case& c, double initial_gap, double force) {
  const BodyRadii radii = body_radii(c);
  check_pair_at_initial_gap(c, radii, initial_gap);
  if (c.model.far_field == "none") return std::make_unique<PairGapStepper>(c, initial_gap, force);
  const Positions x{Vec3(-(radii.first + 0.5 * initial_gap), 0, 0), Vec3(radii.second + 0.5 * initial_gap, 0, 0)};
  return std::make_unique<DynamicsGapStepper>(c, x, std::vector<Vec3>{Vec3(force, 0, 0), Vec3(-force, 0, 0)});
}

// Every step's (t, h), thinned by halves so memory stays bounded on long runs.
class GapSeries {
 public:
  void add(std::int64_t step, double t, double h) {
    if (step % stride_ != 0) return;
    points_.push_back({t, h});
    if (points_.size() < 2 * series_capacity) return;
    std::vector<std::array<double, 2>> kept;
    for (std::size_t i = 0; i < points_.size(); i += 2) kept.push_back(points_[i]);
    points_.swap(kept);
    stride_ *= 2;
  }

  // About `count` points evenly spread over the recorded steps, plus the last state.
  Json to_json(std::size_t count, double t_end, double h_end) const {
    Json out = Json::array();
    const std::size_t every = std::max<std::size_t>(1, points_.size() / count);
    for (std::size_t i = 0; i < points_.size(); i += every) out.push_back({points_[i][0], points_[i][1]});
    if (points_.empty() || points_.back()[0] != t_end) out.push_back({t_end, h_end});
    return out;
  }

 private:
  std::vector<std::array<double, 2>> points_;
  std::int64_t stride_ = 1;
};

bool direct_force_on(const Case& c) {
  return !c.model.direct_forces.empty();
}

struct SqueezeEnd {
  std::optional<double> duration;
  std::optional<double> end_gap;  // spheres
  bool at_contact = false;        // bubbles without a direct force or duration
};

SqueezeEnd squeeze_end(const Case& c) {
  SqueezeEnd end;
  const Json& p = c.scene_params;
  if (p.contains("duration") && !p["duration"].is_null()) {
    end.duration = p["duration"].get<double>();
    return end;
  }
  if (c.is_bubble())
    end.at_contact = !direct_force_on(c);
  else
    end.end_gap = p.at("end_gap").get<double>();
  return end;
}

// The dt level k (dt = 2^-k run.dt) at which the last rate moves the gap by at most the allowed step.
int level_for(double rate, double floored_gap, double base_dt) {
  if (rate <= 0) return 0;
  const double wanted = gap_fraction_per_step * floored_gap / rate;
  if (wanted >= base_dt) return 0;
  return std::min(finest_level, static_cast<int>(std::ceil(std::log2(base_dt / wanted))));
}

}  // namespace

Json run_squeeze_scene(const Case& c, const RunContext& context) {
  Json result = base_result(c);
  const double a = c.particles.radius;
  const double force = c.scene_params.at("force").get<double>();
  const double initial_gap = c.scene_params.at("initial_gap").get<double>();
  const SqueezeEnd end = squeeze_end(c);
  const BodyRadii bodies = body_radii(c);
  const std::vector<double> radii{bodies.first, bodies.second};
  const std::unique_ptr<GapStepper> stepper = make_gap_stepper(c, initial_gap, force);
  result["active_terms"] = stepper->active_terms();

  GapSeries series;
  SolverStatistics solver;
  OverlapStatistics overlaps;
  std::optional<double> contact_time;
  std::string end_reason = "duration";
  // A run to a duration is cut into enough steps for the series to resolve it.
  const double base_dt = end.duration ? std::min(c.run.dt, *end.duration / reported_samples) : c.run.dt;
  double t = 0, h = initial_gap, rate = 0, dt_min = base_dt, dt_max = 0;
  std::int64_t steps = 0, retaken = 0;
  series.add(0, t, h);
  const auto run_start = Clock::now();
  const double cpu_start = process_cpu_seconds();
  try {
    for (;;) {
      if (end.duration && t >= *end.duration * (1 - 1e-12)) break;
      if (end.end_gap && h < *end.end_gap) { end_reason = "end_gap"; break; }
      if (context.stop_requested()) throw SimulationFailure("stopped by signal at t = " + std::to_string(t));
      if (steps >= max_squeeze_steps)
        throw SimulationFailure("more than " + std::to_string(max_squeeze_steps) +
                                " steps before the squeeze ended (is the pair held apart? set scene_params.duration)");
      // The step's scale: the gap, floored at h_min; once the bodies overlap, the overlap depth. Below the
      // floor the speed is constant, so steps of a fixed fraction of h_min would take millions of them
      // to run out a duration past contact; a fraction of the depth keeps the deepening overlap (and
      // any direct force that depends on it) resolved at a cost logarithmic in the depth.
      const double floored = std::max(std::abs(h), c.model.h_min);
      int level = level_for(rate, floored, base_dt);
      stepper->save();
      for (;;) {
        double dt = std::ldexp(base_dt, -level);
        if (end.duration) dt = std::min(dt, *end.duration - t);
        const SolveReport report = stepper->step(dt);
        const double h_next = stepper->gap();
        const double moved = std::abs(h_next - h);
        if (moved > 2 * gap_fraction_per_step * floored && level < finest_level) {
          stepper->restore();
          level = std::max(level + 1, level_for(moved / dt, floored, base_dt));
          ++retaken;
          continue;
        }
        solver.add(report);
        overlaps.add(stepper->pair_statistics(), radii);
        rate = moved / dt;
        dt_min = std::min(dt_min, dt);
        dt_max = std::max(dt_max, dt);
        if (!contact_time && h > 0 && h_next <= 0) contact_time = t + dt * h / (h - h_next);
        t += dt;
        h = h_next;
        break;
      }
      ++steps;
      series.add(steps, t, h);
      if (!std::isfinite(h)) throw SimulationFailure("non-finite gap at t = " + std::to_string(t));
      if (end.at_contact && contact_time) { end_reason = "contact"; break; }
      if (context.progress && steps % 1000 == 0) {
        char detail[96];
        std::snprintf(detail, sizeof detail, "t %.4g  h/a %.3g", t, h / a);
        const double done = end.duration ? t / *end.duration : 1 - std::max(h, 0.0) / initial_gap;
        context.progress->update(std::clamp(done, 0.0, 1.0), detail);
      }
    }
  } catch (const SimulationFailure& failure) {
    result["status"] = "failed";
    result["reason"] = failure.what();
    end_reason = "failed";
  }
  result["end_reason"] = end_reason;
  result["gap_series"] = series.to_json(reported_samples, t, h);
  result["contact_time"] = contact_time ? finite_or_null(*contact_time) : Json(nullptr);
  result["final_gap"] = finite_or_null(h);
  result["final_time"] = finite_or_null(t);
  result["steps"] = steps;
  result["stepping"] = {{"adaptive", true},
                        {"gap_fraction_per_step", gap_fraction_per_step},
                        {"dt_max", dt_max},
                        {"dt_min", dt_min},
                        {"steps_retaken", retaken}};
  result["min_gap"] = finite_or_null(overlaps.min_gap());
  result["overlaps"] = overlaps.to_json(radii);
  result["solver"] = solver.to_json();
  result["wall_seconds"] = std::chrono::duration<double>(Clock::now() - run_start).count();
  result["cpu_seconds"] = process_cpu_seconds() - cpu_start;
  result["threads"] = context.threads;
  return result;
}

}  // namespace froth
