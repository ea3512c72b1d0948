#pragma once
// Pair lubrication models (physics.md 4, docs/polydispersity-laws.md for unequal radii): each turns a
// pair's geometry into the coefficients of its Rayleigh function {squeeze, slide, pump, twist} and its
// lever arms. Each model is a value type in its own header (lubrication_model.hpp says what it
// declares); the registry below is the explicit list of them, and LubricationModel holds the case's
// one as a variant: a pair's coefficients cost no virtual call. pair_resistance() turns coefficients
// into matrix blocks.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "engine/interactions/lubrication_bubble_exact.hpp"
#include "engine/interactions/lubrication_bubble_published.hpp"
#include "engine/interactions/lubrication_model.hpp"
#include "engine/interactions/lubrication_sphere_full.hpp"
#include "engine/interactions/lubrication_sphere_lammps.hpp"
#include "engine/interactions/lubrication_sphere_published.hpp"

namespace froth {

struct Case;

template <class... Models>
struct LubricationModelList {};

// The registry: every lubrication model, by (particle kind, JSON name). Adding a model is its header,
// its include above and one entry here.
using LubricationModels =
    LubricationModelList<SphereFull, SphereLammps, SpherePublished, BubbleExact, BubblePublished>;

// The JSON names of one kind's models, in registry order (resolve's accepted values).
std::vector<std::string> lubrication_model_names(ParticleKind kind);

// The named model's coefficient_xi_limit or (squeeze_only) squeeze_xi_limit; std::invalid_argument
// for a name the registry does not hold.
double lubrication_model_xi_limit(ParticleKind kind, std::string_view name, std::string_view far_field,
                                  bool squeeze_only);

// Erratum switches (physics.md 9): one term of a model in the other preset's form, applied to its
// coefficients (lubrication_erratum_switches.cpp). Sphere `full` and `published` share the squeeze and
// differ in exactly three places, each a factor on one coefficient or the lever.
struct ErratumSwitches {
  std::optional<bool> midpoint_lever;  // set: use r/2 (true) or a (false) instead of the model's own
  double slide_power_of_half_r = 0;    // multiply a_sh by (r/2)^k, k in {-2, 0, 2}
  double pump_factor = 1;
  bool own_midpoint = false;           // the model's own lever
  double radius = 0;                   // the reference radius
  bool any() const { return midpoint_lever || slide_power_of_half_r != 0 || pump_factor != 1; }
  void apply(LubricationCoefficients& k, const PairGeometry& pair) const;
};

template <class List>
struct LubricationVariantOf;
template <class... Models>
struct LubricationVariantOf<LubricationModelList<Models...>> {
  using type = std::variant<Models...>;
};

// The case's lubrication model with its erratum switches.
class LubricationModel {
 public:
  using Variant = LubricationVariantOf<LubricationModels>::type;
  using Refusal = LubricationRefusal;

  LubricationModel(Variant model, ErratumSwitches switches, double radius)
      : model_(std::move(model)), switches_(switches), has_switches_(switches.any()), radius_(radius) {}

  LubricationCoefficients coefficients(const PairGeometry& pair) const {
    LubricationCoefficients k = std::visit([&](const auto& model) { return model.coefficients(pair); }, model_);
    if (has_switches_) switches_.apply(k, pair);
    return k;
  }
  // Two particles of the reference radius: r the centre distance, gap the floored surface gap.
  LubricationCoefficients coefficients(double r, double gap) const { return coefficients({r, gap, radius_, radius_}); }
  // Whether slide/pump/twist can be non-zero (then the particles need spin unknowns).
  bool couples_rotation() const {
    return std::visit([](const auto& model) { return std::decay_t<decltype(model)>::couples_rotation; }, model_);
  }
  // The JSON name: full | lammps | published (spheres), exact | published (bubbles).
  std::string name() const {
    return std::visit([](const auto& model) { return std::string(std::decay_t<decltype(model)>::name); }, model_);
  }
  // Why the model cannot take unequal radii (the case is then refused), or nothing if it can.
  std::optional<Refusal> mixed_radii_refusal() const;
  double reference_radius() const { return radius_; }

 private:
  Variant model_;
  ErratumSwitches switches_;
  bool has_switches_;
  double radius_;
};

// The lever arm a lubrication model carries (physics.md 4): "midpoint" (l_1 + l_2 = r) for sphere
// `full` and bubble `exact`, "contact" (l_i = a_i) for the others. `model.lever_arm` may switch it (an
// erratum switch).
std::string own_lever_arm(const std::string& model_name);

// The terms a case actually computes, after its erratum switches (physics.md 9).
std::string lever_arm_of(const Case& c);     // midpoint | contact
std::string slide_form_of(const Case& c);    // spheres: full | published | lammps
std::string pump_form_of(const Case& c);     // spheres: full | published | lammps

// The registry: the model a resolved case asks for (kind, lubrication / bubble_squeeze, far field).
std::unique_ptr<LubricationModel> make_lubrication_model(const Case& c);

}  // namespace froth
