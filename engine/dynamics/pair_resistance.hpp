#pragma once
// Turns a pair's lubrication coefficients into its block of R_lub and its drive (physics.md 3-4):
// the Hessian and minus the gradient at X' = 0 of the Rayleigh function D = 1/2 sum_k c_k |q_k|^2.
#include <Eigen/Core>

#include "engine/core/vec.hpp"
#include "engine/interactions/lubrication.hpp"

namespace froth {

// Dof = 3 (bubbles: U') or 6 (spheres: U', W'). Unknowns ordered (X'_1, X'_2), each (U, W).
template <int Dof>
struct PairResistance {
  Eigen::Matrix<double, 2 * Dof, 2 * Dof> matrix;  // symmetric positive semi-definite
  Eigen::Matrix<double, 2 * Dof, 1> drive;         // generalised force on (1, 2) at X' = 0
};

// The same resistance in the blocks the assembly stores: R_11, R_22 and R_12 (R_21 = R_12^T).
// Built directly, without the full matrix: the assembly runs once per lubricated pair per solve.
template <int Dof>
struct PairResistanceBlocks {
  Eigen::Matrix<double, Dof, Dof> self_1, self_2, coupling;
  Eigen::Matrix<double, 2 * Dof, 1> drive;
};

// n: unit vector from 1 to 2; strain_rate: E_inf. The pair's generalised force at X' is
// drive - matrix * X'.
template <int Dof>
PairResistanceBlocks<Dof> pair_resistance_blocks(const LubricationCoefficients& c, const Vec3& n,
                                                 const Mat3& strain_rate);
template <int Dof>
PairResistance<Dof> pair_resistance(const LubricationCoefficients& c, const Vec3& n,
                                    const Mat3& strain_rate);

// The pair's generalised force drive - R X' at its velocities X' = (X'_1, X'_2), straight from the
// Rayleigh form f = -sum_k c_k B_k^T (B_k X' + d_k), without the blocks: the explicit integrator needs
// only this, once per pair per step. Equal to the blocks' drive - matrix * X' up to rounding.
template <int Dof>
Eigen::Matrix<double, 2 * Dof, 1> pair_force(const LubricationCoefficients& c, const Vec3& n,
                                             const Mat3& strain_rate, const Eigen::Matrix<double, 2 * Dof, 1>& velocity);

extern template PairResistanceBlocks<3> pair_resistance_blocks<3>(const LubricationCoefficients&, const Vec3&,
                                                                  const Mat3&);
extern template PairResistanceBlocks<6> pair_resistance_blocks<6>(const LubricationCoefficients&, const Vec3&,
                                                                  const Mat3&);

extern template Eigen::Matrix<double, 6, 1> pair_force<3>(const LubricationCoefficients&, const Vec3&, const Mat3&,
                                                          const Eigen::Matrix<double, 6, 1>&);
extern template Eigen::Matrix<double, 12, 1> pair_force<6>(const LubricationCoefficients&, const Vec3&, const Mat3&,
                                                           const Eigen::Matrix<double, 12, 1>&);

extern template PairResistance<3> pair_resistance<3>(const LubricationCoefficients&, const Vec3&,
                                                     const Mat3&);
extern template PairResistance<6> pair_resistance<6>(const LubricationCoefficients&, const Vec3&,
                                                     const Mat3&);

}  // namespace froth
