// The registry's run-time side: the schemas of the compiled-in laws (direct_force.hpp's type list)
// followed by those registered at run time, and the one-law views of make_direct_forces.
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

#include "engine/case/case.hpp"
#include "engine/interactions/direct_force.hpp"

namespace froth {
namespace {

std::vector<RuntimeDirectLawEntry>& runtime_entries() {
  static std::vector<RuntimeDirectLawEntry> entries;
  return entries;
}

template <class... Laws>
std::vector<DirectLawSchema> builtin_schemas(DirectLawList<Laws...>) {
  return {Laws::schema()...};
}

std::vector<DirectLawSchema>& schemas() {
  static std::vector<DirectLawSchema> all = builtin_schemas(BuiltinDirectLaws{});
  return all;
}

void rebuild_schemas() {
  std::vector<DirectLawSchema> all = builtin_schemas(BuiltinDirectLaws{});
  for (const RuntimeDirectLawEntry& entry : runtime_entries()) all.push_back(entry.schema);
  schemas() = std::move(all);
}

template <class Law>
void add_builtin_law(const Case& c, std::vector<std::unique_ptr<DirectForceLaw>>& laws) {
  static const DirectLawSchema schema = Law::schema();
  if (const Json* params = direct_law_detail::active_params(c, schema))
    laws.push_back(std::make_unique<DirectForceLaw>(Law::from_params(*params, c), schema.name, c.particles.radius));
}

template <class... Laws>
void add_builtin_laws(const Case& c, std::vector<std::unique_ptr<DirectForceLaw>>& laws, DirectLawList<Laws...>) {
  (add_builtin_law<Laws>(c, laws), ...);
}

}  // namespace

ScopedDirectLawRegistration::ScopedDirectLawRegistration(RuntimeDirectLawEntry entry) : name_(entry.schema.name) {
  for (const DirectLawSchema& known : schemas())
    if (known.name == name_) throw std::invalid_argument("direct force law '" + name_ + "' is already registered");
  runtime_entries().push_back(std::move(entry));
  rebuild_schemas();
}

ScopedDirectLawRegistration::~ScopedDirectLawRegistration() {
  auto& entries = runtime_entries();
  entries.erase(std::remove_if(entries.begin(), entries.end(),
                               [&](const RuntimeDirectLawEntry& e) { return e.schema.name == name_; }),
                entries.end());
  rebuild_schemas();
}

const std::vector<DirectLawSchema>& direct_law_schemas() { return schemas(); }

const std::vector<RuntimeDirectLawEntry>& runtime_direct_laws() { return runtime_entries(); }

std::vector<std::unique_ptr<DirectForceLaw>> make_direct_forces(const Case& c) {
  std::vector<std::unique_ptr<DirectForceLaw>> laws;
  add_builtin_laws(c, laws, BuiltinDirectLaws{});
  for (const RuntimeDirectLawEntry& entry : runtime_direct_laws())
    if (const Json* params = direct_law_detail::active_params(c, entry.schema))
      laws.push_back(std::make_unique<DirectForceLaw>(entry.make(*params, c), entry.schema.name, c.particles.radius));
  return laws;
}

}  // namespace froth
