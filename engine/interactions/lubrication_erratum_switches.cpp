// Erratum switches (physics.md 9): a lubrication model with one term in the other preset's form, so the
// errata ladder can repair the published model one erratum at a time. Sphere `full` and `published`
// share the squeeze and differ in exactly three places, each a factor on one coefficient or the lever:
//   slide  published = full x (r/2)^2, r in length units (the angular coefficient applied per velocity);
//   pump   published = full / 4;
//   lever  published = a (contact point), full = r/2 (midpoint).
// Bubble `exact` and `published` differ in the squeeze (a model choice) and the lever.
// Unequal radii (docs/polydispersity-laws.md): the contact lever is l_i = a_i, the midpoint lever of a
// contact model l_i = r a_i / (a_1 + a_2); the published slide has no two-radius form (refused).
#include <memory>

#include "engine/case/case.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {
namespace {

class ErratumSwitches final : public LubricationModel {
 public:
  struct Switches {
    std::optional<bool> midpoint_lever;   // set: use r/2 (true) or a (false) instead of the model's own
    double slide_power_of_half_r = 0;     // multiply a_sh by (r/2)^k, k in {-2, 0, 2}
    double pump_factor = 1;
  };

  ErratumSwitches(std::unique_ptr<LubricationModel> model, double radius, Switches switches)
      : LubricationModel(radius),
        model_(std::move(model)),
        radius_(radius),
        own_midpoint_(own_lever_arm(model_->name()) == "midpoint"),
        switches_(switches) {}

  LubricationCoefficients coefficients(const PairGeometry& pair) const override {
    LubricationCoefficients k = model_->coefficients(pair);
    if (switches_.midpoint_lever) set_lever(k, pair, *switches_.midpoint_lever);
    const double r = pair.r;
    const double half_r_squared = 0.25 * r * r;
    if (switches_.slide_power_of_half_r > 0) k.slide *= half_r_squared;
    if (switches_.slide_power_of_half_r < 0) k.slide /= half_r_squared;
    k.pump *= switches_.pump_factor;
    return k;
  }
  bool couples_rotation() const override { return model_->couples_rotation(); }
  std::string name() const override { return model_->name(); }
  std::optional<Refusal> mixed_radii_refusal() const override {
    if (switches_.slide_power_of_half_r != 0)
      return Refusal{"model.sphere_slide",
                     "the published slide form (a_sh (r/2)^2 applied at the contact point) is monodisperse and "
                     "has no two-radius form; mixed radii take the full slide"};
    return model_->mixed_radii_refusal();
  }

 private:
  // Equal radii: r/2 or a (physics.md 4). A switch to the model's own form keeps its levers.
  void set_lever(LubricationCoefficients& k, const PairGeometry& pair, bool midpoint) const {
    if (midpoint == own_midpoint_) return;
    if (at_reference_radius(pair)) {
      k.lever = midpoint ? 0.5 * pair.r : radius_;
      k.lever_split = 0;
      return;
    }
    const double a_1 = pair.radius_1, a_2 = pair.radius_2;
    k.lever = midpoint ? 0.5 * pair.r : 0.5 * (a_1 + a_2);
    k.lever_split = midpoint ? 0.5 * pair.r * (a_1 - a_2) / (a_1 + a_2) : 0.5 * (a_1 - a_2);
  }

  std::unique_ptr<LubricationModel> model_;
  double radius_;
  bool own_midpoint_;
  Switches switches_;
};

// The factor taking a term from the model's own form to the switched one (resolve_case admits only
// full <-> published and records a switch only where it departs from the model's own form).
double to_form(const std::optional<std::string>& form, double published_over_full, const std::string& model) {
  if (!form || *form == model) return 1.0;
  return *form == "published" ? published_over_full : 1.0 / published_over_full;
}

}  // namespace

std::string own_lever_arm(const std::string& model_name) {
  return model_name == "full" || model_name == "exact" ? "midpoint" : "contact";
}

std::string lever_arm_of(const Case& c) {
  return c.model.lever_arm.value_or(own_lever_arm(c.is_bubble() ? c.model.bubble_squeeze : c.model.lubrication));
}

std::string slide_form_of(const Case& c) { return c.model.sphere_slide.value_or(c.model.lubrication); }

std::string pump_form_of(const Case& c) { return c.model.sphere_pump.value_or(c.model.lubrication); }

std::unique_ptr<LubricationModel> with_erratum_switches(std::unique_ptr<LubricationModel> model, const Case& c) {
  const ModelSpec& m = c.model;
  if (!m.lever_arm && !m.sphere_slide && !m.sphere_pump) return model;
  ErratumSwitches::Switches switches;
  if (m.lever_arm) switches.midpoint_lever = *m.lever_arm == "midpoint";
  if (m.sphere_slide && *m.sphere_slide != m.lubrication)
    switches.slide_power_of_half_r = *m.sphere_slide == "published" ? 2 : -2;
  switches.pump_factor = to_form(m.sphere_pump, 0.25, m.lubrication);
  return std::make_unique<ErratumSwitches>(std::move(model), c.particles.radius, switches);
}

}  // namespace froth
