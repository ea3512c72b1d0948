// Lennard-Jones 9-6 (paper Eq. 3.15, LAMMPS lj96/cut). Energy unshifted as in LAMMPS's default, so
// it is zero at r = sigma and jumps to 0 at the cutoff; inside, force = -d energy / dr.
// Unequal radii (docs/polydispersity-laws.md): sigma and the cutoff scale with the pair's mean
// diameter, sigma_12 = sigma (a_1 + a_2) / (2a), cutoff_12 = cutoff (a_1 + a_2) / (2a); epsilon is
// unchanged.
#include <cmath>
#include <memory>

#include "engine/case/case.hpp"
#include "engine/interactions/direct_force.hpp"

namespace froth {
namespace {

class LennardJones96 final : public DirectForceLaw {
 public:
  LennardJones96(const LennardJonesParams& p, double radius)
      : DirectForceLaw(radius), four_epsilon_(4.0 * p.epsilon), sigma_(p.sigma), cutoff_(p.cutoff) {}

  double normal_force(double r, double radius_1, double radius_2) const override {
    const double scale = pair_scale(radius_1, radius_2);
    if (r >= cutoff_ * scale) return 0.0;
    const double s3 = cube(sigma_ * scale / r);
    const double s6 = s3 * s3;
    return four_epsilon_ / r * (9.0 * s6 * s3 - 6.0 * s6);
  }
  double energy(double r, double radius_1, double radius_2) const override {
    const double scale = pair_scale(radius_1, radius_2);
    if (r >= cutoff_ * scale) return 0.0;
    const double s3 = cube(sigma_ * scale / r);
    const double s6 = s3 * s3;
    return four_epsilon_ * (s6 * s3 - s6);
  }
  double cutoff(double radius_1, double radius_2) const override { return cutoff_ * pair_scale(radius_1, radius_2); }
  Reach reach() const override { return {.per_contact_distance = cutoff_ / (2.0 * reference_radius())}; }
  std::string name() const override { return "lj"; }

 private:
  static double cube(double x) { return x * x * x; }
  double four_epsilon_, sigma_, cutoff_;
};

}  // namespace

std::unique_ptr<DirectForceLaw> make_lj96(const Case& c) {
  if (!c.model.lj || c.model.lj->epsilon == 0.0) return nullptr;
  return std::make_unique<LennardJones96>(*c.model.lj, c.particles.radius);
}

}  // namespace froth
