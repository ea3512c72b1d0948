#pragma once
// Direct (non-hydrodynamic) pair forces along n (physics.md 6): positive is repulsive. Each law is a
// value type in its own header declaring its formula, its case schema and its factory
// (direct_law.hpp says what a law declares); the registry below is the explicit list of them. Each
// law takes the pair's two radii; docs/polydispersity-laws.md states how it scales with them. The
// one-radius forms are the pair of two reference radii (particles.radius).
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <variant>
#include <vector>

#include "engine/interactions/direct_law.hpp"
#include "engine/interactions/elastic.hpp"
#include "engine/interactions/lj96.hpp"
#include "engine/interactions/repulsion.hpp"

namespace froth {

template <class... Laws>
struct DirectLawList {};

// The registry: every compiled-in direct force law, in eta_r_parts and evaluation order (the pair
// pass sums the laws' forces in this order). Adding a law is its header, its include above and one
// entry here (docs/adding-a-law.md).
using BuiltinDirectLaws = DirectLawList<LennardJones96, ElasticDeflection, ContactRepulsion>;

// A law registered at run time (tests, experiments), outside the type list: its schema and a factory.
struct RuntimeDirectLawEntry {
  DirectLawSchema schema;
  std::shared_ptr<const RuntimeDirectLaw> (*make)(const Json& params, const Case& c) = nullptr;
};

// Registers a runtime law for the object's lifetime (not thread-safe: register before any case is
// resolved). Every case resolved meanwhile carries model.<name> (null when off).
class ScopedDirectLawRegistration {
 public:
  explicit ScopedDirectLawRegistration(RuntimeDirectLawEntry entry);
  ~ScopedDirectLawRegistration();
  ScopedDirectLawRegistration(const ScopedDirectLawRegistration&) = delete;
  ScopedDirectLawRegistration& operator=(const ScopedDirectLawRegistration&) = delete;

 private:
  std::string name_;
};

// Every registered law's schema: the built-in ones in list order, then the runtime ones.
const std::vector<DirectLawSchema>& direct_law_schemas();
const std::vector<RuntimeDirectLawEntry>& runtime_direct_laws();

namespace direct_law_detail {

// A law's parameters in the case, or null when the case leaves it off (absent, or a zero strength in
// a hand-built Case: resolve_case already turns a zero strength into null).
inline const Json* active_params(const Case& c, const DirectLawSchema& schema) {
  const Json* params = c.model.direct_force(schema.name);
  if (params == nullptr || params->is_null()) return nullptr;
  if (!schema.strength_key.empty() && params->at(schema.strength_key).get<double>() == 0.0) return nullptr;
  return params;
}

template <class T>
const T& deref(const T& law) { return law; }
template <class T>
const T& deref(const std::shared_ptr<const T>& law) { return *law; }

}  // namespace direct_law_detail

// The laws one case switches on, each in its own slot of a fixed tuple: the pair pass visits them
// all once per pair (for_each inlines every compiled-in law's formula; no virtual call, no name
// comparison). Runtime-registered laws follow, through their interface.
template <class List>
class DirectForceSetOf;

template <class... Laws>
class DirectForceSetOf<DirectLawList<Laws...>> {
 public:
  DirectForceSetOf() = default;
  explicit DirectForceSetOf(const Case& c) {
    (add_builtin<Laws>(c), ...);
    for (const RuntimeDirectLawEntry& entry : runtime_direct_laws())
      if (const Json* params = direct_law_detail::active_params(c, entry.schema)) {
        runtime_.push_back(entry.make(*params, c));
        names_.push_back(entry.schema.name);
      }
  }

  bool empty() const { return names_.empty(); }
  std::size_t size() const { return names_.size(); }
  // The active laws' names; law k of for_each is names()[k].
  const std::vector<std::string>& names() const { return names_; }
  bool has(std::string_view name) const {
    for (const std::string& n : names_)
      if (n == name) return true;
    return false;
  }

  // f(law, k) for every active law in registry order, k = 0, 1, ...; `law` is the concrete law type
  // (or RuntimeDirectLaw for runtime laws).
  template <class F>
  void for_each(F&& f) const {
    std::size_t k = 0;
    std::apply([&](const auto&... law) { ((law ? f(*law, k++) : void()), ...); }, builtin_);
    for (const auto& law : runtime_) f(*law, k++);
  }

 private:
  template <class Law>
  void add_builtin(const Case& c) {
    static const DirectLawSchema schema = Law::schema();
    if (const Json* params = direct_law_detail::active_params(c, schema)) {
      std::get<std::optional<Law>>(builtin_).emplace(Law::from_params(*params, c));
      names_.push_back(schema.name);
    }
  }

  std::tuple<std::optional<Laws>...> builtin_;
  std::vector<std::shared_ptr<const RuntimeDirectLaw>> runtime_;
  std::vector<std::string> names_;
};

using DirectForceSet = DirectForceSetOf<BuiltinDirectLaws>;

template <class List>
struct DirectLawVariantOf;
template <class... Laws>
struct DirectLawVariantOf<DirectLawList<Laws...>> {
  using type = std::variant<Laws..., std::shared_ptr<const RuntimeDirectLaw>>;
};

// One law on its own, for set-up code, the two-body scene and tests (the pair pass uses
// DirectForceSet): a variant over the registered laws.
class DirectForceLaw {
 public:
  using Variant = DirectLawVariantOf<BuiltinDirectLaws>::type;
  DirectForceLaw(Variant law, std::string name, double reference_radius)
      : law_(std::move(law)), name_(std::move(name)), radius_(reference_radius) {}

  // f(law) on the concrete law (defined first: the members below deduce their return types from it).
  template <class F>
  auto visit(F&& f) const {
    return std::visit([&](const auto& law) { return f(direct_law_detail::deref(law)); }, law_);
  }

  double normal_force(double r, double radius_1, double radius_2) const {
    return visit([&](const auto& law) { return law.normal_force(r, radius_1, radius_2); });
  }
  double energy(double r, double radius_1, double radius_2) const {
    return visit([&](const auto& law) { return law.energy(r, radius_1, radius_2); });
  }
  double cutoff(double radius_1, double radius_2) const {
    return visit([&](const auto& law) { return law.cutoff(radius_1, radius_2); });
  }
  DirectLawReach reach() const {
    return visit([&](const auto& law) { return law.reach(); });
  }
  bool at_cap(double r, double radius_1, double radius_2) const {
    return visit([&](const auto& law) { return law.at_cap(r, radius_1, radius_2); });
  }
  // The JSON / eta_r_parts / active_terms name.
  const std::string& name() const { return name_; }

  // Two particles of the reference radius.
  double normal_force(double r) const { return normal_force(r, radius_, radius_); }
  double energy(double r) const { return energy(r, radius_, radius_); }
  double cutoff() const { return cutoff(radius_, radius_); }
  bool at_cap(double r) const { return at_cap(r, radius_, radius_); }
  double reference_radius() const { return radius_; }

 private:
  Variant law_;
  std::string name_;
  double radius_;
};

// Every direct force law the case switches on, in registry order (none for null or zero strength).
std::vector<std::unique_ptr<DirectForceLaw>> make_direct_forces(const Case& c);

}  // namespace froth
