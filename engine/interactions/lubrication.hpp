#pragma once
// Pair lubrication models (physics.md 4): each turns a pair's geometry into the coefficients of its
// Rayleigh function {squeeze, slide, pump, twist} and its lever arm. No loops here: the assembly
// visits pairs and pair_resistance() turns coefficients into matrix blocks.
#include <memory>
#include <string>

namespace froth {

struct Case;

struct LubricationCoefficients {
  double squeeze = 0;  // a_sq, per relative normal velocity
  double slide = 0;    // a_sh, per relative tangential velocity at the lever
  double pump = 0;     // a_pu
  double twist = 0;    // a_tw
  double lever = 0;    // l: r/2 (midpoint, frame invariant) or a (contact point, as LAMMPS)
};

class LubricationModel {
 public:
  virtual ~LubricationModel() = default;
  // r: centre distance; gap: surface gap after the gap floor (physics.md 4).
  virtual LubricationCoefficients coefficients(double r, double gap) const = 0;
  // Whether slide/pump/twist can be non-zero (then the particles need spin unknowns).
  virtual bool couples_rotation() const = 0;
  // The JSON name: full | lammps | published (spheres), exact | published (bubbles).
  virtual std::string name() const = 0;
};

// The gap used in coefficients: h floored by h_min (`always`), or only once r <= 2a (`overlap`).
double floored_gap(double r, double radius, double h_min, const std::string& gap_floor);

// The lever arm a lubrication model carries (physics.md 4): "midpoint" (r/2) for sphere `full` and bubble
// `exact`, "contact" (a) for the others. `model.lever_arm` may switch it (an erratum switch).
std::string own_lever_arm(const std::string& model_name);

// The terms a case actually computes, after its erratum switches (physics.md 9).
std::string lever_arm_of(const Case& c);     // midpoint | contact
std::string slide_form_of(const Case& c);    // spheres: full | published | lammps
std::string pump_form_of(const Case& c);     // spheres: full | published | lammps

// The registry: the model a resolved case asks for (kind, lubrication / bubble_squeeze, far field).
std::unique_ptr<LubricationModel> make_lubrication_model(const Case& c);

}  // namespace froth
