// The typed view of a resolved case, and load_case.
#include <limits>

#include "engine/case/case.hpp"
#include "engine/case/particle_sizes.hpp"
#include "engine/case/schema_reader.hpp"
#include "engine/interactions/direct_force.hpp"

namespace froth {
namespace {

template <class T>
void read_if_present(const Json& j, const char* key, T& out) {
  if (j.contains(key)) out = j.at(key).get<T>();
}

template <class T>
void read_optional(const Json& j, const char* key, std::optional<T>& out) {
  if (j.contains(key) && !j.at(key).is_null()) out = j.at(key).get<T>();
}

ParticlesSpec read_particles(const Json& j) {
  ParticlesSpec p;
  p.kind = j.at("kind") == "sphere" ? ParticleKind::sphere : ParticleKind::bubble;
  p.radius = reference_radius(j.at("radius"));
  p.size_distribution = size_distribution_from_resolved(j.at("radius"));
  read_if_present(j, "radii", p.radii);
  p.phi = j.at("phi");
  read_optional(j, "count", p.count);
  read_optional(j, "box", p.box);
  read_optional(j, "replicate", p.replicate);
  read_optional(j, "from", p.from);
  read_optional(j, "from_hash", p.from_hash);
  if (j.contains("positions"))
    for (const auto& x : j.at("positions")) p.positions.emplace_back(x.at(0), x.at(1), x.at(2));
  read_if_present(j, "box_lengths", p.box_lengths);
  return p;
}

ModelSpec read_model(const Json& j) {
  ModelSpec m;
  m.preset = j.at("preset");
  read_if_present(j, "lubrication", m.lubrication);
  read_if_present(j, "bubble_squeeze", m.bubble_squeeze);
  read_optional(j, "lever_arm", m.lever_arm);
  read_optional(j, "sphere_slide", m.sphere_slide);
  read_optional(j, "sphere_pump", m.sphere_pump);
  m.far_field = j.at("far_field");
  m.h_min = j.at("h_min");
  m.h_cut = j.at("h_cut").is_null() ? std::numeric_limits<double>::infinity() : j.at("h_cut").get<double>();
  m.gap_floor = j.at("gap_floor");
  for (const DirectLawSchema& law : direct_law_schemas())
    if (j.contains(law.name) && !j.at(law.name).is_null()) m.direct_forces[law.name] = j.at(law.name);
  return m;
}

RunSpec read_run(const Json& j) {
  RunSpec r;
  r.dt = j.at("dt");
  r.integrator = j.at("integrator");
  r.sample_every = j.at("sample_every");
  r.density = j.at("density");
  r.max_overlap_distance = j.at("max_overlap_distance");
  // Only scenes that run by strain carry these.
  read_if_present(j, "strain", r.strain);
  read_if_present(j, "steady_from", r.steady_from);
  read_if_present(j, "block_strain", r.block_strain);
  return r;
}

}  // namespace

Case case_from_resolved(const Json& resolved_case) {
  const Json& j = resolved_case;
  Case c;
  c.scene = j.at("scene");
  c.seed = j.at("seed");
  c.particles = read_particles(j.at("particles"));
  c.model = read_model(j.at("model"));
  c.flow = {j.at("flow").at("shear_rate"), j.at("flow").at("viscosity")};
  c.run = read_run(j.at("run"));
  const Json& solver = j.at("solver");
  c.solver = {solver.at("tolerance"), solver.at("max_iterations"),
              solver.value("preconditioner", SolverSpec{}.preconditioner),
              solver.value("predictor", SolverSpec{}.predictor),
              solver.value("block_precision", SolverSpec{}.block_precision)};
  c.output = {j.at("output").at("trajectory_every"), j.at("output").at("checkpoint_every")};
  c.scene_params = j.value("scene_params", Json::object());
  c.resolved = resolved_case;
  c.case_id = case_id(resolved_case);
  return c;
}

Case load_case(const Json& user_case) { return case_from_resolved(resolve_case(user_case)); }

std::string block_precision_refusal(double tolerance) {
  return "\"float\" needs solver.tolerance in [1e-06, 1): float pair blocks leave a residual floor of about 3e-8 "
         "against the double matrix, and the solver keeps a margin of 1e-7 below the tolerance (got solver.tolerance " +
         schema::format_number(tolerance) + "); use block_precision \"double\" for tighter tolerances";
}

}  // namespace froth
