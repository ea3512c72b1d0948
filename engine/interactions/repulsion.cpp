// Sphere contact repulsion, LAMMPS yukawa/colloid: F = A exp(-kappa h), h = r - 2a, for h < range;
// on overlap (h < 0) the same formula grows as exp(kappa |h|). Energy (A/kappa) exp(-kappa h),
// unshifted as in LAMMPS's default; force = -d energy / dr inside the range.
#include <cmath>
#include <memory>

#include "engine/case/case.hpp"
#include "engine/interactions/direct_force.hpp"

namespace froth {
namespace {

class ContactRepulsion final : public DirectForceLaw {
 public:
  ContactRepulsion(const RepulsionParams& p, double radius)
      : strength_(p.strength), kappa_(p.kappa), contact_(2.0 * radius), cutoff_(contact_ + p.range) {}

  double normal_force(double r) const override {
    if (r >= cutoff_) return 0.0;
    return strength_ * std::exp(-kappa_ * (r - contact_));
  }
  double energy(double r) const override {
    if (r >= cutoff_) return 0.0;
    return strength_ / kappa_ * std::exp(-kappa_ * (r - contact_));
  }
  double cutoff() const override { return cutoff_; }
  std::string name() const override { return "repulsion"; }

 private:
  double strength_, kappa_, contact_, cutoff_;
};

}  // namespace

std::unique_ptr<DirectForceLaw> make_repulsion(const Case& c) {
  if (!c.model.repulsion || c.model.repulsion->strength == 0.0) return nullptr;
  if (c.model.repulsion->kappa <= 0.0)
    throw CaseError("model.repulsion.kappa", "must be > 0");
  return std::make_unique<ContactRepulsion>(*c.model.repulsion, c.particles.radius);
}

}  // namespace froth
