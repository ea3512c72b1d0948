#include "engine/geometry/box.hpp"

namespace froth {

LeesEdwardsBox LeesEdwardsBox::open() {
  LeesEdwardsBox box(Vec3::Constant(INFINITY), 0.0);
  box.periodic_ = false;
  return box;
}

LeesEdwardsBox::LeesEdwardsBox(const Vec3& lengths, double shear_rate)
    : lengths_(lengths), inverse_lengths_(lengths.cwiseInverse()), shear_rate_(shear_rate) {}

double LeesEdwardsBox::tilt() const {
  double t = offset_;
  if (t >= 0.5 * lengths_.x()) t -= lengths_.x();
  return t;
}

void LeesEdwardsBox::advance(double dt) { set_strain(strain_ + shear_rate_ * dt); }

void LeesEdwardsBox::set_strain(double strain) {
  strain_ = strain;
  if (!periodic_) return;
  offset_ = std::fmod(strain_ * lengths_.y(), lengths_.x());
  if (offset_ < 0) offset_ += lengths_.x();
}

void LeesEdwardsBox::wrap(Vec3& x, Eigen::Vector3i& image, double& lees_edwards_shift) const {
  if (!periodic_) return;
  const double ny = std::floor(x.y() / lengths_.y());
  if (ny != 0) {
    x.y() -= ny * lengths_.y();
    x.x() -= ny * offset_;
    lees_edwards_shift += ny * offset_;
    image.y() += static_cast<int>(ny);
  }
  for (int d : {0, 2}) {
    const double nd = std::floor(x[d] / lengths_[d]);
    if (nd != 0) {
      x[d] -= nd * lengths_[d];
      image[d] += static_cast<int>(nd);
    }
  }
  // Rounding can leave x == L exactly; keep the half-open interval.
  for (int d = 0; d < 3; ++d)
    if (x[d] >= lengths_[d]) x[d] -= lengths_[d];
}

}  // namespace froth
