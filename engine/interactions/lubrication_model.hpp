#pragma once
// What every lubrication model shares (physics.md 4): the pair geometry it is evaluated at, the
// coefficients it returns, the gap floor applied before it. A model is a small value type in its own
// header (lubrication_sphere_full.hpp is the model):
//
//   class MyModel {
//     static constexpr ParticleKind kind;                  // sphere | bubble
//     static constexpr std::string_view name;              // model.lubrication / model.bubble_squeeze
//     static constexpr bool couples_rotation;              // slide / pump / twist can be non-zero
//     static constexpr bool midpoint_lever;                // l_1 + l_2 = r (else the contact levers a_i)
//     explicit MyModel(const Case& c);                     // the factory
//     LubricationCoefficients coefficients(const PairGeometry& pair) const;
//     std::optional<LubricationRefusal> mixed_radii_refusal() const;
//     // Largest xi = h/a at which every active coefficient (or the squeeze alone, for the two-body
//     // scene) is positive at the reference radius: resolve refuses h_min, h_cut beyond it.
//     static double coefficient_xi_limit(std::string_view far_field);
//     static double squeeze_xi_limit(std::string_view far_field);
//   };
//
// registered by one entry in lubrication.hpp's type list. No loops inside: the assembly visits pairs.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace froth {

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

// Why a model cannot take unequal radii (the case is then refused).
struct LubricationRefusal {
  std::string path;    // the case key that chose the model, e.g. model.lubrication
  std::string reason;
};

// The xi > 1 where a decreasing function of xi crosses zero (bisection to machine precision).
template <class F>
double first_root_above_one(F f) {
  double low = 1, high = 2;
  while (f(high) > 0) high *= 2;
  for (int i = 0; i < 200 && high - low > 1e-15 * high; ++i) {
    const double mid = 0.5 * (low + high);
    (f(mid) > 0 ? low : high) = mid;
  }
  return low;
}

// Both radii equal to the reference radius: the monodisperse formulas apply bit for bit.
inline bool at_reference_radius(const PairGeometry& pair, double radius) {
  return pair.radius_1 == radius && pair.radius_2 == radius;
}

// The gap floor of physics.md 4 (model.gap_floor), read once from the case: h floored by h_min
// (`always`), or the true gap, however small, until the surfaces overlap (`overlap`, the paper's code).
enum class GapFloor { always, overlap };

// always | overlap; anything else is std::invalid_argument.
GapFloor gap_floor_from_name(const std::string& name);

inline double floor_gap(double h, double h_min, GapFloor floor) {
  if (floor == GapFloor::always) return std::max(h, h_min);
  return h > 0.0 ? h : h_min;
}

// The gap used in coefficients: h = r - 2a floored; the two-radius form takes h = r - (a_1 + a_2)
// (a_1 + a_2 is 2a exactly at equal radii, so it gives the one-radius form's bits).
inline double floored_gap(double r, double radius, double h_min, GapFloor floor) {
  return floor_gap(r - 2.0 * radius, h_min, floor);
}
inline double floored_gap(double r, double radius_1, double radius_2, double h_min, GapFloor floor) {
  return floor_gap(r - (radius_1 + radius_2), h_min, floor);
}
// By name, for set-up code and tests (the pair pass reads the enum once).
inline double floored_gap(double r, double radius, double h_min, const std::string& floor) {
  return floored_gap(r, radius, h_min, gap_floor_from_name(floor));
}
inline double floored_gap(double r, double radius_1, double radius_2, double h_min, const std::string& floor) {
  return floored_gap(r, radius_1, radius_2, h_min, gap_floor_from_name(floor));
}

}  // namespace froth
