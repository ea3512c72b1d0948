#pragma once
// Direct (non-hydrodynamic) pair forces along n (physics.md 6): positive is repulsive. Each law takes
// the pair's two radii; docs/polydispersity-laws.md states how it scales with them (LJ sigma and
// cutoff by (a_1 + a_2) / (2a), the elastic film by a_1 + a_2 and the reduced radius, the repulsion on
// the surface gap). The one-radius forms are the pair of two reference radii (particles.radius).
#include <memory>
#include <string>
#include <vector>

namespace froth {

struct Case;

class DirectForceLaw {
 public:
  explicit DirectForceLaw(double radius) : radius_(radius) {}
  virtual ~DirectForceLaw() = default;
  // Magnitude along n at centre distance r; > 0 pushes the pair apart.
  virtual double normal_force(double r, double radius_1, double radius_2) const = 0;
  virtual double energy(double r, double radius_1, double radius_2) const = 0;
  // Centre distance beyond which the force is zero. Every law's is affine in the contact distance,
  // cutoff = per_contact_distance (a_1 + a_2) + beyond_contact, which reach() states (the engine
  // culls pairs with it before evaluating any law).
  virtual double cutoff(double radius_1, double radius_2) const = 0;
  struct Reach {
    double per_contact_distance = 0, beyond_contact = 0;
    double at(double contact_distance) const { return per_contact_distance * contact_distance + beyond_contact; }
  };
  virtual Reach reach() const = 0;
  // Whether the pair sits at a cap of the law (the elastic deflection cap); counted by the engine.
  virtual bool at_cap(double /*r*/, double /*radius_1*/, double /*radius_2*/) const { return false; }
  // The JSON/eta_r_parts name: lj | elastic | repulsion.
  virtual std::string name() const = 0;

  // Two particles of the reference radius.
  double normal_force(double r) const { return normal_force(r, radius_, radius_); }
  double energy(double r) const { return energy(r, radius_, radius_); }
  double cutoff() const { return cutoff(radius_, radius_); }
  bool at_cap(double r) const { return at_cap(r, radius_, radius_); }
  double reference_radius() const { return radius_; }

 protected:
  // (a_1 + a_2) / (2a): exactly 1 for two reference radii.
  double pair_scale(double radius_1, double radius_2) const {
    const double sum = radius_1 + radius_2;
    return sum == 2.0 * radius_ ? 1.0 : sum / (2.0 * radius_);
  }

 private:
  double radius_;
};

// The registry: every direct force law the resolved case switches on (none for null or zero strength).
std::vector<std::unique_ptr<DirectForceLaw>> make_direct_forces(const Case& c);

}  // namespace froth
