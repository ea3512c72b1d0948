#include "engine/dynamics/dynamics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "engine/core/parallel.hpp"
#include "engine/dynamics/block_matrix.hpp"
#include "engine/dynamics/pair_resistance.hpp"
#include "engine/geometry/neighbours.hpp"
#include "engine/interactions/direct_force.hpp"
#include "engine/interactions/far_field.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {

Mat3 StressParts::total() const {
  Mat3 sum = stresslet + lubrication;
  for (const auto& [name, part] : direct) sum += part;
  return sum;
}

class Dynamics::Impl {
 public:
  virtual ~Impl() = default;
  virtual void set_external_forces(std::vector<Vec3> forces) = 0;
  virtual SolveReport step(bool measure_stress) = 0;
  virtual const std::vector<SolveReport>& step_solves() const = 0;
  virtual const Positions& positions() const = 0;
  virtual const Positions& velocities() const = 0;
  virtual const Positions& spins() const = 0;
  virtual const std::vector<double>& radii() const = 0;
  virtual const LeesEdwardsBox& box() const = 0;
  virtual std::int64_t step_count() const = 0;
  virtual double time() const = 0;
  virtual const StressParts& stress() const = 0;
  virtual const PairStatistics& pair_statistics() const = 0;
  virtual const std::vector<Eigen::Vector3i>& images() const = 0;
  virtual const std::vector<double>& lees_edwards_shift() const = 0;
  virtual std::int64_t neighbour_rebuilds() const = 0;
  virtual Json active_terms() const = 0;
  virtual std::vector<Mat3> particle_stress() const = 0;
  virtual DynamicsState state() const = 0;
  virtual void restore(const DynamicsState& state) = 0;
};

namespace {

using Vector = Eigen::VectorXd;

// The far field's phi: what the box actually holds (the paper's construction rounds the base-box
// count, so it differs slightly from the requested particles.phi); the case's phi without a box. With
// mixed radii the total: sum of (4/3) pi a_i^3 over V.
double volume_fraction(const Case& c, const LeesEdwardsBox& box, const std::vector<double>& radii,
                       bool monodisperse) {
  if (!box.periodic()) return c.particles.phi;
  if (monodisperse) return static_cast<double>(radii.size()) * sphere_volume(c.particles.radius) / box.volume();
  double volume = 0;
  for (const double a : radii) volume += sphere_volume(a);
  return volume / box.volume();
}

// One radius per particle (empty: all particles.radius), each positive and finite.
std::vector<double> checked_radii(const Case& c, std::size_t count, std::vector<double> radii) {
  if (radii.empty()) radii.assign(count, c.particles.radius);
  if (radii.size() != count)
    throw std::invalid_argument("dynamics: " + std::to_string(radii.size()) + " radii for " + std::to_string(count) +
                                " particles");
  for (std::size_t i = 0; i < count; ++i)
    if (!(radii[i] > 0) || !std::isfinite(radii[i]))
      throw std::invalid_argument("dynamics: the radius of particle " + std::to_string(i) + " is " +
                                  std::to_string(radii[i]) + " (must be a positive number)");
  return radii;
}

// Every particle at the reference radius: the monodisperse formulas (and their bits) apply.
bool all_at(const std::vector<double>& radii, double radius) {
  return std::all_of(radii.begin(), radii.end(), [&](double a) { return a == radius; });
}

std::string format_number(double value, int precision = 4) {
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

// Culling by a law's affine reach keeps pairs up to this relative margin beyond it: the law's own
// cutoff (rounded differently) decides.
constexpr double reach_margin = 1e-12;

// What an evaluation records besides the forces; each level includes the one before.
enum class Measure { nothing, statistics, stress };

// A listed pair's minimum-image separation x_j - x_i and its squared length.
struct PairSeparation {
  Vec3 r;
  double distance_squared;
};

// The pair loop works on chunks of this many listed pairs: a chunk's scratch stays in L1.
constexpr std::size_t pair_chunk = 256;
using ChunkSeparations = std::array<PairSeparation, pair_chunk>;
using ChunkOffsets = std::array<int, pair_chunk>;

// A pair inside the lubrication cutoff. Kept compact (what each integrator derives from it lives in
// its own array) so the pair pass streams through little memory.
struct LubricatedPair {
  int i, j;
  Vec3 r;           // x_j - x_i (minimum image)
  double distance;  // |r|
};

template <int Dof>
class DynamicsImpl final : public Dynamics::Impl {
 public:
  DynamicsImpl(const Case& c, const LeesEdwardsBox& box, Positions positions, std::vector<double> radii)
      : case_(c),
        box_(box),
        radius_(c.particles.radius),
        radii_(checked_radii(c, positions.size(), std::move(radii))),
        monodisperse_(all_at(radii_, radius_)),
        largest_radius_(radii_.empty() ? radius_ : *std::max_element(radii_.begin(), radii_.end())),
        viscosity_(c.flow.viscosity),
        lubrication_(make_lubrication_model(c)),
        gap_floor_(gap_floor_from_name(c.model.gap_floor)),
        direct_(c),
        far_field_(per_particle_far_field(volume_fraction(c, box, radii_, monodisperse_))),
        neighbours_(interaction_range(), 0.3 * c.particles.radius) {
    if (!monodisperse_) check_mixed_radii();
    state_.positions = std::move(positions);
    const std::size_t n = state_.positions.size();
    state_.velocities.assign(n, Vec3::Zero());
    state_.spins.assign(n, Vec3::Zero());
    state_.images.assign(n, Eigen::Vector3i::Zero());
    state_.lees_edwards_shift.assign(n, 0.0);
    state_.strain = box_.strain();
    displacement_since_build_.assign(n, Vec3::Zero());
    for (std::size_t i = 0; i < n; ++i) box_.wrap(state_.positions[i], state_.images[i], state_.lees_edwards_shift[i]);
    strain_rate_ = Mat3::Zero();
    strain_rate_(0, 1) = strain_rate_(1, 0) = 0.5 * box_.shear_rate();
    direct_.for_each([&](const auto& law, std::size_t) {
      direct_cutoff_.push_back(law.cutoff(largest_radius_, largest_radius_));
      direct_reach_.push_back(law.reach());
      pair_reach_.push_back(law.reach());
    });
    if (lubrication_) pair_reach_.push_back({.per_contact_distance = 1.0, .beyond_contact = c.model.h_cut});
    range_squared_ = interaction_range() * interaction_range();
    // Mixed radii: the list keeps each pair within its own reach (plus the skin), not the largest's.
    if (!monodisperse_) neighbours_.set_pair_range([this](int i, int j) { return pair_reach(radii_[i] + radii_[j]); });
    configure_solver(c.solver);
  }

  void configure_solver(const SolverSpec& spec) {
    if (spec.preconditioner == "ssor")
      solver_.set_preconditioner(Preconditioner::ssor);
    else if (spec.preconditioner != "block_jacobi")
      throw CaseError("solver.preconditioner", "unknown preconditioner '" + spec.preconditioner + "'");
    if (spec.predictor == "latest")
      predictor_ = Predictor::latest;
    else if (spec.predictor == "linear")
      predictor_ = Predictor::linear;
    else if (spec.predictor != "previous")
      throw CaseError("solver.predictor", "unknown predictor '" + spec.predictor + "'");
    if (spec.block_precision == "float") {
      if (spec.tolerance < single_precision_minimum_tolerance)
        throw CaseError("solver.block_precision", block_precision_refusal(spec.tolerance));
      matrix_.set_block_precision(BlockPrecision::single_precision);
    } else if (spec.block_precision != "double") {
      throw CaseError("solver.block_precision", "unknown block precision '" + spec.block_precision + "'");
    }
  }

  void set_external_forces(std::vector<Vec3> forces) override { external_ = std::move(forces); }

  SolveReport step(bool measure_stress) override {
    const double dt = case_.run.dt;
    const std::string& integrator = case_.run.integrator;
    const Measure measure = measure_stress ? Measure::stress : Measure::statistics;
    step_solves_.clear();
    SolveReport report;
    if (integrator == "inertial") {
      report = step_inertial(dt, measure);
    } else {
      report = evaluate(state_.positions, box_, measure);
      total_velocities(state_.positions, box_, velocity_);
      if (integrator == "midpoint") {
        LeesEdwardsBox half_box = box_;
        half_box.advance(0.5 * dt);
        half_positions_ = state_.positions;
        for (std::size_t i = 0; i < half_positions_.size(); ++i) half_positions_[i] += 0.5 * dt * velocity_[i];
        half_wrapped_ = half_positions_;
        wrap_copy(half_wrapped_, half_box);
        start_solution_ = solution_;
        evaluate(half_wrapped_, half_box, Measure::nothing);
        total_velocities(half_positions_, half_box, velocity_);
        // The start-of-step disturbance velocities stay the reported ones (and the warm start of the
        // next step's first solve).
        solution_.swap(start_solution_);
        unpack(solution_);
      }
      advance_positions(velocity_, dt);
    }
    ++state_.step;
    state_.time += dt;
    return report;
  }

  const std::vector<SolveReport>& step_solves() const override { return step_solves_; }
  const Positions& positions() const override { return state_.positions; }
  const Positions& velocities() const override { return state_.velocities; }
  const Positions& spins() const override { return state_.spins; }
  const std::vector<double>& radii() const override { return radii_; }
  const LeesEdwardsBox& box() const override { return box_; }
  std::int64_t step_count() const override { return state_.step; }
  double time() const override { return state_.time; }
  const StressParts& stress() const override { return stress_; }
  const PairStatistics& pair_statistics() const override { return statistics_; }
  const std::vector<Eigen::Vector3i>& images() const override { return state_.images; }
  const std::vector<double>& lees_edwards_shift() const override { return state_.lees_edwards_shift; }
  std::int64_t neighbour_rebuilds() const override { return neighbours_.rebuild_count(); }

  Json active_terms() const override {
    Json terms = Json::object();
    terms["lubrication"] = lubrication_ ? Json(lubrication_->name()) : Json(nullptr);
    terms["far_field"] = case_.model.far_field;
    terms["unknowns_per_particle"] = Dof;
    for (const DirectLawSchema& law : direct_law_schemas()) terms[law.name] = direct_.has(law.name);
    terms["integrator"] = case_.run.integrator;
    return terms;
  }

  std::vector<Mat3> particle_stress() const override {
    const std::size_t n = state_.positions.size();
    std::vector<Mat3> sigma(n);
    for (std::size_t i = 0; i < n; ++i) {
      sigma[i] = far_field_[i].stresslet * strain_rate_;
      if (i < particle_virial_.size()) sigma[i] += particle_virial_[i];
      sigma[i] /= sphere_volume(radii_[i]);
    }
    return sigma;
  }

  DynamicsState state() const override {
    DynamicsState s = state_;
    s.strain = box_.strain();
    s.warm_start = solution_;
    s.solve_history = solve_history_;
    s.integrator_memory = inertial_acceleration_;
    return s;
  }

  void restore(const DynamicsState& s) override {
    state_ = s;
    box_.set_strain(s.strain);
    solution_ = s.warm_start;
    solve_history_ = s.solve_history;
    inertial_acceleration_ = s.integrator_memory;
    displacement_since_build_.assign(state_.positions.size(), Vec3::Zero());
    neighbours_.rebuild(state_.positions, box_);
  }

 private:
  // The largest pair's: every law's reach grows with a_1 + a_2.
  double interaction_range() const {
    const double a = largest_radius_;
    double range = lubrication_ ? a + a + case_.model.h_cut : 0.0;  // +inf without a cutoff
    direct_.for_each([&](const auto& law, std::size_t) { range = std::max(range, law.cutoff(a, a)); });
    // The overlap rule needs the closest pairs even when nothing else acts.
    return std::max(range, a + a);
  }

  // Drag, spin resistance and stresslet of each particle from its own radius, at the total phi.
  std::vector<FarFieldCoefficients> per_particle_far_field(double phi) const {
    const FarFieldCoefficients reference = far_field_coefficients(case_.model.far_field, radius_, viscosity_, phi);
    std::vector<FarFieldCoefficients> out(radii_.size(), reference);
    if (!monodisperse_)
      for (std::size_t i = 0; i < radii_.size(); ++i)
        out[i] = far_field_coefficients(case_.model.far_field, radii_[i], viscosity_, phi);
    return out;
  }

  // Mixed radii: every law must have a two-radius form.
  void check_mixed_radii() const {
    if (!lubrication_) return;
    if (const auto refusal = lubrication_->mixed_radii_refusal()) throw CaseError(refusal->path, refusal->reason);
  }


  static void wrap_copy(Positions& x, const LeesEdwardsBox& box) {
    Eigen::Vector3i image;
    double shift = 0;
    for (Vec3& p : x) box.wrap(p, image, shift);
  }

  void total_velocities(const Positions& x, const LeesEdwardsBox& box, Positions& v) const {
    v.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Vec3 disturbance = solution_.template segment<3>(Dof * i);
      v[i] = disturbance + Vec3(box.shear_rate() * x[i].y(), 0, 0);
    }
  }

  void advance_positions(const Positions& velocity, double dt) {
    for (std::size_t i = 0; i < velocity.size(); ++i) {
      // Motion relative to the imposed flow, for the Verlet-skin criterion.
      const Vec3 affine(box_.shear_rate() * state_.positions[i].y(), 0, 0);
      displacement_since_build_[i] += (velocity[i] - affine) * dt;
      state_.positions[i] += velocity[i] * dt;
    }
    box_.advance(dt);
    for (std::size_t i = 0; i < state_.positions.size(); ++i)
      box_.wrap(state_.positions[i], state_.images[i], state_.lees_edwards_shift[i]);
  }

  // A rebuilt list starts the non-affine displacement count afresh.
  void update_neighbours(const Positions& x, const LeesEdwardsBox& box) {
    if (neighbours_.update(x, box, displacement_since_build_))
      for (Vec3& d : displacement_since_build_) d.setZero();
  }

  // Velocity Verlet's half kick with the carried accelerations.
  void half_kick(double dt) {
    for (std::size_t i = 0; i < state_.positions.size(); ++i) {
      state_.velocities[i] += 0.5 * dt * inertial_acceleration_.template segment<3>(Dof * i);
      if constexpr (Dof == 6) state_.spins[i] += 0.5 * dt * inertial_acceleration_.template segment<3>(Dof * i + 3);
    }
  }

  // Assembles and solves (R_iso + R_lub) X' = load at positions x in box.
  SolveReport evaluate(const Positions& x, const LeesEdwardsBox& box, Measure measure) {
    update_neighbours(x, box);
    load_.setZero(Dof * x.size());
    collect_pairs(x, box, load_, measure);
    assemble_resistance(load_);
    solver_.prepare(matrix_);
    if (solution_.size() != load_.size()) solution_ = Vector::Zero(load_.size());
    predict_warm_start();
    const SolveReport report =
        solver_.solve(matrix_, load_, solution_, case_.solver.tolerance, case_.solver.max_iterations);
    remember_solution();
    step_solves_.push_back(report);
    check_solve(report, box);
    unpack(solution_);
    if (measure == Measure::stress) measure_lubrication_stress(box);
    return report;
  }

  // The solves of a run form one sequence evenly spaced in time (one per step with `euler`, two with
  // `midpoint`: dt / 2 apart). `previous` warm-starts from solution_ as it stands: the last solve's
  // with euler, the step's first solve for both of midpoint's (the half-step solve is not kept).
  // `latest` starts from the last solve of the sequence, `linear` extrapolates the last two.
  void predict_warm_start() {
    if (predictor_ == Predictor::previous || solve_history_.empty()) return;
    const Vector& latest = solve_history_[0];
    if (latest.size() != solution_.size()) return;
    if (predictor_ == Predictor::linear && solve_history_.size() > 1 && solve_history_[1].size() == latest.size())
      solution_ = 2.0 * latest - solve_history_[1];
    else
      solution_ = latest;
  }

  void remember_solution() {
    if (predictor_ == Predictor::previous) return;
    const std::size_t kept = predictor_ == Predictor::linear ? 2 : 1;
    if (solve_history_.size() < kept) solve_history_.resize(kept);
    std::rotate(solve_history_.rbegin(), solve_history_.rbegin() + 1, solve_history_.rend());  // oldest to the front
    solve_history_[0] = solution_;
  }

  void check_solve(const SolveReport& report, const LeesEdwardsBox& box) const {
    const std::string where = " at step " + std::to_string(state_.step) + ", strain " + format_number(box.strain());
    if (!report.finite) throw SimulationFailure("non-finite values in the hydrodynamic system" + where);
    if (!report.converged)
      throw SimulationFailure("solver did not converge in " + std::to_string(report.iterations) + " iterations" +
                              where + ", residual " + format_number(report.relative_residual, 3));
  }

  void unpack(const Vector& solution) {
    for (std::size_t i = 0; i < state_.velocities.size(); ++i) {
      state_.velocities[i] = solution.template segment<3>(Dof * i);
      if constexpr (Dof == 6) state_.spins[i] = solution.template segment<3>(Dof * i + 3);
    }
  }

  // One pass over the neighbour pairs: direct and external forces into `load`, the pair statistics
  // and overlap rule, and the list of lubricated pairs.
  void collect_pairs(const Positions& x, const LeesEdwardsBox& box, Vector& load, Measure measure) {
    lubricated_.clear();
    if (measure != Measure::nothing) statistics_ = PairStatistics{};
    if (measure == Measure::stress) start_stress(box);
    closest_squared_ = INFINITY;
    closest_ratio_squared_ = INFINITY;
    switch (measure) {
      case Measure::nothing: visit_pairs<Measure::nothing>(x, box, load); break;
      case Measure::statistics: visit_pairs<Measure::statistics>(x, box, load); break;
      case Measure::stress: visit_pairs<Measure::stress>(x, box, load); break;
    }
    if (!external_.empty())
      for (std::size_t i = 0; i < x.size(); ++i) load.template segment<3>(Dof * i) += external_[i];
    if (measure == Measure::stress && !monodisperse_) count_zeroed_coefficients();
    if (measure != Measure::nothing) {
      finish_statistics();
      check_overlap_rule(box);  // before the solve: the reason names the pair
    }
  }

  template <Measure M>
  void visit_pairs(const Positions& x, const LeesEdwardsBox& box, Vector& load) {
    if (monodisperse_)
      pair_loop<true, M>(x, box, load);
    else
      pair_loop<false, M>(x, box, load);
  }

  // The pair loop, compiled for each (equal radii, measure): what stays fixed during a pass is decided
  // before it, not per pair. It runs in chunks of the list, two passes each: the first finds every
  // pair's minimum image and squared distance and lists those in range without a data-dependent
  // branch, so the core overlaps successive pairs' dependency chains (the skin test mispredicted for
  // about a fifth of the pairs and serialised them); the second applies the laws to the pairs in range.
  // Every sum keeps its order, so the bits are those of one pass. On threads (threaded_pair_loop) the
  // chunks are evaluated in parallel and their results summed afterwards in this loop's order; the
  // steps that measure stress stay here (bench/README.md, "The pair pass on threads").
  template <bool EqualRadii, Measure M>
  void pair_loop(const Positions& x, const LeesEdwardsBox& box, Vector& load) {
    if constexpr (M != Measure::stress)
      if (pair_loops_in_parallel()) {
        threaded_pair_loop<EqualRadii, M>(x, box, load);
        return;
      }
    const std::vector<PairIndex>& pairs = neighbours_.pairs();
    int current = -1;  // the first particle of the pairs being visited
    Vec3 force_on_current = Vec3::Zero();
    for (std::size_t begin = 0; begin < pairs.size(); begin += pair_chunk) {
      const std::size_t end = std::min(pairs.size(), begin + pair_chunk);
      const int in_range = find_separations<EqualRadii>(pairs, begin, end, x, box, separations_, chunk_in_range_);
      if constexpr (M != Measure::nothing)
        for (std::size_t k = begin; k < end; ++k)
          record_closest<EqualRadii>(pairs[k], separations_[k - begin].distance_squared);
      int lubricated_in_chunk = 0;
      for (int c = 0; c < in_range; ++c) {
        const PairIndex& p = pairs[begin + chunk_in_range_[c]];
        if (p.i != current) {
          // The list is sorted by i: no pair touches i's load between its first pair and its last, so
          // its direct force is summed in a register, in the order the sum in memory had.
          if (current >= 0) load.template segment<3>(Dof * current) = force_on_current;
          current = p.i;
          force_on_current = load.template segment<3>(Dof * current);
        }
        apply_pair<EqualRadii, M>(p, separations_[chunk_in_range_[c]], box, force_on_current, load,
                                  lubricated_in_chunk);
      }
      lubricated_.insert(lubricated_.end(), chunk_lubricated_.begin(), chunk_lubricated_.begin() + lubricated_in_chunk);
    }
    if (current >= 0) load.template segment<3>(Dof * current) = force_on_current;
  }

  // Pass one over pairs [begin, end): separations and, in list order, the offsets of the pairs in
  // range; returns their count.
  template <bool EqualRadii>
  int find_separations(const std::vector<PairIndex>& pairs, std::size_t begin, std::size_t end, const Positions& x,
                       const LeesEdwardsBox& box, ChunkSeparations& separations, ChunkOffsets& in_range_offsets) const {
    int in_range = 0;
    for (std::size_t k = begin; k < end; ++k) {
      const PairIndex& p = pairs[k];
      const Vec3 r = box.minimum_image(x[p.j] - x[p.i]);
      const double distance_squared = r.squaredNorm();
      separations[k - begin] = {r, distance_squared};
      in_range_offsets[in_range] = static_cast<int>(k - begin);
      // Beyond range (or this pair's own reach): in the list's skin, only a candidate for the closest pair.
      const bool beyond = distance_squared > range_squared_ || (!EqualRadii && beyond_pair_reach(p, distance_squared));
      in_range += beyond ? 0 : 1;
    }
    return in_range;
  }

  // Pass two for one pair in range: the statistics, the direct forces (the first particle's into
  // force_on_first), and the chunk's lubricated pairs (chunk_lubricated_, counted without a branch:
  // the cutoff test is as unpredictable as the skin's).
  template <bool EqualRadii, Measure M>
  void apply_pair(const PairIndex& p, const PairSeparation& s, const LeesEdwardsBox& box, Vec3& force_on_first,
                  Vector& load, int& lubricated_in_chunk) {
    const double distance = std::sqrt(s.distance_squared);
    if (distance < 1e-9 * radius_) fail_coincident(p, box);
    const double contact = EqualRadii ? 2 * radius_ : contact_distance(p);
    if constexpr (M != Measure::nothing)
      record_overlap(distance, contact, statistics_.overlapping_pairs, statistics_.deepest_overlap);
    if (!direct_.empty()) {
      const Vec3 n = s.r / distance;
      auto add_law_virial = [&](std::size_t k, double law_magnitude) {
        direct_virial_[k] += s.r * (-law_magnitude * n).transpose();
      };
      const double magnitude = direct_magnitude<EqualRadii, M>(p, distance, statistics_.pairs_at_cap, add_law_virial);
      if (magnitude != 0) {
        const Vec3 force_on_1 = -magnitude * n;
        force_on_first += force_on_1;
        load.template segment<3>(Dof * p.j) -= force_on_1;
        if constexpr (M == Measure::stress) add_particle_virial(p.i, p.j, s.r * force_on_1.transpose());
      }
    }
    if (!lubrication_) return;
    chunk_lubricated_[lubricated_in_chunk] = {p.i, p.j, s.r, distance};
    lubricated_in_chunk += distance - contact <= case_.model.h_cut ? 1 : 0;
  }

  // ---- The pair loop on threads ----------------------------------------------------------------
  // Threads take chunks as they come (a thread that the machine holds back does not hold up the pass)
  // and keep, per listed pair, what the serial loop would add to the loads: its force on the first
  // particle, zero where none acts. Statistics are folded per chunk, lubricated pairs appended to the
  // thread's own list, each chunk's run of them noted. The sums then happen in the serial loop's
  // order: each particle's force gathered over its pairs in list order, lubricated pairs and
  // statistics in chunk order. Nothing depends on which thread took which chunk, so the bits are those
  // of pair_loop. Not for the steps that measure stress: the virials are single sums over all pairs in
  // list order, and kept per pair they made such a step slower on threads than in pair_loop.
  //
  // A chunk's statistics, folded over its pairs as record_closest and record_overlap fold them.
  struct PairChunkTally {
    // The serial fold replaces the closest pair whenever !(r^2 >= closest^2): after a NaN distance
    // every pair replaces it. Each chunk's fold starts as if after a NaN (its first pair is taken),
    // which is the serial result from any start when the chunk holds a NaN (saw_nan) and otherwise
    // the candidate to compare with what came before.
    double closest_squared = NAN;
    int closest = -1;  // listed pair index
    bool saw_nan = false;
    double closest_ratio_squared = INFINITY;  // mixed radii, a plain strict minimum
    int ratio_closest = -1;
    int overlapping_pairs = 0;
    double deepest_overlap = 0;
    int pairs_at_cap = 0;
    int coincident = -1;  // the first listed pair whose centres coincide (the serial loop throws there)
  };
  // Where a chunk's lubricated pairs are: `count` of them from `start` in thread `thread`'s list; in
  // lubricated_ from `offset`.
  struct ChunkLubricated {
    int thread = 0;
    std::size_t start = 0, count = 0, offset = 0;
  };

  template <bool EqualRadii, Measure M>
  void threaded_pair_loop(const Positions& x, const LeesEdwardsBox& box, Vector& load) {
    const std::vector<PairIndex>& pairs = neighbours_.pairs();
    const int particles = static_cast<int>(x.size());
    update_pair_incidence(pairs, particles);
    const bool forces = !direct_.empty();
    if (forces) resize_for_overwrite(pair_force_, pairs.size());
    const int chunks = static_cast<int>((pairs.size() + pair_chunk - 1) / pair_chunk);
    resize_for_overwrite(chunk_tallies_, chunks);
    resize_for_overwrite(chunk_lubricated_runs_, chunks);
    if (thread_lubricated_.size() < static_cast<std::size_t>(max_threads())) thread_lubricated_.resize(max_threads());
#pragma omp parallel
    {
      const int t = thread_index();
      std::vector<LubricatedPair>& lubricated = thread_lubricated_[t];
      lubricated.clear();
#pragma omp for schedule(dynamic, 4)
      for (int c = 0; c < chunks; ++c) {
        const std::size_t start = lubricated.size();
        chunk_tallies_[c] = evaluate_chunk<EqualRadii, M>(
            pairs, c * pair_chunk, std::min(pairs.size(), (c + 1) * pair_chunk), x, box, lubricated);
        chunk_lubricated_runs_[c] = {t, start, lubricated.size() - start, 0};
      }
#pragma omp single nowait
      {
        std::size_t total = 0;
        for (ChunkLubricated& run : chunk_lubricated_runs_) {
          run.offset = total;
          total += run.count;
        }
        resize_for_overwrite(lubricated_, total);
      }
      if (forces) {
#pragma omp for schedule(dynamic, 256) nowait
        for (int i = 0; i < particles; ++i) gather_pair_force(i, load);
      }
#pragma omp barrier
#pragma omp for schedule(dynamic, 16)
      for (int c = 0; c < chunks; ++c) {
        const ChunkLubricated& run = chunk_lubricated_runs_[c];
        const auto source = thread_lubricated_[run.thread].begin() + run.start;
        std::copy(source, source + run.count, lubricated_.begin() + run.offset);
      }
    }
    for (int c = 0; c < chunks; ++c)
      if (chunk_tallies_[c].coincident >= 0) fail_coincident(pairs[chunk_tallies_[c].coincident], box);
    if constexpr (M != Measure::nothing)
      for (int c = 0; c < chunks; ++c) add_chunk_statistics<EqualRadii>(chunk_tallies_[c], pairs);
  }

  // One chunk on a thread: the two passes of pair_loop, each pair's results kept by its list index.
  // Flattened so that the laws' formulas are inlined as in pair_loop (left to itself GCC calls LJ).
  template <bool EqualRadii, Measure M>
  [[gnu::flatten]] PairChunkTally evaluate_chunk(const std::vector<PairIndex>& pairs, std::size_t begin,
                                                 std::size_t end, const Positions& x, const LeesEdwardsBox& box,
                                                 std::vector<LubricatedPair>& lubricated) {
    PairChunkTally tally;
    ChunkSeparations separations;
    ChunkOffsets in_range_offsets;
    std::array<LubricatedPair, pair_chunk> chunk_lubricated;
    const int in_range = find_separations<EqualRadii>(pairs, begin, end, x, box, separations, in_range_offsets);
    if constexpr (M != Measure::nothing)
      for (std::size_t k = begin; k < end; ++k)
        tally_closest<EqualRadii>(tally, pairs[k], static_cast<int>(k), separations[k - begin].distance_squared);
    const bool forces = !direct_.empty();
    // Pairs where no force acts add +0: the loads start at +0, and a sum that starts at +0 is never -0,
    // so adding +0 leaves its bits alone.
    if (forces) std::fill(pair_force_.begin() + begin, pair_force_.begin() + end, Vec3::Zero());
    int lubricated_in_chunk = 0;
    for (int c = 0; c < in_range; ++c) {
      const std::size_t k = begin + in_range_offsets[c];
      const PairIndex& p = pairs[k];
      const PairSeparation& s = separations[in_range_offsets[c]];
      const double distance = std::sqrt(s.distance_squared);
      if (distance < 1e-9 * radius_) {
        if (tally.coincident < 0) tally.coincident = static_cast<int>(k);
        continue;
      }
      const double contact = EqualRadii ? 2 * radius_ : contact_distance(p);
      if constexpr (M != Measure::nothing)
        record_overlap(distance, contact, tally.overlapping_pairs, tally.deepest_overlap);
      if (forces) {
        const Vec3 n = s.r / distance;
        const double magnitude =
            direct_magnitude<EqualRadii, M>(p, distance, tally.pairs_at_cap, [](std::size_t, double) {});
        if (magnitude != 0) pair_force_[k] = -magnitude * n;
      }
      if (!lubrication_) continue;
      chunk_lubricated[lubricated_in_chunk] = {p.i, p.j, s.r, distance};
      lubricated_in_chunk += distance - contact <= case_.model.h_cut ? 1 : 0;
    }
    lubricated.insert(lubricated.end(), chunk_lubricated.begin(), chunk_lubricated.begin() + lubricated_in_chunk);
    return tally;
  }

  // record_closest for a chunk (PairChunkTally).
  template <bool EqualRadii>
  void tally_closest(PairChunkTally& tally, const PairIndex& p, int k, double distance_squared) const {
    if constexpr (!EqualRadii) {
      const double contact = contact_distance(p);
      const double ratio_squared = distance_squared / (contact * contact);
      if (ratio_squared < tally.closest_ratio_squared) {
        tally.closest_ratio_squared = ratio_squared;
        tally.ratio_closest = k;
      }
    }
    tally.saw_nan = tally.saw_nan || std::isnan(distance_squared);
    if (distance_squared >= tally.closest_squared) return;
    tally.closest_squared = distance_squared;
    tally.closest = k;
  }

  // A chunk's statistics into statistics_, chunks in list order: the serial folds' results.
  template <bool EqualRadii>
  void add_chunk_statistics(const PairChunkTally& tally, const std::vector<PairIndex>& pairs) {
    if (tally.closest >= 0 && (tally.saw_nan || !(tally.closest_squared >= closest_squared_))) {
      closest_squared_ = tally.closest_squared;
      statistics_.min_centre_distance = std::sqrt(tally.closest_squared);
      statistics_.closest_i = pairs[tally.closest].i;
      statistics_.closest_j = pairs[tally.closest].j;
    }
    if (!EqualRadii && tally.ratio_closest >= 0 && tally.closest_ratio_squared < closest_ratio_squared_) {
      closest_ratio_squared_ = tally.closest_ratio_squared;
      statistics_.min_contact_ratio = std::sqrt(tally.closest_ratio_squared);
      statistics_.contact_closest_i = pairs[tally.ratio_closest].i;
      statistics_.contact_closest_j = pairs[tally.ratio_closest].j;
    }
    statistics_.overlapping_pairs += tally.overlapping_pairs;
    statistics_.deepest_overlap = std::max(statistics_.deepest_overlap, tally.deepest_overlap);
    statistics_.pairs_at_cap += tally.pairs_at_cap;
  }

  // Particle i's direct force over its pairs in the serial loop's order: the list is sorted by i with
  // i < j, so first the pairs where i is second (in list order), then i's own run, which the serial
  // loop sums in a register starting from the load in memory.
  void gather_pair_force(int i, Vector& load) const {
    const int* second = pairs_as_second_.data();
    Vec3 force = load.template segment<3>(Dof * i);
    for (int s = second_start_[i]; s < second_start_[i + 1]; ++s) force -= pair_force_[second[s]];
    for (int k = run_start_[i]; k < run_start_[i + 1]; ++k) force += pair_force_[k];
    load.template segment<3>(Dof * i) = force;
  }

  // Where each particle's terms lie in the list (gather_pair_force): its run [run_start_[i],
  // run_start_[i + 1]) and the pairs where it is second, in list order. Rebuilt with the list.
  void update_pair_incidence(const std::vector<PairIndex>& pairs, int particles) {
    if (incidence_rebuild_ == neighbours_.rebuild_count() && incidence_pairs_ == pairs.size() &&
        run_start_.size() == static_cast<std::size_t>(particles) + 1)
      return;
    run_start_.assign(particles + 1, 0);
    second_start_.assign(particles + 1, 0);
    int previous_i = 0;
    for (const PairIndex& p : pairs) {
      if (p.i < previous_i || p.j <= p.i)
        throw std::logic_error("dynamics: the neighbour list is not sorted by i with i < j");
      previous_i = p.i;
      ++run_start_[p.i + 1];
      ++second_start_[p.j + 1];
    }
    for (int i = 0; i < particles; ++i) {
      run_start_[i + 1] += run_start_[i];
      second_start_[i + 1] += second_start_[i];
    }
    resize_for_overwrite(pairs_as_second_, pairs.size());
    std::vector<int> cursor(second_start_.begin(), second_start_.end() - 1);
    for (std::size_t k = 0; k < pairs.size(); ++k) pairs_as_second_[cursor[pairs[k].j]++] = static_cast<int>(k);
    incidence_rebuild_ = neighbours_.rebuild_count();
    incidence_pairs_ = pairs.size();
  }

  void start_stress(const LeesEdwardsBox& box) {
    particle_virial_.assign(state_.positions.size(), Mat3::Zero());
    direct_virial_.assign(direct_.size(), Mat3::Zero());
    stress_ = StressParts{};
    if (monodisperse_) {
      stress_.stresslet = reference_stresslet() * strain_rate_ * static_cast<double>(state_.positions.size()) /
                          box_volume(box);
      return;
    }
    double stresslet_sum = 0;
    for (const FarFieldCoefficients& f : far_field_) stresslet_sum += f.stresslet;
    stress_.stresslet = stresslet_sum * strain_rate_ / box_volume(box);
  }

  double reference_stresslet() const { return far_field_.empty() ? 0.0 : far_field_.front().stresslet; }

  // With mixed radii a pair of small particles can lie beyond its own near-field validity inside
  // h_cut (physics.md 4 refuses such an h_cut at equal radii): each coefficient that would be <= 0 is
  // zero there, leaving the pair to the far field (docs/polydispersity-laws.md).
  LubricationCoefficients coefficients_of(const LubricatedPair& pair) const {
    LubricationCoefficients k = unclamped_coefficients_of(pair);
    if (!monodisperse_) {
      k.squeeze = std::max(k.squeeze, 0.0);
      k.slide = std::max(k.slide, 0.0);
      k.pump = std::max(k.pump, 0.0);
      k.twist = std::max(k.twist, 0.0);
    }
    return k;
  }

  LubricationCoefficients unclamped_coefficients_of(const LubricatedPair& pair) const {
    const double a_1 = radii_[pair.i], a_2 = radii_[pair.j];
    const double gap = floored_gap(pair.distance, a_1, a_2, case_.model.h_min, gap_floor_);
    return lubrication_->coefficients(PairGeometry{pair.distance, gap, a_1, a_2});
  }

  // The diagnostic of the clamp above, on the steps that measure stress (the sampled ones): how many
  // lubricated pairs have at least one coefficient set to zero. Always 0 at equal radii.
  void count_zeroed_coefficients() {
    int count = 0;
    for (const LubricatedPair& pair : lubricated_) {
      const LubricationCoefficients k = unclamped_coefficients_of(pair);
      if (k.squeeze < 0 || k.slide < 0 || k.pump < 0 || k.twist < 0) ++count;
    }
    statistics_.pairs_with_zeroed_coefficient = count;
  }

  PairResistanceBlocks<Dof> resistance_of(const LubricatedPair& pair) const {
    return pair_resistance_blocks<Dof>(coefficients_of(pair), pair.r / pair.distance, strain_rate_);
  }

  // Coincident centres have no line of centres: no pair force is defined.
  [[noreturn]] void fail_coincident(const PairIndex& p, const LeesEdwardsBox& box) const {
    throw SimulationFailure("particles " + std::to_string(p.i) + " and " + std::to_string(p.j) +
                            " coincide (centre distance below 1e-9 a) at step " + std::to_string(state_.step) +
                            ", strain " + format_number(box.strain()));
  }

  double contact_distance(const PairIndex& p) const { return radii_[p.i] + radii_[p.j]; }

  double box_volume(const LeesEdwardsBox& box) const {
    return box.periodic() ? box.volume() : 1.0;  // open scenes report no bulk stress
  }

  // The pair closest by centre distance and, with mixed radii, the one closest to contact by
  // r / (a_i + a_j) (squared, without a square root for the skin's pairs).
  template <bool EqualRadii>
  void record_closest(const PairIndex& p, double distance_squared) {
    if constexpr (!EqualRadii) {
      const double contact = contact_distance(p);
      const double ratio_squared = distance_squared / (contact * contact);
      if (ratio_squared < closest_ratio_squared_) {
        closest_ratio_squared_ = ratio_squared;
        statistics_.min_contact_ratio = std::sqrt(ratio_squared);
        statistics_.contact_closest_i = p.i;
        statistics_.contact_closest_j = p.j;
      }
    }
    if (distance_squared >= closest_squared_) return;
    closest_squared_ = distance_squared;
    statistics_.min_centre_distance = std::sqrt(distance_squared);
    statistics_.closest_i = p.i;
    statistics_.closest_j = p.j;
  }

  // At equal radii the pair closest to contact is the closest pair.
  void finish_statistics() {
    if (!monodisperse_) return;
    statistics_.min_contact_ratio = statistics_.min_centre_distance / (2 * radius_);
    statistics_.contact_closest_i = statistics_.closest_i;
    statistics_.contact_closest_j = statistics_.closest_j;
  }

  static void record_overlap(double distance, double contact, int& overlapping_pairs, double& deepest_overlap) {
    if (distance < contact) {
      ++overlapping_pairs;
      deepest_overlap = std::max(deepest_overlap, contact - distance);
    }
  }

  // Mixed radii: the list reaches the largest pair, most pairs are smaller. No law acts beyond the
  // largest of the laws' affine reaches at this pair's contact distance (nor the overlap rule, which
  // needs only pairs below contact).
  bool beyond_pair_reach(const PairIndex& p, double distance_squared) const {
    const double reach = pair_reach(contact_distance(p));
    return distance_squared > reach * reach;
  }

  // The largest of the laws' affine reaches at a pair's contact distance, and the contact itself.
  double pair_reach(double contact) const {
    double reach = contact;
    for (const DirectLawReach& k : pair_reach_) reach = std::max(reach, k.at(contact));
    return reach * (1 + reach_margin);  // a cull: each law still applies its own cutoff
  }

  // All laws' forces on the pair, summed along n before the one load update per pair (the LJ range
  // gives bubbles about 27 pairs per particle). One visit of the case's law set per pair: every
  // compiled-in law's formula is inlined (direct_force.hpp), in registry order. When measuring stress
  // each acting law's magnitude goes to on_law(law index, magnitude), for its virial.
  template <bool EqualRadii, Measure M, class OnLaw>
  double direct_magnitude(const PairIndex& p, double distance, int& pairs_at_cap, OnLaw&& on_law) const {
    double magnitude_sum = 0;
    const double a_1 = EqualRadii ? radius_ : radii_[p.i], a_2 = EqualRadii ? radius_ : radii_[p.j];
    direct_.for_each([&](const auto& law, std::size_t k) {
      if (distance >= law_cutoff<EqualRadii>(k, a_1, a_2)) return;
      const double magnitude = law.normal_force(distance, a_1, a_2);
      magnitude_sum += magnitude;
      if constexpr (M == Measure::stress) on_law(k, magnitude);
      if constexpr (M != Measure::nothing)
        if (law.at_cap(distance, a_1, a_2)) ++pairs_at_cap;
    });
    return magnitude_sum;
  }

  // Where law k stops acting on a pair of radii a_1, a_2.
  template <bool EqualRadii>
  double law_cutoff(std::size_t k, double a_1, double a_2) const {
    return EqualRadii ? direct_cutoff_[k] : direct_reach_[k].at(a_1 + a_2) * (1 + reach_margin);
  }

  // Half of a pair's virial r (x) f_12 to each of its particles (per-particle stress, physics.md 7).
  void add_particle_virial(int i, int j, const Mat3& virial) {
    particle_virial_[i] += 0.5 * virial;
    particle_virial_[j] += 0.5 * virial;
  }

  bool pair_loops_in_parallel() const {
    return runs_parallel(static_cast<int>(state_.positions.size()));
  }

  // Adds a pair's pieces where they belong: its self pieces into the two diagonal blocks, its drive
  // into the load, its coupling into the block the matrix stores. Each entry gets one addition per
  // pair, so the sums are those of adding whole blocks.
  struct InPlaceSink {
    using Block = Eigen::Matrix<double, Dof, Dof>;
    Block& diagonal_1;
    Block& diagonal_2;
    Eigen::VectorBlock<Vector, Dof> load_1, load_2;
    Block coupling_block;
    void self(int body, int row, int col, const Mat3& piece) {
      (body == 0 ? diagonal_1 : diagonal_2).template block<3, 3>(3 * row, 3 * col) += piece;
    }
    void coupling(int row, int col, const Mat3& piece) { coupling_block.template block<3, 3>(3 * row, 3 * col) = piece; }
    void drive(const Eigen::Matrix<double, 2 * Dof, 1>& drive) {
      load_1 += drive.template head<Dof>();
      load_2 += drive.template tail<Dof>();
    }
  };

  // Pair k's resistance into the matrix and its drive into the load. Called in pair order: the
  // diagonal and load sums have a fixed order.
  void add_pair_resistance_in_place(int k, Vector& load) {
    const LubricatedPair& pair = lubricated_[k];
    InPlaceSink sink{matrix_.diagonal(pair.i), matrix_.diagonal(pair.j), load.template segment<Dof>(Dof * pair.i),
                     load.template segment<Dof>(Dof * pair.j), typename InPlaceSink::Block()};
    visit_pair_resistance<Dof>(coefficients_of(pair), pair.r / pair.distance, strain_rate_, sink);
    matrix_.set_pair_block(k, sink.coupling_block);
  }

  // add_pair_resistance for all pairs at once, each row gathering its own sums (in the same order).
  void gather_pair_resistance(Vector& load) {
    for_each_chunk(matrix_.block_rows(), 256, [&](int, int begin, int end) {
      for (int i = begin; i < end; ++i) {
        auto& diagonal = matrix_.diagonal(i);
        auto load_i = load.template segment<Dof>(Dof * i);
        matrix_.for_each_pair_of_row(i, [&](int k, bool first) {
          const PairSelfTerms& block = pair_blocks_[k];
          diagonal += first ? block.self_1 : block.self_2;
          load_i += first ? block.drive.template head<Dof>() : block.drive.template tail<Dof>();
        });
      }
    });
  }

  // R_lub + R_iso into matrix_, and each lubricated pair's drive into the load (implicit integrators).
  // On one thread each pair's blocks go straight into place; in parallel they are computed first and
  // gathered per row in the same order, so the bits do not depend on the thread count.
  void assemble_resistance(Vector& load) {
    const int n = static_cast<int>(state_.positions.size());
    matrix_.set_pattern(n, lubricated_);
    const int count = static_cast<int>(lubricated_.size());
    if (pair_loops_in_parallel()) {
      resize_for_overwrite(pair_blocks_, count);
#pragma omp parallel for schedule(static)
      for (int k = 0; k < count; ++k) {
        const PairResistanceBlocks<Dof> block = resistance_of(lubricated_[k]);
        matrix_.set_pair_block(k, block.coupling);
        pair_blocks_[k] = {block.self_1, block.self_2, block.drive};
      }
      gather_pair_resistance(load);
    } else {
      for (int k = 0; k < count; ++k) add_pair_resistance_in_place(k, load);
    }
    for (int i = 0; i < n; ++i) {
      auto& block = matrix_.diagonal(i);
      block.template topLeftCorner<3, 3>() += far_field_[i].drag * Mat3::Identity();
      if constexpr (Dof == 6) block.template bottomRightCorner<3, 3>() += far_field_[i].spin * Mat3::Identity();
    }
  }

  // The explicit integrator needs only the forces at the current velocities: drive - R X' pair by
  // pair from the Rayleigh form, without blocks or matrix. Pairs are evaluated in parallel, summed
  // serially.
  void add_resistance_forces(Vector& force, Measure measure) {
    const Vector& velocity = solution_;  // X' at the step, packed as the solver's unknowns
    const int count = static_cast<int>(lubricated_.size());
    pair_forces_.resize(count);
    squeeze_stiffness_.resize(count);
#pragma omp parallel for schedule(static) if (pair_loops_in_parallel())
    for (int k = 0; k < count; ++k) {
      const LubricatedPair& pair = lubricated_[k];
      const LubricationCoefficients coefficients = coefficients_of(pair);
      Eigen::Matrix<double, 2 * Dof, 1> pair_velocity;
      pair_velocity << velocity.template segment<Dof>(Dof * pair.i), velocity.template segment<Dof>(Dof * pair.j);
      pair_forces_[k] = pair_force<Dof>(coefficients, pair.r / pair.distance, strain_rate_, pair_velocity);
      squeeze_stiffness_[k] = monodisperse_ ? squeeze_mode_stiffness(coefficients) : squeeze_mode_rate(pair, coefficients);
    }
    for (int k = 0; k < count; ++k) {  // serial: a fixed summation order
      const LubricatedPair& pair = lubricated_[k];
      force.template segment<Dof>(Dof * pair.i) += pair_forces_[k].template head<Dof>();
      force.template segment<Dof>(Dof * pair.j) += pair_forces_[k].template tail<Dof>();
      if (measure == Measure::stress) add_lubrication_virial(pair, pair_forces_[k].template head<3>());
    }
    for (std::size_t i = 0; i < state_.positions.size(); ++i) {
      force.template segment<3>(Dof * i) -= far_field_[i].drag * velocity.template segment<3>(Dof * i);
      if constexpr (Dof == 6)
        force.template segment<3>(Dof * i + 3) -= far_field_[i].spin * velocity.template segment<3>(Dof * i + 3);
    }
  }

  void check_finite_forces(const Vector& force) const {
    if (force.allFinite()) return;
    Eigen::Index first = 0;
    while (std::isfinite(force(first))) ++first;
    throw SimulationFailure("non-finite force on particle " + std::to_string(first / Dof) + " at step " +
                            std::to_string(state_.step) + ", strain " + format_number(box_.strain()));
  }

  // Rayleigh quotient of the pair's resistance for the squeeze mode v = (n, 0, -n, 0) / sqrt 2, a
  // lower bound on the largest eigenvalue of R: with the far-field drag added, k dt > 2 m makes velocity
  // Verlet's drag step v <- (1 - k dt / m) v grow without bound (docs/stability.md). Only the squeeze
  // term moves along n: v^T R v = a_sq (n.n + n.n)^2 / 2 = 2 a_sq.
  static double squeeze_mode_stiffness(const LubricationCoefficients& c) { return 2.0 * c.squeeze; }

  // Mixed radii (masses m_i, m_j, drags R_i, R_j): the same bound as a rate, the Rayleigh quotient of
  // M^-1 R for the squeeze mode v = (n / m_i, -n / m_j), a_sq (1/m_i + 1/m_j) + (R_i/m_i^2 + R_j/m_j^2) /
  // (1/m_i + 1/m_j); velocity Verlet needs dt times it below 2. Equal masses: (2 a_sq + R0) / m.
  double squeeze_mode_rate(const LubricatedPair& pair, const LubricationCoefficients& c) const {
    const double inv_1 = 1.0 / masses_[pair.i], inv_2 = 1.0 / masses_[pair.j];
    const double drag = far_field_[pair.i].drag * inv_1 * inv_1 + far_field_[pair.j].drag * inv_2 * inv_2;
    return c.squeeze * (inv_1 + inv_2) + drag / (inv_1 + inv_2);
  }

  // Fails when the explicit step is certainly unstable, naming the pair, before the run blows up into
  // a symptom (overlaps, coincident or non-finite positions).
  void check_explicit_stability(double dt, double mass) const {
    if (squeeze_stiffness_.empty()) return;
    const auto stiffest = std::max_element(squeeze_stiffness_.begin(), squeeze_stiffness_.end());
    // The time-step limit 2 m / k of the stiffest pair (monodisperse: its stiffness k per common mass).
    const double limit = monodisperse_ ? 2 * mass / (*stiffest + reference_drag()) : 2 / *stiffest;
    if (monodisperse_ ? dt * (*stiffest + reference_drag()) < 2 * mass : dt < limit) return;
    const LubricatedPair& pair = lubricated_[stiffest - squeeze_stiffness_.begin()];
    const double gap = pair.distance - radii_[pair.i] - radii_[pair.j];
    throw SimulationFailure("inertial step unstable at step " + std::to_string(state_.step) + ", strain " +
                            format_number(box_.strain()) + ": run.dt " + format_number(dt) +
                            " exceeds the limit 2 m / k = " + format_number(limit, 3) +
                            " of the squeeze mode of particles " + std::to_string(pair.i) + " and " +
                            std::to_string(pair.j) + " (gap " + format_number(gap / radius_, 3) +
                            " a); reduce run.dt or raise model.h_min");
  }

  void add_lubrication_virial(const LubricatedPair& pair, const Vec3& force_on_1) {
    const Mat3 virial = pair.r * force_on_1.transpose();
    stress_.lubrication += virial;
    add_particle_virial(pair.i, pair.j, virial);
  }

  // Force on 1 from each lubricated pair at the solved X': f_12 = drive_1 - M11 X1 - M12 X2. The
  // blocks are evaluated again (only sampled steps measure stress) rather than kept for every step.
  void measure_lubrication_stress(const LeesEdwardsBox& box) {
    for (const LubricatedPair& pair : lubricated_) {
      const PairResistanceBlocks<Dof> block = resistance_of(pair);
      const Eigen::Matrix<double, Dof, 1> f1 = block.drive.template head<Dof>() -
                                                block.self_1 * solution_.template segment<Dof>(Dof * pair.i) -
                                                block.coupling * solution_.template segment<Dof>(Dof * pair.j);
      add_lubrication_virial(pair, f1.template head<3>());
    }
    finish_stress(box);
  }

  void finish_stress(const LeesEdwardsBox& box) {
    const double volume = box_volume(box);
    stress_.lubrication /= volume;
    for (std::size_t k = 0; k < direct_.size(); ++k) stress_.direct[direct_.names()[k]] = direct_virial_[k] / volume;
  }

  // With mixed radii the limit of each pair is max_overlap_distance (a_i + a_j) / (2a).
  void check_overlap_rule(const LeesEdwardsBox& box) const {
    const double limit = case_.run.max_overlap_distance;
    if (limit <= 0) return;
    if (monodisperse_) {
      if (statistics_.min_centre_distance >= limit) return;
      throw SimulationFailure("centre distance " + format_number(statistics_.min_centre_distance / (2 * radius_), 3) +
                              " d between particles " + std::to_string(statistics_.closest_i) + " and " +
                              std::to_string(statistics_.closest_j) + " at strain " + format_number(box.strain(), 3) +
                              " (limit run.max_overlap_distance = " + format_number(limit / (2 * radius_), 3) + " d)");
    }
    const double limit_ratio = limit / (2 * radius_);
    if (statistics_.min_contact_ratio >= limit_ratio) return;
    const int i = statistics_.contact_closest_i, j = statistics_.contact_closest_j;
    throw SimulationFailure("centre distance " + format_number(statistics_.min_contact_ratio, 3) +
                            " (a_i + a_j) between particles " + std::to_string(i) + " and " + std::to_string(j) +
                            " (radii " + format_number(radii_[i]) + ", " + format_number(radii_[j]) + ") at strain " +
                            format_number(box.strain(), 3) + " (limit run.max_overlap_distance = " +
                            format_number(limit_ratio, 3) + " d, scaled by (a_i + a_j) / 2a for each pair)");
  }

  // Explicit velocity Verlet with inertia and no solve (physics.md 3, `inertial`).
  SolveReport step_inertial(double dt, Measure measure);

  double reference_drag() const { return far_field_.empty() ? 0.0 : far_field_.front().drag; }

  Case case_;
  LeesEdwardsBox box_;
  double radius_;               // the reference radius (particles.radius): lengths scale with it
  std::vector<double> radii_;   // per particle
  bool monodisperse_;           // every radius is radius_: the one-radius formulas, bit for bit
  double largest_radius_;
  double viscosity_;
  std::unique_ptr<LubricationModel> lubrication_;
  GapFloor gap_floor_;                 // model.gap_floor, read once
  DirectForceSet direct_;              // the case's direct force laws, visited once per pair
  std::vector<double> direct_cutoff_;  // per law, read once per pair
  std::vector<DirectLawReach> direct_reach_;  // per law: its cutoff at a pair's contact distance
  std::vector<DirectLawReach> pair_reach_;    // every law's and the lubrication's (mixed radii)
  double range_squared_ = 0;           // beyond it no force acts: the pair is only in the list's skin
  double closest_squared_ = INFINITY;  // this evaluation's closest pair, squared
  double closest_ratio_squared_ = INFINITY;  // its smallest (r / (a_i + a_j))^2, mixed radii
  std::vector<FarFieldCoefficients> far_field_;  // per particle, from its own radius
  NeighbourList neighbours_;
  std::vector<double> masses_;                   // `inertial` with mixed radii, per particle
  Mat3 strain_rate_;
  DynamicsState state_;
  Positions displacement_since_build_;
  std::vector<Vec3> external_;
  std::vector<LubricatedPair> lubricated_;
  // The serial pair loop's chunk: its pairs' separations and the offsets of those in range (pair_loop).
  ChunkSeparations separations_;
  ChunkOffsets chunk_in_range_;
  std::array<LubricatedPair, pair_chunk> chunk_lubricated_;
  // The pair loop on threads (threaded_pair_loop): per listed pair its force on the first particle; per
  // chunk its tally and where its lubricated pairs are; per thread its lubricated pairs; where each
  // particle's terms lie in the list.
  std::vector<Vec3> pair_force_;
  std::vector<PairChunkTally> chunk_tallies_;
  std::vector<ChunkLubricated> chunk_lubricated_runs_;
  std::vector<std::vector<LubricatedPair>> thread_lubricated_;
  std::vector<int> run_start_, second_start_, pairs_as_second_;
  std::int64_t incidence_rebuild_ = -1;
  std::size_t incidence_pairs_ = 0;
  std::vector<SolveReport> step_solves_;
  // Scratch reused every step (fresh allocations of these sizes are page-faulted in each time).
  Positions velocity_, half_positions_, half_wrapped_;
  Vector start_solution_, force_;
  // Implicit integrators in parallel, per pair: what the row gather adds (the coupling block is already
  // in the matrix; keeping it here too cost 288 B per sphere pair).
  struct PairSelfTerms {
    Eigen::Matrix<double, Dof, Dof> self_1, self_2;
    Eigen::Matrix<double, 2 * Dof, 1> drive;
  };
  std::vector<PairSelfTerms> pair_blocks_;
  std::vector<Eigen::Matrix<double, 2 * Dof, 1>> pair_forces_;  // `inertial`, per lubricated pair
  std::vector<double> squeeze_stiffness_;                      // `inertial`, per lubricated pair
  Vector load_;
  BlockSparseMatrix<Dof> matrix_;
  ConjugateGradient<Dof> solver_;
  enum class Predictor { previous, latest, linear };
  Predictor predictor_ = Predictor::previous;
  std::vector<Vector> solve_history_;  // newest first (solver.predictor other than previous)
  Vector solution_;
  Vector inertial_acceleration_;
  StressParts stress_;
  PairStatistics statistics_;
  std::vector<Mat3> particle_virial_;  // per particle: half of each of its pairs' virials
  std::vector<Mat3> direct_virial_;    // per direct law, summed over pairs
};

template <int Dof>
SolveReport DynamicsImpl<Dof>::step_inertial(double dt, Measure measure) {
  // Forces at (x, U') with U' the current disturbance velocities: F = b - R X'.
  // One mass and moment of inertia when monodisperse, else each particle's own.
  const double mass = case_.run.density * sphere_volume(radius_);
  const double moment = 0.4 * mass * radius_ * radius_;
  if (!monodisperse_ && masses_.size() != radii_.size()) {
    masses_.resize(radii_.size());
    for (std::size_t i = 0; i < radii_.size(); ++i) masses_[i] = case_.run.density * sphere_volume(radii_[i]);
  }
  // Into force_, then swapped into inertial_acceleration_: no allocation per step.
  auto update_acceleration = [&](Measure level) {
    update_neighbours(state_.positions, box_);
    Vector& force = force_;
    force.setZero(Dof * state_.positions.size());
    collect_pairs(state_.positions, box_, force, level);
    solution_.resize(force.size());
    for (std::size_t i = 0; i < state_.positions.size(); ++i) {
      solution_.template segment<3>(Dof * i) = state_.velocities[i];
      if constexpr (Dof == 6) solution_.template segment<3>(Dof * i + 3) = state_.spins[i];
    }
    add_resistance_forces(force, level);
    check_explicit_stability(dt, mass);
    check_finite_forces(force);
    if (level == Measure::stress) finish_stress(box_);
    // Disturbance velocity changes also because the particle samples u_inf at a moving y.
    for (std::size_t i = 0; i < state_.positions.size(); ++i) {
      const double m = monodisperse_ ? mass : masses_[i];
      force.template segment<3>(Dof * i) /= m;
      force(Dof * i) -= box_.shear_rate() * state_.velocities[i].y();
      if constexpr (Dof == 6)
        force.template segment<3>(Dof * i + 3) /= monodisperse_ ? moment : 0.4 * m * radii_[i] * radii_[i];
    }
    inertial_acceleration_.swap(force);
  };
  if (inertial_acceleration_.size() == 0) update_acceleration(Measure::nothing);
  // Half kick, drift, force at the new positions, half kick.
  half_kick(dt);
  velocity_.resize(state_.positions.size());
  for (std::size_t i = 0; i < velocity_.size(); ++i)
    velocity_[i] = state_.velocities[i] + Vec3(box_.shear_rate() * state_.positions[i].y(), 0, 0);
  advance_positions(velocity_, dt);
  update_acceleration(measure);
  half_kick(dt);
  SolveReport report;
  report.converged = true;
  return report;
}

}  // namespace

Dynamics::Dynamics(const Case& c, const LeesEdwardsBox& box, Positions positions, std::vector<double> radii) {
  const bool spins = c.particles.kind == ParticleKind::sphere;
  if (spins)
    impl_ = std::make_unique<DynamicsImpl<6>>(c, box, std::move(positions), std::move(radii));
  else
    impl_ = std::make_unique<DynamicsImpl<3>>(c, box, std::move(positions), std::move(radii));
}
Dynamics::~Dynamics() = default;
Dynamics::Dynamics(Dynamics&&) noexcept = default;
Dynamics& Dynamics::operator=(Dynamics&&) noexcept = default;

void Dynamics::set_external_forces(std::vector<Vec3> forces) { impl_->set_external_forces(std::move(forces)); }
SolveReport Dynamics::step(bool measure_stress) { return impl_->step(measure_stress); }
const std::vector<SolveReport>& Dynamics::step_solves() const { return impl_->step_solves(); }
const Positions& Dynamics::positions() const { return impl_->positions(); }
const Positions& Dynamics::velocities() const { return impl_->velocities(); }
const Positions& Dynamics::spins() const { return impl_->spins(); }
const std::vector<double>& Dynamics::radii() const { return impl_->radii(); }
const LeesEdwardsBox& Dynamics::box() const { return impl_->box(); }
std::int64_t Dynamics::step_count() const { return impl_->step_count(); }
double Dynamics::time() const { return impl_->time(); }
const StressParts& Dynamics::stress() const { return impl_->stress(); }
const PairStatistics& Dynamics::pair_statistics() const { return impl_->pair_statistics(); }
const std::vector<Eigen::Vector3i>& Dynamics::images() const { return impl_->images(); }
const std::vector<double>& Dynamics::lees_edwards_shift() const { return impl_->lees_edwards_shift(); }
std::int64_t Dynamics::neighbour_rebuilds() const { return impl_->neighbour_rebuilds(); }
Json Dynamics::active_terms() const { return impl_->active_terms(); }
std::vector<Mat3> Dynamics::particle_stress() const { return impl_->particle_stress(); }
DynamicsState Dynamics::state() const { return impl_->state(); }
void Dynamics::restore(const DynamicsState& state) { impl_->restore(state); }

}  // namespace froth
