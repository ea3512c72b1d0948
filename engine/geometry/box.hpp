#pragma once
// Periodic box with Lees-Edwards images for simple shear u = gdot y e_x (physics.md 2).
#include <cmath>

#include "engine/core/vec.hpp"

namespace froth {

class LeesEdwardsBox {
 public:
  // An unbounded box (no images): the squeeze scene.
  static LeesEdwardsBox open();
  LeesEdwardsBox(const Vec3& lengths, double shear_rate);

  bool periodic() const { return periodic_; }
  const Vec3& lengths() const { return lengths_; }
  double volume() const { return lengths_.prod(); }
  double shear_rate() const { return shear_rate_; }
  // Accumulated strain gdot t since the start.
  double strain() const { return strain_; }
  // x shift of the image across +y, in [0, Lx): strain * Ly mod Lx.
  double lees_edwards_offset() const { return offset_; }
  // Equivalent triclinic xy tilt, flipped into [-Lx/2, Lx/2) (LAMMPS `flip yes`).
  double tilt() const;

  void advance(double dt);
  void set_strain(double strain);

  // Minimum-image vector of dx = x2 - x1 including the Lees-Edwards shift. Inline: it runs once per
  // neighbour pair per evaluation and was 4-7 % of a step as an out-of-line call.
  Vec3 minimum_image(Vec3 dx) const {
    if (!periodic_) return dx;
    const double ny = nearest_integer(dx.y() * inverse_lengths_.y());
    dx.x() -= ny * offset_;
    dx.y() -= ny * lengths_.y();
    dx.x() -= nearest_integer(dx.x() * inverse_lengths_.x()) * lengths_.x();
    dx.z() -= nearest_integer(dx.z() * inverse_lengths_.z()) * lengths_.z();
    return dx;
  }

  // std::nearbyint in the default rounding mode, without the library call (the portable build has no
  // SSE4.1 roundsd, so nearbyint is a call through the PLT, three per pair): adding and subtracting
  // 1.5 * 2^52 leaves only the integer part of any |v| < 2^51, rounded to nearest with ties to even,
  // and copysign keeps nearbyint's signed zero. A pair image never needs |v| near 2^51.
  static double nearest_integer(double v) {
    constexpr double shifter = 6755399441055744.0;  // 1.5 * 2^52
    return std::copysign((v + shifter) - shifter, v);
  }
  // Brings x back into [0, L) in every direction, counting boundary crossings in `image`. A crossing
  // of y also shifts x by the current offset, which is added to `lees_edwards_shift`, so the unwrapped
  // position is x + image * L + (lees_edwards_shift, 0, 0).
  void wrap(Vec3& x, Eigen::Vector3i& image, double& lees_edwards_shift) const;

 private:
  Vec3 lengths_{0, 0, 0};
  Vec3 inverse_lengths_{0, 0, 0};  // multiplications instead of divisions in minimum_image
  double shear_rate_ = 0;
  double strain_ = 0;
  double offset_ = 0;
  bool periodic_ = true;
};

}  // namespace froth
