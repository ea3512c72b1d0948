// Sphere contact repulsion, LAMMPS yukawa/colloid: F = A exp(-kappa h), h = r - (a_1 + a_2) the
// surface gap, for h < range; on overlap (h < 0) the same formula grows as exp(kappa |h|). Energy
// (A/kappa) exp(-kappa h), unshifted as in LAMMPS's default; force = -d energy / dr inside the range.
// Unequal radii (docs/polydispersity-laws.md): the same law on the pair's gap, strength, kappa and
// range unchanged (as yukawa/colloid does with per-particle radii).
#include <cmath>
#include <memory>

#include "engine/case/case.hpp"
#include "engine/interactions/direct_force.hpp"

namespace froth {
namespace {

class ContactRepulsion final : public DirectForceLaw {
 public:
  ContactRepulsion(const RepulsionParams& p, double radius)
      : DirectForceLaw(radius), strength_(p.strength), kappa_(p.kappa), range_(p.range) {}

  double normal_force(double r, double radius_1, double radius_2) const override {
    const double contact = radius_1 + radius_2;
    if (r >= contact + range_) return 0.0;
    return strength_ * std::exp(-kappa_ * (r - contact));
  }
  double energy(double r, double radius_1, double radius_2) const override {
    const double contact = radius_1 + radius_2;
    if (r >= contact + range_) return 0.0;
    return strength_ / kappa_ * std::exp(-kappa_ * (r - contact));
  }
  double cutoff(double radius_1, double radius_2) const override { return radius_1 + radius_2 + range_; }
  Reach reach() const override { return {.per_contact_distance = 1.0, .beyond_contact = range_}; }
  std::string name() const override { return "repulsion"; }

 private:
  double strength_, kappa_, range_;
};

}  // namespace

std::unique_ptr<DirectForceLaw> make_repulsion(const Case& c) {
  if (!c.model.repulsion || c.model.repulsion->strength == 0.0) return nullptr;
  if (c.model.repulsion->kappa <= 0.0)
    throw CaseError("model.repulsion.kappa", "must be > 0");
  return std::make_unique<ContactRepulsion>(*c.model.repulsion, c.particles.radius);
}

}  // namespace froth
