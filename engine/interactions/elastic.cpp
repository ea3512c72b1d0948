// Elastic film deflection (paper Eq. 3.14 repaired, physics.md 6). From the onset the film is held at
// h_min and each surface deflects by delta = min((2a + h_min - r)/2, delta_max);
// F = E delta sqrt(a (2 h_min + delta)). Energy = integral of F from r to the onset (zero there,
// continuous, linear beyond the cap), so force = -d energy / dr wherever the law acts.
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "engine/case/case.hpp"
#include "engine/interactions/direct_force.hpp"

namespace froth {
namespace {

class ElasticDeflection final : public DirectForceLaw {
 public:
  ElasticDeflection(const ElasticParams& p, double radius, double h_min)
      : signed_modulus_(p.sign == "published" ? -p.E : p.E),
        radius_(radius),
        h_min_(h_min),
        delta_max_(p.delta_max),
        film_distance_(2.0 * radius + h_min),
        onset_(p.onset == "overlap" ? 2.0 * radius : film_distance_),
        onset_primitive_(primitive(deflection(onset_))) {}

  double normal_force(double r) const override {
    if (r >= onset_) return 0.0;
    return signed_modulus_ * magnitude_per_modulus(std::min(deflection(r), delta_max_));
  }
  double energy(double r) const override {
    if (r >= onset_) return 0.0;
    return signed_modulus_ * (primitive(deflection(r)) - onset_primitive_);
  }
  double cutoff() const override { return onset_; }
  bool at_cap(double r) const override { return r < onset_ && deflection(r) >= delta_max_; }
  std::string name() const override { return "elastic"; }

 private:
  double deflection(double r) const { return 0.5 * (film_distance_ - r); }
  double magnitude_per_modulus(double delta) const {
    return delta * std::sqrt(radius_ * (2.0 * h_min_ + delta));
  }
  // P(delta) = integral over r of F/E, as a function of the uncapped deflection: dr = -2 d delta.
  // Below the cap: 2 int_0^delta d sqrt(a (2 h_min + d)) dd; beyond it the force is constant.
  double primitive(double delta) const {
    const double capped = std::min(delta, delta_max_);
    const double beyond = std::max(delta - delta_max_, 0.0);
    return 2.0 * (uncapped_primitive(capped) - uncapped_primitive(0.0)) +
           2.0 * magnitude_per_modulus(delta_max_) * beyond;
  }
  // int d sqrt(a u) dd with u = 2 h_min + d: sqrt(a) [(2/5) u^(5/2) - (4/3) h_min u^(3/2)].
  double uncapped_primitive(double delta) const {
    const double u = 2.0 * h_min_ + delta;
    const double u32 = u * std::sqrt(u);
    return std::sqrt(radius_) * (0.4 * u32 * u - (4.0 / 3.0) * h_min_ * u32);
  }

  double signed_modulus_, radius_, h_min_, delta_max_, film_distance_, onset_, onset_primitive_;
};

}  // namespace

std::unique_ptr<DirectForceLaw> make_elastic(const Case& c) {
  if (!c.model.elastic || c.model.elastic->E == 0.0) return nullptr;
  const ElasticParams& p = *c.model.elastic;
  if (p.onset != "film" && p.onset != "overlap")
    throw CaseError("model.elastic.onset", "must be film | overlap, not '" + p.onset + "'");
  if (p.sign != "repulsive" && p.sign != "published")
    throw CaseError("model.elastic.sign", "must be repulsive | published, not '" + p.sign + "'");
  return std::make_unique<ElasticDeflection>(p, c.particles.radius, c.model.h_min);
}

}  // namespace froth
