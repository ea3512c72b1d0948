#pragma once
// What every direct (non-hydrodynamic) pair force law declares next to its formula (physics.md 6;
// docs/polydispersity-laws.md for two radii). A law is a small value type (lj96.hpp is the model):
//
//   struct MyLaw {
//     static constexpr std::string_view name = "my_law";   // model.my_law, eta_r_parts.my_law, active_terms.my_law
//     static DirectLawSchema schema();                     // its JSON keys, defaults, validation, known defects
//     static MyLaw from_params(const Json& resolved_params, const Case& c);   // the factory
//     double normal_force(double r, double radius_1, double radius_2) const;  // > 0 pushes apart
//     double energy(double r, double radius_1, double radius_2) const;        // force = -d energy / dr
//     double cutoff(double radius_1, double radius_2) const;                  // no force at r >= cutoff
//     DirectLawReach reach() const;                                            // the cutoff, affine in a_1 + a_2
//     bool at_cap(double r, double radius_1, double radius_2) const;          // counted as pairs_at_cap
//     double reference_radius() const;                                         // particles.radius
//   };
//
// and is registered by one entry in direct_force_registry.hpp's type list. Everything else (resolve,
// presets, validation, the typed case, active_terms, eta_r_parts, the pair pass, the scenes) loops
// over the registry. No loops inside a law and no virtual call: the pair pass inlines each law.
#include <string>
#include <string_view>
#include <vector>

#include "engine/case/case.hpp"

namespace froth {

// Every law's cutoff is affine in the contact distance: per_contact_distance (a_1 + a_2) + beyond_contact.
struct DirectLawReach {
  double per_contact_distance = 0, beyond_contact = 0;
  double at(double contact_distance) const { return per_contact_distance * contact_distance + beyond_contact; }
};

// What a law's defaults and validation may depend on: the preset, the particle kind, the reference
// radius a (every length default is a multiple of it) and the scene.
struct DirectLawContext {
  std::string_view preset;  // corrected | published
  ParticleKind kind = ParticleKind::bubble;
  double radius = 0.5;
  std::string_view scene;   // shear | squeeze | push (empty where no scene applies: the presets)
};

// A law's case schema. Its JSON object is model.<name>: null (off) or an object merged into the
// default (or, where the preset leaves the law off, into `switched_on`) and then validated by
// `resolve`, which names the JSON path and the accepted range in its CaseError (schema_reader.hpp),
// and returns the canonical parameters or null when the law is switched off by a zero strength.
struct DirectLawSchema {
  std::string name;
  std::vector<std::string> keys;                              // accepted keys of model.<name>
  std::string strength_key;                                   // the key whose 0 switches the law off
  Json (*switched_on)(const DirectLawContext&) = nullptr;     // the parameters when a case turns it on
  bool (*on_by_default)(const DirectLawContext&) = nullptr;   // on in this preset and kind
  Json (*resolve)(const Json& merged, const std::string& path, const DirectLawContext&) = nullptr;
  // Known defects (physics.md 9) of the resolved parameters, appended to result.json's list.
  void (*known_defects)(const Json& params, Json& list) = nullptr;
};

// (a_1 + a_2) / (2a): exactly 1 for two reference radii, so the one-radius bits are kept.
inline double direct_pair_scale(double radius_1, double radius_2, double reference_radius) {
  const double sum = radius_1 + radius_2;
  return sum == 2.0 * reference_radius ? 1.0 : sum / (2.0 * reference_radius);
}

// A law registered at run time rather than in the registry's type list (tests, experiments): the one
// place a virtual call remains, taken only by the laws registered this way.
class RuntimeDirectLaw {
 public:
  virtual ~RuntimeDirectLaw() = default;
  virtual double normal_force(double r, double radius_1, double radius_2) const = 0;
  virtual double energy(double r, double radius_1, double radius_2) const = 0;
  virtual double cutoff(double radius_1, double radius_2) const = 0;
  virtual DirectLawReach reach() const = 0;
  virtual bool at_cap(double r, double radius_1, double radius_2) const = 0;
};

}  // namespace froth
