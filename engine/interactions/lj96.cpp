// Lennard-Jones 9-6 (paper Eq. 3.15, LAMMPS lj96/cut). Energy unshifted as in LAMMPS's default, so
// it is zero at r = sigma and jumps to 0 at the cutoff; inside, force = -d energy / dr.
#include <cmath>
#include <memory>

#include "engine/case/case.hpp"
#include "engine/interactions/direct_force.hpp"

namespace froth {
namespace {

class LennardJones96 final : public DirectForceLaw {
 public:
  explicit LennardJones96(const LennardJonesParams& p)
      : four_epsilon_(4.0 * p.epsilon), sigma_(p.sigma), cutoff_(p.cutoff) {}

  double normal_force(double r) const override {
    if (r >= cutoff_) return 0.0;
    const double s3 = cube(sigma_ / r);
    const double s6 = s3 * s3;
    return four_epsilon_ / r * (9.0 * s6 * s3 - 6.0 * s6);
  }
  double energy(double r) const override {
    if (r >= cutoff_) return 0.0;
    const double s3 = cube(sigma_ / r);
    const double s6 = s3 * s3;
    return four_epsilon_ * (s6 * s3 - s6);
  }
  double cutoff() const override { return cutoff_; }
  std::string name() const override { return "lj"; }

 private:
  static double cube(double x) { return x * x * x; }
  double four_epsilon_, sigma_, cutoff_;
};

}  // namespace

std::unique_ptr<DirectForceLaw> make_lj96(const Case& c) {
  if (!c.model.lj || c.model.lj->epsilon == 0.0) return nullptr;
  return std::make_unique<LennardJones96>(*c.model.lj);
}

}  // namespace froth
