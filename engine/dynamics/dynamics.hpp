#pragma once
// One FLD suspension in time: the state (positions, disturbance velocities and spins, the box), the
// assembly of (R_iso + R_lub) X' = F_drive + F_direct + F_external over the pair list, its solution,
// the particle stress of physics.md 7, and the integrators of physics.md 3. Scenes own a Dynamics and
// decide what to measure; this class knows nothing of scenes or files.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/case/case.hpp"
#include "engine/core/vec.hpp"
#include "engine/dynamics/conjugate_gradient.hpp"
#include "engine/geometry/box.hpp"

namespace froth {

// Pair statistics over the current neighbour list (physics.md 7 validity). With mixed radii the pair
// closest by centre distance need not be the one closest to contact: the failure rule compares each
// pair's r / (a_i + a_j) with run.max_overlap_distance / (2a) (docs/polydispersity-laws.md).
struct PairStatistics {
  double min_centre_distance = INFINITY;  // smallest r
  int closest_i = -1;
  int closest_j = -1;
  double min_contact_ratio = INFINITY;    // smallest r / (a_i + a_j) (= min_centre_distance / 2a at equal radii)
  int contact_closest_i = -1;
  int contact_closest_j = -1;
  int overlapping_pairs = 0;  // r < a_i + a_j
  double deepest_overlap = 0; // max (a_i + a_j - r) over overlapping pairs, >= 0
  int pairs_at_cap = 0;       // direct-force laws at their cap (elastic deflection)
  // Mixed radii, on the steps that measure stress: lubricated pairs with a coefficient that would be
  // <= 0 and was set to 0 (docs/polydispersity-laws.md). Always 0 at equal radii.
  int pairs_with_zeroed_coefficient = 0;
};

// Particle stress tensor split by origin (each Sigma, before dividing by mu gdot).
struct StressParts {
  Mat3 stresslet = Mat3::Zero();
  Mat3 lubrication = Mat3::Zero();
  std::map<std::string, Mat3> direct;  // by law name: lj, elastic, repulsion
  Mat3 total() const;
};

// Everything needed to continue a run exactly (the checkpoint's content, less files and statistics).
struct DynamicsState {
  Positions positions, velocities, spins;
  std::vector<Eigen::Vector3i> images;
  std::vector<double> lees_edwards_shift;
  double time = 0;
  double strain = 0;
  std::int64_t step = 0;
  Eigen::VectorXd warm_start;
  // The last solves' solutions, newest first, for a warm-start predictor other than `previous`
  // (solver.predictor); empty with `previous`.
  std::vector<Eigen::VectorXd> solve_history;
  Eigen::VectorXd integrator_memory;  // `inertial`: the accelerations carried to the next step
};

class Dynamics {
 public:
  // `radii`: one per particle, or empty for all particles.radius (the reference radius a). Mixed radii
  // take each pair's two-radius laws (a coefficient that would be <= 0 for a pair beyond its own
  // validity is zero), each particle's own far field, volume and mass (docs/polydispersity-laws.md);
  // a model without a two-radius form is refused (CaseError naming its key). A wrong count or a
  // radius <= 0 is std::invalid_argument.
  Dynamics(const Case& c, const LeesEdwardsBox& box, Positions positions, std::vector<double> radii = {});
  ~Dynamics();
  Dynamics(Dynamics&&) noexcept;
  Dynamics& operator=(Dynamics&&) noexcept;

  // Constant external force on each particle (the validation scenes' push); empty: none.
  void set_external_forces(std::vector<Vec3> forces);

  // Advances one time step with the case's integrator. Returns the solve of the step's first
  // evaluation (the one the stress is measured at). Pair statistics and the overlap rule are checked
  // every step; the stress only with `measure_stress` (it costs a pass over the pairs, and scenes
  // sample it every few steps). Throws SimulationFailure on non-finite values or a solver that did not
  // converge.
  SolveReport step(bool measure_stress = true);
  // Every solve of the last step, in order: one for `euler`, two for `midpoint`, none for `inertial`.
  const std::vector<SolveReport>& step_solves() const;

  const Positions& positions() const;
  // Disturbance velocities U': `euler`, `midpoint` the X' solved at the last step's start; `inertial`
  // the Verlet velocities at the end of the last step.
  const Positions& velocities() const;
  const Positions& spins() const;       // disturbance spins W' (spheres)
  const std::vector<double>& radii() const;
  const LeesEdwardsBox& box() const;
  std::int64_t step_count() const;
  double time() const;
  // Stress of the last step measured with measure_stress (physics.md 7). `euler` and `midpoint`
  // measure it at the step's start: positions x_n and the X' solved there. `inertial` measures it at
  // the step's end, during velocity Verlet's force evaluation: positions x_(n+1) with the half-kicked
  // velocities v_(n+1/2) (and the box at t_(n+1)). The shear scene records every sample (and frame)
  // at the strain of the step's start, so an inertial series and its frames are shifted by one step
  // dt (an O(dt) offset; the steady mean is unaffected beyond one sample at each end). Kept so: moving
  // it changes inertial results (a model_version bump); see docs/stability.md.
  const StressParts& stress() const;
  const PairStatistics& pair_statistics() const;
  const std::vector<Eigen::Vector3i>& images() const;
  const std::vector<double>& lees_edwards_shift() const;
  std::int64_t neighbour_rebuilds() const;
  // Which terms this case actually computes, e.g. {"lubrication": "full", "far_field": "rigid", ...}.
  Json active_terms() const;
  // Per-particle stress (physics.md 7, for pictures): v_p sigma_i summed gives V Sigma_p.
  std::vector<Mat3> particle_stress() const;

  DynamicsState state() const;
  void restore(const DynamicsState& state);

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The simulation cannot continue: non-finite values, a solver failure, an unphysical overlap.
class SimulationFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace froth
