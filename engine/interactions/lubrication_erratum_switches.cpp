// Erratum switches (physics.md 9): a lubrication model with one term in the other preset's form, so the
// errata ladder can repair the published model one erratum at a time. Sphere `full` and `published`
// share the squeeze and differ in exactly three places, each a factor on one coefficient or the lever:
//   slide  published = full x (r/2)^2, r in length units (the angular coefficient applied per velocity);
//   pump   published = full / 4;
//   lever  published = a (contact point), full = r/2 (midpoint).
// Bubble `exact` and `published` differ in the squeeze (a model choice) and the lever.
// Unequal radii (docs/polydispersity-laws.md): the contact lever is l_i = a_i, the midpoint lever of a
// contact model l_i = r a_i / (a_1 + a_2); the published slide has no two-radius form (refused).
#include <stdexcept>

#include "engine/case/case.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {
namespace {

// Equal radii: r/2 or a (physics.md 4). A switch to the model's own form keeps its levers.
void set_lever(LubricationCoefficients& k, const PairGeometry& pair, bool midpoint, double radius) {
  if (at_reference_radius(pair, radius)) {
    k.lever = midpoint ? 0.5 * pair.r : radius;
    k.lever_split = 0;
    return;
  }
  const double a_1 = pair.radius_1, a_2 = pair.radius_2;
  k.lever = midpoint ? 0.5 * pair.r : 0.5 * (a_1 + a_2);
  k.lever_split = midpoint ? 0.5 * pair.r * (a_1 - a_2) / (a_1 + a_2) : 0.5 * (a_1 - a_2);
}

// The factor taking a term from the model's own form to the switched one (resolve_case admits only
// full <-> published and records a switch only where it departs from the model's own form).
double to_form(const std::optional<std::string>& form, double published_over_full, const std::string& model) {
  if (!form || *form == model) return 1.0;
  return *form == "published" ? published_over_full : 1.0 / published_over_full;
}

}  // namespace

void ErratumSwitches::apply(LubricationCoefficients& k, const PairGeometry& pair) const {
  if (midpoint_lever && *midpoint_lever != own_midpoint) set_lever(k, pair, *midpoint_lever, radius);
  const double r = pair.r;
  const double half_r_squared = 0.25 * r * r;
  if (slide_power_of_half_r > 0) k.slide *= half_r_squared;
  if (slide_power_of_half_r < 0) k.slide /= half_r_squared;
  k.pump *= pump_factor;
}

GapFloor gap_floor_from_name(const std::string& name) {
  if (name == "always") return GapFloor::always;
  if (name == "overlap") return GapFloor::overlap;
  throw std::invalid_argument("gap_floor must be always | overlap, not '" + name + "'");
}

std::string own_lever_arm(const std::string& model_name) {
  return model_name == "full" || model_name == "exact" ? "midpoint" : "contact";
}

std::string lever_arm_of(const Case& c) {
  return c.model.lever_arm.value_or(own_lever_arm(c.is_bubble() ? c.model.bubble_squeeze : c.model.lubrication));
}

std::string slide_form_of(const Case& c) { return c.model.sphere_slide.value_or(c.model.lubrication); }

std::string pump_form_of(const Case& c) { return c.model.sphere_pump.value_or(c.model.lubrication); }

ErratumSwitches erratum_switches_of(const Case& c, bool own_midpoint) {
  const ModelSpec& m = c.model;
  ErratumSwitches switches;
  switches.own_midpoint = own_midpoint;
  switches.radius = c.particles.radius;
  if (!m.lever_arm && !m.sphere_slide && !m.sphere_pump) return switches;
  if (m.lever_arm) switches.midpoint_lever = *m.lever_arm == "midpoint";
  if (m.sphere_slide && *m.sphere_slide != m.lubrication)
    switches.slide_power_of_half_r = *m.sphere_slide == "published" ? 2 : -2;
  switches.pump_factor = to_form(m.sphere_pump, 0.25, m.lubrication);
  return switches;
}

}  // namespace froth
