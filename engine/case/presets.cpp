#include "engine/case/presets.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "engine/core/vec.hpp"
#include "engine/interactions/direct_force.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {
namespace {

bool is_published(std::string_view preset) { return preset == "published"; }

Json model_defaults(std::string_view preset, ParticleKind kind, double a) {
  const bool published = is_published(preset);
  const bool bubble = kind == ParticleKind::bubble;
  const Json templates = direct_force_templates(preset, kind, a);
  Json model = {
      {"preset", std::string(preset)},
      {"far_field", bubble && !published ? "bubble" : "rigid"},
      {"h_min", tidy_default(0.01 * a)},
      {"h_cut", tidy_default(0.5 * a)},
      {"gap_floor", bubble && published ? "overlap" : "always"},
  };
  if (bubble)
    model["bubble_squeeze"] = published ? "published" : "exact";
  else
    model["lubrication"] = published ? "published" : "full";
  // Each law says where it is on (engine/interactions/<law>.hpp).
  const DirectLawContext context{.preset = preset, .kind = kind, .radius = a, .scene = {}};
  for (const DirectLawSchema& law : direct_law_schemas())
    model[law.name] = law.on_by_default(context) ? templates[law.name] : Json(nullptr);
  return model;
}

}  // namespace

double tidy_default(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", value);
  const double decimal = std::strtod(text, nullptr);
  // Only a rounding artefact is tidied: 50 / 0.35 keeps all its digits.
  return std::abs(decimal - value) <= 2 * std::numeric_limits<double>::epsilon() * std::abs(value) ? decimal : value;
}

Json direct_force_templates(std::string_view preset, ParticleKind kind, double a) {
  const DirectLawContext context{.preset = preset, .kind = kind, .radius = a, .scene = {}};
  Json templates = Json::object();
  for (const DirectLawSchema& law : direct_law_schemas()) templates[law.name] = law.switched_on(context);
  return templates;
}

Json preset_defaults(std::string_view preset, ParticleKind kind, double a) {
  const double d = 2 * a;
  return {
      {"seed", 1},
      {"model", model_defaults(preset, kind, a)},
      {"flow", {{"shear_rate", 1.0}, {"viscosity", 1.0}}},
      {"run",
       {{"dt", 0.001},
        {"integrator", "euler"},
        {"sample_every", 10},
        {"density", 1.0},
        {"max_overlap_distance", tidy_default((kind == ParticleKind::bubble ? 0.5 : 0.9) * d)}}},
      {"solver", {{"tolerance", 1e-6}, {"max_iterations", 1000}}},
      {"output", {{"trajectory_every", 0}, {"checkpoint_every", 0}}},
  };
}

Json scene_defaults(std::string_view scene, ParticleKind kind, double a) {
  if (scene == "shear") {
    // steady_from defaults to 0.2 strain of the resolved strain (computed by the resolver).
    return {{"run", {{"strain", 10.0}, {"block_strain", 1.0}}}, {"scene_params", Json::object()}};
  }
  if (scene == "squeeze") {
    Json params = {{"force", 1.0}, {"initial_gap", a}, {"duration", nullptr}};
    if (kind == ParticleKind::sphere) params["end_gap"] = tidy_default(1e-3 * a);
    Json squeeze_model = {{"far_field", "none"}, {"h_cut", nullptr}};
    for (const DirectLawSchema& law : direct_law_schemas()) squeeze_model[law.name] = nullptr;
    return {
        // Pure two-body lubrication (physics.md 10): no far field, no direct force, no outer cutoff.
        {"model", squeeze_model},
        {"flow", {{"shear_rate", 0.0}}},
        {"run", {{"max_overlap_distance", 0.0}}},
        {"scene_params", params},
    };
  }
  if (scene == "push") {
    return {
        {"flow", {{"shear_rate", 0.0}}},
        {"run", {{"max_overlap_distance", 0.0}}},
        {"scene_params", {{"force", 1.0}, {"duration", nullptr}}},
    };
  }
  throw std::invalid_argument("scene_defaults: unknown scene " + std::string(scene));
}

bool scene_runs_by_strain(std::string_view scene) { return scene == "shear"; }

// Each lubrication model states its own limits (engine/interactions/lubrication_<kind>_<name>.hpp).
double lubrication_xi_limit(ParticleKind kind, std::string_view model, std::string_view far_field) {
  return lubrication_model_xi_limit(kind, model, far_field, /*squeeze_only=*/false);
}

double squeeze_xi_limit(ParticleKind kind, std::string_view model, std::string_view far_field) {
  return lubrication_model_xi_limit(kind, model, far_field, /*squeeze_only=*/true);
}

}  // namespace froth
