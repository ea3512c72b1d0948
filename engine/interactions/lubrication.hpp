#pragma once
// Pair lubrication models (physics.md 4, docs/polydispersity-laws.md for unequal radii): each turns a
// pair's geometry into the coefficients of its Rayleigh function {squeeze, slide, pump, twist} and its
// lever arms. No loops here: the assembly visits pairs and pair_resistance() turns coefficients into
// matrix blocks.
#include <memory>
#include <optional>
#include <string>

namespace froth {

struct Case;

// One pair as the laws see it: centre distance r, the surface gap after the gap floor, and the two
// radii (particle 1 = i, particle 2 = j; r points from 1 to 2).
struct PairGeometry {
  double r = 0;
  double gap = 0;
  double radius_1 = 0;
  double radius_2 = 0;
};

// The lever arms of the slide term: l_1 = lever + lever_split, l_2 = lever - lever_split, so `lever`
// is their mean and 2 lever = l_1 + l_2 multiplies every drive. Equal radii have lever_split 0
// (physics.md 4's single l); midpoint models keep l_1 + l_2 = r (frame invariant).
struct LubricationCoefficients {
  double squeeze = 0;      // a_sq, per relative normal velocity
  double slide = 0;        // a_sh, per relative tangential velocity at the levers
  double pump = 0;         // a_pu
  double twist = 0;        // a_tw
  double lever = 0;        // (l_1 + l_2) / 2: r/2 (midpoint, frame invariant) or (a_1 + a_2)/2 (contact)
  double lever_split = 0;  // (l_1 - l_2) / 2
  double lever_1() const { return lever + lever_split; }
  double lever_2() const { return lever - lever_split; }
};

class LubricationModel {
 public:
  // radius: the case's reference radius (particles.radius), the one the two-argument form assumes.
  explicit LubricationModel(double radius) : radius_(radius) {}
  virtual ~LubricationModel() = default;
  virtual LubricationCoefficients coefficients(const PairGeometry& pair) const = 0;
  // Two particles of the reference radius: r the centre distance, gap the floored surface gap.
  LubricationCoefficients coefficients(double r, double gap) const { return coefficients({r, gap, radius_, radius_}); }
  // Whether slide/pump/twist can be non-zero (then the particles need spin unknowns).
  virtual bool couples_rotation() const = 0;
  // The JSON name: full | lammps | published (spheres), exact | published (bubbles).
  virtual std::string name() const = 0;
  // Why the model cannot take unequal radii (the case is then refused), or nothing if it can.
  struct Refusal {
    std::string path;    // the case key that chose the model, e.g. model.lubrication
    std::string reason;
  };
  virtual std::optional<Refusal> mixed_radii_refusal() const { return std::nullopt; }
  double reference_radius() const { return radius_; }

 protected:
  // Both radii equal to the reference radius: the monodisperse formulas apply bit for bit.
  bool at_reference_radius(const PairGeometry& pair) const {
    return pair.radius_1 == radius_ && pair.radius_2 == radius_;
  }

 private:
  double radius_;
};

// The gap used in coefficients: h = r - 2a floored by h_min (`always`), or only once r <= 2a
// (`overlap`). The two-radius form takes h = r - (a_1 + a_2).
double floored_gap(double r, double radius, double h_min, const std::string& gap_floor);
double floored_gap(double r, double radius_1, double radius_2, double h_min, const std::string& gap_floor);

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
