#pragma once
// Direct (non-hydrodynamic) pair forces along n (physics.md 6): positive is repulsive.
#include <memory>
#include <string>
#include <vector>

namespace froth {

struct Case;

class DirectForceLaw {
 public:
  virtual ~DirectForceLaw() = default;
  // Magnitude along n at centre distance r; > 0 pushes the pair apart.
  virtual double normal_force(double r) const = 0;
  virtual double energy(double r) const = 0;
  // Centre distance beyond which the force is zero.
  virtual double cutoff() const = 0;
  // Whether the pair sits at a cap of the law (the elastic deflection cap); counted by the engine.
  virtual bool at_cap(double /*r*/) const { return false; }
  // The JSON/eta_r_parts name: lj | elastic | repulsion.
  virtual std::string name() const = 0;
};

// The registry: every direct force law the resolved case switches on (none for null or zero strength).
std::vector<std::unique_ptr<DirectForceLaw>> make_direct_forces(const Case& c);

}  // namespace froth
