#pragma once
// Turns a pair's lubrication coefficients into its block of R_lub and its drive (physics.md 3-4):
// the Hessian and minus the gradient at X' = 0 of the Rayleigh function D = 1/2 sum_k c_k |q_k|^2.
#include <Eigen/Core>
#include <Eigen/Geometry>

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

// Closed form of the pair's Rayleigh function D = 1/2 sum_k c_k |B_k X' + d_k|^2 (physics.md 4) in
// 3x3 blocks, with N = n n^T, P = I - N and S the cross-product matrix of n (S v = n x v). Facts
// used: P S = S P = S, S^T S = P, and W x n = -S W. Levers l_1, l_2 (equal at equal radii) with
// 2 l = l_1 + l_2:
//   squeeze  B = [ n^T,  0,      -n^T,  0      ]   d = -2 l (n.E n)
//   slide    B = [ P,   -l_1 S,  -P,   -l_2 S  ]   d = -2 l P E n
//   pump     B = [ 0,    P,     0,   -P   ]   d = 0
//   twist    B = [ 0,    n^T,   0,   -n^T ]   d = 0
// matrix = sum c_k B_k^T B_k, drive = -sum c_k B_k^T d_k.
//
// The pair's resistance handed out as 3x3 pieces, so an assembly can add each straight into place
// instead of copying 6x6 temporaries (for spheres they were 960 bytes per pair per solve). The one
// place the blocks' formula lives (pair_resistance.cpp derives it); pair_resistance_blocks collects
// the same pieces. A Sink provides:
//   self(body, row, col, piece)   piece (row, col) of R_11 (body 0) or R_22 (body 1)
//   coupling(row, col, piece)     piece (row, col) of R_12
//   drive(vector)                 the generalised force on (1, 2) at X' = 0
// with row, col 0 (U) or 1 (W); bubbles (Dof 3) have only the pieces (0, 0).
template <int Dof, class Sink>
void visit_pair_resistance(const LubricationCoefficients& c, const Vec3& n, const Mat3& strain_rate, Sink& sink) {
  static_assert(Dof == 3 || Dof == 6, "pair_resistance: Dof is 3 (bubbles) or 6 (spheres)");
  const double l = c.lever;
  const Mat3 N = n * n.transpose();
  const Vec3 En = strain_rate * n;
  // Generalised force on particle 1 from the squeeze drive; particle 2 gets the opposite.
  const Vec3 squeeze_drive = (2.0 * l * c.squeeze * n.dot(En)) * n;
  Eigen::Matrix<double, 2 * Dof, 1> drive;
  if constexpr (Dof == 3) {
    const Mat3 squeeze = c.squeeze * N;
    sink.self(0, 0, 0, squeeze);
    sink.self(1, 0, 0, squeeze);
    sink.coupling(0, 0, -squeeze);
    drive << squeeze_drive, -squeeze_drive;
  } else {
    const Mat3 P = Mat3::Identity() - N;
    Mat3 S;  // the cross-product matrix of n: S v = n x v
    S << 0.0, -n.z(), n.y(), n.z(), 0.0, -n.x(), -n.y(), n.x(), 0.0;
    const double l_1 = c.lever_1(), l_2 = c.lever_2();
    const Mat3 UU = c.squeeze * N + c.slide * P;        // U1U1 = U2U2 = UU, U1U2 = -UU
    const Mat3 UW_1 = (-c.slide * l_1) * S;             // U1W1 = UW_1, U2W1 = -UW_1
    const Mat3 UW_2 = (-c.slide * l_2) * S;             // U1W2 = UW_2, U2W2 = -UW_2
    const Mat3 WW_relative = c.pump * P + c.twist * N;  // pump and twist act on W1 - W2
    // The slide acts on l_1 W1 + l_2 W2.
    const Mat3 W11 = (c.slide * l_1 * l_1) * P + WW_relative;
    const Mat3 W22 = (c.slide * l_2 * l_2) * P + WW_relative;
    const Mat3 W12 = (c.slide * l_1 * l_2) * P - WW_relative;
    sink.self(0, 0, 0, UU);
    sink.self(0, 0, 1, UW_1);
    sink.self(0, 1, 0, UW_1.transpose());
    sink.self(0, 1, 1, W11);
    sink.self(1, 0, 0, UU);
    sink.self(1, 0, 1, -UW_2);
    sink.self(1, 1, 0, -UW_2.transpose());
    sink.self(1, 1, 1, W22);
    sink.coupling(0, 0, -UU);
    sink.coupling(0, 1, UW_2);
    sink.coupling(1, 0, -UW_1.transpose());
    sink.coupling(1, 1, W12);
    // Slide drive: force 2 l c_sh P E n on 1, and on sphere i the torque l_i n x (that force).
    const Vec3 slide_drive = (2.0 * l * c.slide) * (En - n * n.dot(En));
    const Vec3 direction = n.cross(slide_drive);
    drive << squeeze_drive + slide_drive, l_1 * direction, -squeeze_drive - slide_drive, l_2 * direction;
  }
  sink.drive(drive);
}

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
