// The explicit table of lubrication models: (particle kind, JSON name) -> factory. Adding a model is
// one file lubrication_<kind>_<name>.cpp defining its factory, one declaration and one row here.
#include <array>
#include <memory>
#include <string>
#include <string_view>

#include "engine/case/case.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {

std::unique_ptr<LubricationModel> make_sphere_full(const Case& c);
std::unique_ptr<LubricationModel> make_sphere_lammps(const Case& c);
std::unique_ptr<LubricationModel> make_sphere_published(const Case& c);
std::unique_ptr<LubricationModel> make_bubble_exact(const Case& c);
std::unique_ptr<LubricationModel> make_bubble_published(const Case& c);
std::unique_ptr<LubricationModel> with_erratum_switches(std::unique_ptr<LubricationModel> model, const Case& c);

namespace {

struct LubricationEntry {
  ParticleKind kind;
  std::string_view name;
  std::unique_ptr<LubricationModel> (*make)(const Case&);
};

constexpr std::array lubrication_registry{
    LubricationEntry{ParticleKind::sphere, "full", make_sphere_full},
    LubricationEntry{ParticleKind::sphere, "lammps", make_sphere_lammps},
    LubricationEntry{ParticleKind::sphere, "published", make_sphere_published},
    LubricationEntry{ParticleKind::bubble, "exact", make_bubble_exact},
    LubricationEntry{ParticleKind::bubble, "published", make_bubble_published},
};

std::string known_names(ParticleKind kind) {
  std::string names;
  for (const auto& entry : lubrication_registry) {
    if (entry.kind != kind) continue;
    if (!names.empty()) names += " | ";
    names += entry.name;
  }
  return names;
}

}  // namespace

std::unique_ptr<LubricationModel> make_lubrication_model(const Case& c) {
  const ParticleKind kind = c.particles.kind;
  const std::string& name = kind == ParticleKind::sphere ? c.model.lubrication : c.model.bubble_squeeze;
  for (const auto& entry : lubrication_registry) {
    if (entry.kind == kind && entry.name == name) return with_erratum_switches(entry.make(c), c);
  }
  const std::string path = kind == ParticleKind::sphere ? "model.lubrication" : "model.bubble_squeeze";
  throw CaseError(path, "unknown model '" + name + "' (" + known_names(kind) + ")");
}

}  // namespace froth
