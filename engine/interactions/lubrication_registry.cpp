// The registry's run-time side (lubrication.hpp holds the type list): the model a case names, built
// with its erratum switches, and the names resolve accepts.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/case/case.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {

ErratumSwitches erratum_switches_of(const Case& c, bool own_midpoint);

namespace {

template <class... Models>
std::vector<std::string> names_of(ParticleKind kind, LubricationModelList<Models...>) {
  std::vector<std::string> names;
  ((Models::kind == kind ? void(names.emplace_back(Models::name)) : void()), ...);
  return names;
}

template <class... Models>
std::unique_ptr<LubricationModel> make_named(const Case& c, const std::string& name, LubricationModelList<Models...>) {
  std::unique_ptr<LubricationModel> model;
  const auto try_model = [&]<class Model>(Model*) {
    if (model || Model::kind != c.particles.kind || Model::name != name) return;
    model = std::make_unique<LubricationModel>(Model(c), erratum_switches_of(c, Model::midpoint_lever),
                                               c.particles.radius);
  };
  (try_model(static_cast<Models*>(nullptr)), ...);
  return model;
}

template <class... Models>
double xi_limit_of(ParticleKind kind, std::string_view name, std::string_view far_field, bool squeeze_only,
                   LubricationModelList<Models...>) {
  double limit = 0;
  bool found = false;
  const auto try_model = [&]<class Model>(Model*) {
    if (found || Model::kind != kind || Model::name != name) return;
    limit = squeeze_only ? Model::squeeze_xi_limit(far_field) : Model::coefficient_xi_limit(far_field);
    found = true;
  };
  (try_model(static_cast<Models*>(nullptr)), ...);
  if (!found) throw std::invalid_argument("no lubrication model '" + std::string(name) + "' for this particle kind");
  return limit;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : " | ") + name;
  return text;
}

}  // namespace

std::vector<std::string> lubrication_model_names(ParticleKind kind) { return names_of(kind, LubricationModels{}); }

double lubrication_model_xi_limit(ParticleKind kind, std::string_view name, std::string_view far_field,
                                  bool squeeze_only) {
  return xi_limit_of(kind, name, far_field, squeeze_only, LubricationModels{});
}

std::unique_ptr<LubricationModel> make_lubrication_model(const Case& c) {
  const ParticleKind kind = c.particles.kind;
  const std::string& name = kind == ParticleKind::sphere ? c.model.lubrication : c.model.bubble_squeeze;
  if (auto model = make_named(c, name, LubricationModels{})) return model;
  const std::string path = kind == ParticleKind::sphere ? "model.lubrication" : "model.bubble_squeeze";
  throw CaseError(path, "unknown model '" + name + "' (" + joined(lubrication_model_names(kind)) + ")");
}

std::optional<LubricationModel::Refusal> LubricationModel::mixed_radii_refusal() const {
  if (switches_.slide_power_of_half_r != 0)
    return Refusal{"model.sphere_slide",
                   "the published slide form (a_sh (r/2)^2 applied at the contact point) is monodisperse and "
                   "has no two-radius form; mixed radii take the full slide"};
  return std::visit([](const auto& model) { return model.mixed_radii_refusal(); }, model_);
}

}  // namespace froth
