// Builds the pair blocks from the pieces of visit_pair_resistance (pair_resistance.hpp, which derives
// them), and the pair force of the explicit integrator straight from the Rayleigh form.
#include "engine/dynamics/pair_resistance.hpp"

namespace froth {
namespace {

// Collects visit_pair_resistance's pieces into the three blocks and the drive.
template <int Dof>
struct BlocksSink {
  PairResistanceBlocks<Dof>& out;
  void self(int body, int row, int col, const Mat3& piece) {
    (body == 0 ? out.self_1 : out.self_2).template block<3, 3>(3 * row, 3 * col) = piece;
  }
  void coupling(int row, int col, const Mat3& piece) { out.coupling.template block<3, 3>(3 * row, 3 * col) = piece; }
  void drive(const Eigen::Matrix<double, 2 * Dof, 1>& drive) { out.drive = drive; }
};

}  // namespace

template <int Dof>
PairResistanceBlocks<Dof> pair_resistance_blocks(const LubricationCoefficients& c, const Vec3& n,
                                                 const Mat3& strain_rate) {
  PairResistanceBlocks<Dof> out;
  BlocksSink<Dof> sink{out};
  visit_pair_resistance<Dof>(c, n, strain_rate, sink);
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
