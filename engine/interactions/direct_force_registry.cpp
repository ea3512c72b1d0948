// The explicit table of direct force laws, in eta_r_parts order. Each factory returns null when the
// case switches its law off (null or zero strength). Adding a law is one file, one declaration and
// one row here.
#include <array>
#include <memory>
#include <vector>

#include "engine/case/case.hpp"
#include "engine/interactions/direct_force.hpp"

namespace froth {

std::unique_ptr<DirectForceLaw> make_lj96(const Case& c);
std::unique_ptr<DirectForceLaw> make_elastic(const Case& c);
std::unique_ptr<DirectForceLaw> make_repulsion(const Case& c);

namespace {

using DirectForceFactory = std::unique_ptr<DirectForceLaw> (*)(const Case&);

constexpr std::array<DirectForceFactory, 3> direct_force_registry{make_lj96, make_elastic,
                                                                  make_repulsion};

}  // namespace

std::vector<std::unique_ptr<DirectForceLaw>> make_direct_forces(const Case& c) {
  std::vector<std::unique_ptr<DirectForceLaw>> laws;
  for (const DirectForceFactory make : direct_force_registry) {
    if (auto law = make(c)) laws.push_back(std::move(law));
  }
  return laws;
}

}  // namespace froth
