// The unequal-bubble squeeze constant, from the bispherical solution of two shear-free spheres
// (EXACT's derivation, docs/polydispersity-laws.md; data in
// tests/reference/data/two_bubble_unequal_squeeze.csv):
//   C(beta) = 2 gamma_E + ln 2 - 2 u_1 u_2 / (u_1 + u_2),
//   u_1 = psi(beta / (1 + beta)) + gamma_E,  u_2 = psi(1 / (1 + beta)) + gamma_E.
#include "engine/interactions/bubble_squeeze.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "engine/core/vec.hpp"

namespace froth {

double digamma(double x) {
  // Up by the recurrence psi(x) = psi(x + 1) - 1/x, then the asymptotic series at y >= 10, whose first
  // omitted term (7/6)/(14 y^14) is below 1e-15 there.
  double shift = 0;
  while (x < 10.0) {
    shift -= 1.0 / x;
    x += 1.0;
  }
  const double inv = 1.0 / x, inv2 = inv * inv;
  const double series =
      inv2 * (1.0 / 12.0 -
              inv2 * (1.0 / 120.0 -
                      inv2 * (1.0 / 252.0 - inv2 * (1.0 / 240.0 - inv2 * (1.0 / 132.0 - inv2 * 691.0 / 32760.0)))));
  return shift + std::log(x) - 0.5 * inv - series;
}

namespace {

double computed_constant(double radius_1, double radius_2) {
  const double s = radius_1 + radius_2;
  const double u_1 = digamma(radius_2 / s) + euler_gamma;
  const double u_2 = digamma(radius_1 / s) + euler_gamma;
  return 2.0 * euler_gamma + std::log(2.0) - 2.0 * u_1 * u_2 / (u_1 + u_2);
}

struct RememberedConstant {
  double radius_1 = NAN, radius_2 = NAN;  // NaN: an empty slot (never equal to a radius)
  double constant = 0;
};

}  // namespace

double bubble_squeeze_constant(double radius_1, double radius_2) {
  // A pair's radii, and so its constant, stay the same for the whole run, but the pair pass asks for
  // it for every lubricated pair of every solve: two digammas were 9 % of a mixed-radius bubble step.
  // A direct-mapped table per thread remembers the pairs last seen (16384 slots, 384 kB: the
  // lubricated pairs of about N 8000). It returns the value computed, so no result depends on it.
  constexpr int slot_bits = 14;
  thread_local std::array<RememberedConstant, std::size_t{1} << slot_bits> remembered;
  const std::uint64_t hash = std::bit_cast<std::uint64_t>(radius_1) * 0x9E3779B97F4A7C15ull ^
                             std::bit_cast<std::uint64_t>(radius_2) * 0xC2B2AE3D27D4EB4Full;
  RememberedConstant& slot = remembered[(hash * 0x94D049BB133111EBull) >> (64 - slot_bits)];
  if (slot.radius_1 != radius_1 || slot.radius_2 != radius_2)
    slot = {radius_1, radius_2, computed_constant(radius_1, radius_2)};
  return slot.constant;
}

double bubble_squeeze_log_and_constant(double radius_1, double radius_2, double gap) {
  const double reduced_radius = radius_1 * radius_2 / (radius_1 + radius_2);
  return std::log(reduced_radius / gap) + bubble_squeeze_constant(radius_1, radius_2);
}

}  // namespace froth
