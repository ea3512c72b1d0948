#include <gtest/gtest.h>

#include "engine/geometry/box.hpp"

using froth::LeesEdwardsBox;
using froth::Vec3;

TEST(LeesEdwardsBox, OffsetIsStrainTimesHeightModuloLength) {
  LeesEdwardsBox box(Vec3(10, 8, 6), 2.0);
  box.advance(0.4);  // strain 0.8: shift 6.4
  EXPECT_DOUBLE_EQ(box.strain(), 0.8);
  EXPECT_NEAR(box.lees_edwards_offset(), 6.4, 1e-12);
  EXPECT_NEAR(box.tilt(), -3.6, 1e-12);
  box.advance(0.5);  // strain 1.8: shift 14.4 -> 4.4
  EXPECT_NEAR(box.lees_edwards_offset(), 4.4, 1e-12);
}

TEST(LeesEdwardsBox, MinimumImageAcrossYIncludesTheShift) {
  LeesEdwardsBox box(Vec3(10, 8, 6), 1.0);
  box.set_strain(0.25);  // offset 2
  // Particle 1 near the top, particle 2 near the bottom: 2's image above is shifted by +2 in x.
  const Vec3 x1(5.0, 7.8, 3.0), x2(3.5, 0.1, 3.0);
  const Vec3 dr = box.minimum_image(x2 - x1);
  EXPECT_NEAR(dr.y(), 0.3, 1e-12);
  EXPECT_NEAR(dr.x(), 3.5 + 2.0 - 5.0, 1e-12);
  EXPECT_NEAR(dr.z(), 0.0, 1e-12);
  // Antisymmetric.
  const Vec3 back = box.minimum_image(x1 - x2);
  EXPECT_NEAR((back + dr).norm(), 0.0, 1e-12);
}

TEST(LeesEdwardsBox, WrapAcrossYShiftsXAndRecordsTheShift) {
  LeesEdwardsBox box(Vec3(10, 8, 6), 1.0);
  box.set_strain(0.25);  // offset 2
  Vec3 x(5.0, 8.3, 3.0);
  Eigen::Vector3i image = Eigen::Vector3i::Zero();
  double shift = 0;
  box.wrap(x, image, shift);
  EXPECT_NEAR(x.y(), 0.3, 1e-12);
  EXPECT_NEAR(x.x(), 3.0, 1e-12);
  EXPECT_EQ(image.y(), 1);
  EXPECT_NEAR(shift, 2.0, 1e-12);
  // Unwrapped position is the original.
  const Vec3 unwrapped = x + Vec3(image.x() * 10.0 + shift, image.y() * 8.0, image.z() * 6.0);
  EXPECT_NEAR((unwrapped - Vec3(5.0, 8.3, 3.0)).norm(), 0.0, 1e-12);
}
