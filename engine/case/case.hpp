#pragma once
// The case: what one run of the engine computes. A user's case JSON is resolved (presets and defaults
// filled in, physics.md 9 and 13), validated, hashed into its case_id, and read into `Case`.
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/config/size_distribution.hpp"
#include "engine/core/vec.hpp"

namespace froth {

using Json = nlohmann::json;

// Invalid input: names the JSON path (e.g. `model.lj.epsilon`) and what would be accepted.
class CaseError : public std::runtime_error {
 public:
  CaseError(std::string path, const std::string& message)
      : std::runtime_error(path + ": " + message), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

enum class ParticleKind { bubble, sphere };

struct ParticlesSpec {
  ParticleKind kind = ParticleKind::bubble;
  // The reference radius a: the number mean of the sizes (issue 17). Every length default that is a
  // multiple of a was resolved with it.
  double radius = 0.5;
  // What `particles.radius` resolved to: monodisperse (= radius) or a distribution the configuration
  // builder draws from.
  SizeDistribution size_distribution;
  // Explicit radii, one per inline position or per squeeze body; empty: every particle has `radius`
  // (or, with `from`, the file's radii).
  std::vector<double> radii;
  double phi = 0;
  std::optional<int> count;
  // Base box edge (cubic) and copies per side for the paper's construction, or the box of inline
  // positions. Resolved cases always carry `box_lengths` of the final periodic box (empty: no box).
  std::optional<double> box;
  std::optional<int> replicate;
  std::optional<std::string> from;  // configuration file path
  std::optional<std::string> from_hash;
  std::vector<Vec3> positions;      // inline positions
  std::vector<double> box_lengths;  // resolved: 3 numbers, or empty for the open squeeze scene
};

struct ModelSpec {
  std::string preset = "corrected";     // corrected | published
  std::string lubrication = "full";     // spheres: full | lammps | published
  std::string bubble_squeeze = "exact"; // bubbles: exact | published
  // Erratum switches (physics.md 9), set only where they depart from the lubrication model's own form.
  std::optional<std::string> lever_arm;     // midpoint | contact
  std::optional<std::string> sphere_slide;  // full | published
  std::optional<std::string> sphere_pump;   // full | published
  std::string far_field = "bubble";     // rigid | bubble | none
  double h_min = 0.005;
  double h_cut = 0.25;                  // +inf: no outer cutoff (squeeze scene)
  std::string gap_floor = "always";     // always | overlap
  // The direct force laws the case switches on: law name (model.<name>) -> its resolved parameters.
  // Each law reads its own (engine/interactions/direct_force.hpp lists the laws).
  Json direct_forces = Json::object();

  // A law's parameters, or null when the case leaves it off.
  const Json* direct_force(std::string_view name) const {
    const auto it = direct_forces.find(std::string(name));
    return it == direct_forces.end() || it->is_null() ? nullptr : &*it;
  }
};

struct FlowSpec {
  double shear_rate = 1.0;
  double viscosity = 1.0;
};

// A run by strain is at most this many steps (strain / (shear_rate dt)): far beyond any feasible run,
// far below where the 64-bit step counter would overflow.
inline constexpr std::int64_t max_run_steps = 1'000'000'000'000;

struct RunSpec {
  double dt = 0.001;
  double strain = 1.0;
  std::string integrator = "euler";  // euler | midpoint | inertial
  int sample_every = 10;
  double steady_from = 0.2;          // strain
  double block_strain = 1.0;
  double density = 1.0;              // inertial only
  double max_overlap_distance = 0.5; // centre distance below which the case fails (<= 0: never)
};

// solver.block_precision float is accepted for tolerances from this up (float pair blocks leave a
// residual floor of about 3e-8 against the double matrix, bench/README.md), and refused below with
// block_precision_refusal's reason.
inline constexpr double single_precision_minimum_tolerance = 1e-6;
std::string block_precision_refusal(double tolerance);

struct SolverSpec {
  double tolerance = 1e-6;
  int max_iterations = 1000;
  // The resolved case names these only when not at their defaults, so adding them kept every
  // existing case_id (docs/case-reference.md).
  std::string preconditioner = "block_jacobi";  // block_jacobi | ssor
  std::string predictor = "previous";           // the warm start: previous | latest | linear
  // The pair blocks' storage: double | float (half their bytes; needs tolerance >= 1e-6).
  std::string block_precision = "double";
};

struct OutputSpec {
  int trajectory_every = 0;  // 0: no trajectory frames
  int checkpoint_every = 0;  // 0: only on signals
};

struct Case {
  std::string scene = "shear";  // shear | squeeze | push
  std::uint64_t seed = 1;
  ParticlesSpec particles;
  ModelSpec model;
  FlowSpec flow;
  RunSpec run;
  SolverSpec solver;
  OutputSpec output;
  Json scene_params = Json::object();  // scene-specific, resolved by the scene's defaults
  Json resolved;                        // the full resolved JSON this was read from
  std::string case_id;

  bool is_bubble() const { return particles.kind == ParticleKind::bubble; }
  // particles.count, or the number of inline positions when the case gives them.
  std::int64_t particle_count() const { return particles.count.value_or(static_cast<int>(particles.positions.size())); }
};

// Fills in presets and defaults (physics.md 9, 13) and validates everything; throws CaseError naming
// the JSON path. Unknown keys are errors. The result is the canonical resolved case.
Json resolve_case(const Json& user_case);

// Hash of the canonical resolved case plus model_version (physics.md 13): 16 hex digits.
std::string case_id(const Json& resolved_case);

// Reads a resolved case into the typed form (resolve first; this does not validate).
Case case_from_resolved(const Json& resolved_case);

// resolve_case + case_id + case_from_resolved.
Case load_case(const Json& user_case);

// Canonical text of a JSON value: sorted keys, shortest round-trip numbers, no spaces.
std::string canonical_json(const Json& value);

}  // namespace froth
