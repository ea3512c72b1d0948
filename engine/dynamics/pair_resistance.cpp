// Closed form of the pair's Rayleigh function D = 1/2 sum_k c_k |B_k X' + d_k|^2 (physics.md 4) in
// 3x3 blocks, with N = n n^T, P = I - N and S the cross-product matrix of n (S v = n x v). Facts
// used: P S = S P = S, S^T S = P, and W x n = -S W. Levers l_1, l_2 (equal at equal radii) with
// 2 l = l_1 + l_2:
//   squeeze  B = [ n^T,  0,      -n^T,  0      ]   d = -2 l (n.E n)
//   slide    B = [ P,   -l_1 S,  -P,   -l_2 S  ]   d = -2 l P E n
//   pump     B = [ 0,    P,     0,   -P   ]   d = 0
//   twist    B = [ 0,    n^T,   0,   -n^T ]   d = 0
// matrix = sum c_k B_k^T B_k, drive = -sum c_k B_k^T d_k.
#include "engine/dynamics/pair_resistance.hpp"

#include <Eigen/Geometry>

namespace froth {
namespace {

Mat3 cross_matrix(const Vec3& n) {
  Mat3 s;
  s << 0.0, -n.z(), n.y(),  //
      n.z(), 0.0, -n.x(),   //
      -n.y(), n.x(), 0.0;
  return s;
}

}  // namespace

template <int Dof>
PairResistanceBlocks<Dof> pair_resistance_blocks(const LubricationCoefficients& c, const Vec3& n,
                                                 const Mat3& strain_rate) {
  static_assert(Dof == 3 || Dof == 6, "pair_resistance: Dof is 3 (bubbles) or 6 (spheres)");
  PairResistanceBlocks<Dof> out;
  const double l = c.lever;
  const Mat3 N = n * n.transpose();
  const Vec3 En = strain_rate * n;
  // Generalised force on particle 1 from the squeeze drive; particle 2 gets the opposite.
  const Vec3 squeeze_drive = (2.0 * l * c.squeeze * n.dot(En)) * n;

  if constexpr (Dof == 3) {
    out.self_1 = c.squeeze * N;
    out.self_2 = out.self_1;
    out.coupling = -out.self_1;
    out.drive << squeeze_drive, -squeeze_drive;
  } else {
    const Mat3 P = Mat3::Identity() - N;
    const Mat3 S = cross_matrix(n);
    const double l_1 = c.lever_1(), l_2 = c.lever_2();
    const Mat3 UU = c.squeeze * N + c.slide * P;        // U1U1 = U2U2 = UU, U1U2 = -UU
    const Mat3 UW_1 = (-c.slide * l_1) * S;             // U1W1 = UW_1, U2W1 = -UW_1
    const Mat3 UW_2 = (-c.slide * l_2) * S;             // U1W2 = UW_2, U2W2 = -UW_2
    const Mat3 WW_relative = c.pump * P + c.twist * N;  // pump and twist act on W1 - W2
    // The slide acts on l_1 W1 + l_2 W2.
    const Mat3 W11 = (c.slide * l_1 * l_1) * P + WW_relative;
    const Mat3 W22 = (c.slide * l_2 * l_2) * P + WW_relative;
    const Mat3 W12 = (c.slide * l_1 * l_2) * P - WW_relative;
    out.self_1 << UU, UW_1, UW_1.transpose(), W11;
    out.self_2 << UU, -UW_2, -UW_2.transpose(), W22;
    out.coupling << -UU, UW_2, -UW_1.transpose(), W12;

    // Slide drive: force 2 l c_sh P E n on 1, and on sphere i the torque l_i n x (that force).
    const Vec3 slide_drive = (2.0 * l * c.slide) * (En - n * n.dot(En));
    const Vec3 direction = n.cross(slide_drive);
    out.drive << squeeze_drive + slide_drive, l_1 * direction, -squeeze_drive - slide_drive, l_2 * direction;
  }
  return out;
}

template <int Dof>
PairResistance<Dof> pair_resistance(const LubricationCoefficients& c, const Vec3& n,
                                    const Mat3& strain_rate) {
  const PairResistanceBlocks<Dof> blocks = pair_resistance_blocks<Dof>(c, n, strain_rate);
  PairResistance<Dof> out;
  out.matrix << blocks.self_1, blocks.coupling, blocks.coupling.transpose(), blocks.self_2;
  out.drive = blocks.drive;
  return out;
}

template <int Dof>
Eigen::Matrix<double, 2 * Dof, 1> pair_force(const LubricationCoefficients& c, const Vec3& n,
                                             const Mat3& strain_rate, const Eigen::Matrix<double, 2 * Dof, 1>& velocity) {
  static_assert(Dof == 3 || Dof == 6, "pair_force: Dof is 3 (bubbles) or 6 (spheres)");
  const double l = c.lever;
  const Vec3 En = strain_rate * n;
  const Vec3 relative_velocity = velocity.template segment<3>(0) - velocity.template segment<3>(Dof);
  // squeeze: q = n.(U1 - U2) - 2 l n.E n; force -c q n on 1, +c q n on 2.
  const double squeeze = c.squeeze * (n.dot(relative_velocity) - 2.0 * l * n.dot(En));
  Eigen::Matrix<double, 2 * Dof, 1> force;
  force.template segment<3>(0) = -squeeze * n;
  force.template segment<3>(Dof) = squeeze * n;
  if constexpr (Dof == 6) {
    const Vec3 W1 = velocity.template segment<3>(3), W2 = velocity.template segment<3>(9);
    const auto tangential = [&](const Vec3& v) -> Vec3 { return v - n * n.dot(v); };  // P v
    const double l_1 = c.lever_1(), l_2 = c.lever_2();
    // slide: q = P (U1 - U2) - n x (l_1 W1 + l_2 W2) - 2 l P E n, with l_1 W1 + l_2 W2 written as
    // l (W1 + W2) + split (W1 - W2) (the split term is exactly zero at equal radii);
    // B^T q = (P q, l_1 n x q, -P q, l_2 n x q).
    const Vec3 slide = c.slide * (tangential(relative_velocity) - l * n.cross(W1 + W2) -
                                  c.lever_split * n.cross(W1 - W2) - 2.0 * l * tangential(En));
    const Vec3 slide_direction = n.cross(slide);
    // pump: q = P (W1 - W2), B^T q = (0, P q, 0, -P q); twist: q = n.(W1 - W2), B^T q = (0, q n, 0, -q n).
    const Vec3 relative_spin = W1 - W2;
    const Vec3 pump = c.pump * tangential(relative_spin);
    const Vec3 twist = (c.twist * n.dot(relative_spin)) * n;
    force.template segment<3>(0) -= slide;  // q is tangential already: P q = q
    force.template segment<3>(6) += slide;
    force.template segment<3>(3) = -(l_1 * slide_direction) - pump - twist;
    force.template segment<3>(9) = -(l_2 * slide_direction) + pump + twist;
  }
  return force;
}

template Eigen::Matrix<double, 6, 1> pair_force<3>(const LubricationCoefficients&, const Vec3&, const Mat3&,
                                                   const Eigen::Matrix<double, 6, 1>&);
template Eigen::Matrix<double, 12, 1> pair_force<6>(const LubricationCoefficients&, const Vec3&, const Mat3&,
                                                    const Eigen::Matrix<double, 12, 1>&);
template PairResistanceBlocks<3> pair_resistance_blocks<3>(const LubricationCoefficients&, const Vec3&, const Mat3&);
template PairResistanceBlocks<6> pair_resistance_blocks<6>(const LubricationCoefficients&, const Vec3&, const Mat3&);
template PairResistance<3> pair_resistance<3>(const LubricationCoefficients&, const Vec3&, const Mat3&);
template PairResistance<6> pair_resistance<6>(const LubricationCoefficients&, const Vec3&, const Mat3&);

}  // namespace froth
