#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "engine/dynamics/pair_resistance.hpp"
#include "tests/interactions/interaction_fixtures.hpp"
#include "tests/interactions/pair_test_helpers.hpp"

namespace froth {
namespace {

using testing::bubble_case;
using testing::random_strain_rate;
using testing::random_unit;
using testing::random_vector;
using testing::rigid_motion;
using testing::sphere_case;
using testing::split;
using testing::Vec12;
using Vec6 = Eigen::Matrix<double, 6, 1>;

const double a = 1.3, mu = 2.5, gdot = 0.7;

Mat3 shear_strain_rate() {
  Mat3 e = Mat3::Zero();
  e(0, 1) = e(1, 0) = gdot / 2;
  return e;
}

// Sphere coefficients of one model at gap xi a, all four terms switched on (twist too, which no
// model uses yet, so that its blocks are tested).
LubricationCoefficients sphere_coefficients(const std::string& model, double xi) {
  auto c = make_lubrication_model(sphere_case(model, a, mu))->coefficients((2 + xi) * a, xi * a);
  c.twist = 0.37 * c.pump;
  return c;
}

// Independent Rayleigh function, straight from the table of physics.md 4.
double rayleigh(const LubricationCoefficients& c, const Vec3& n, const Mat3& e, const Vec12& x) {
  const Vec3 u1 = x.segment<3>(0), w1 = x.segment<3>(3), u2 = x.segment<3>(6), w2 = x.segment<3>(9);
  const Mat3 P = Mat3::Identity() - n * n.transpose();
  const double l = c.lever;
  const double q_squeeze = n.dot(u1 - u2) - 2 * l * n.dot(e * n);
  const Vec3 q_slide = P * (u1 - u2) + l * (w1 + w2).cross(n) - 2 * l * P * e * n;
  const Vec3 q_pump = P * (w1 - w2);
  const double q_twist = n.dot(w1 - w2);
  return 0.5 * (c.squeeze * q_squeeze * q_squeeze + c.slide * q_slide.squaredNorm() +
                c.pump * q_pump.squaredNorm() + c.twist * q_twist * q_twist);
}

double rayleigh_squeeze_only(const LubricationCoefficients& c, const Vec3& n, const Mat3& e,
                             const Vec6& x) {
  const double q = n.dot(x.segment<3>(0) - x.segment<3>(3)) - 2 * c.lever * n.dot(e * n);
  return 0.5 * c.squeeze * q * q;
}

template <int Rows, class D>
Eigen::Matrix<double, Rows, 1> minus_gradient(const D& rayleigh_of, const Eigen::Matrix<double, Rows, 1>& x) {
  Eigen::Matrix<double, Rows, 1> g;
  const double h = 1e-4;  // D is quadratic: central differences are exact up to rounding
  for (int i = 0; i < Rows; ++i) {
    auto xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    g(i) = -(rayleigh_of(xp) - rayleigh_of(xm)) / (2 * h);
  }
  return g;
}

const std::vector<std::string> sphere_models{"full", "lammps", "published"};
const std::vector<double> gaps{0.01, 0.1, 0.4};

TEST(PairResistance, ForceIsMinusGradientOfTheRayleighFunction) {
  std::mt19937 rng(11);
  for (const auto& model : sphere_models) {
    for (const double xi : gaps) {
      const auto c = sphere_coefficients(model, xi);
      const Vec3 n = random_unit(rng);
      const Mat3 e = random_strain_rate(rng);
      const auto pr = pair_resistance<6>(c, n, e);
      const Vec12 x = random_vector<12>(rng);
      const Vec12 numeric = minus_gradient<12>([&](const Vec12& y) { return rayleigh(c, n, e, y); }, x);
      const Vec12 force = pr.drive - pr.matrix * x;
      EXPECT_LT((force - numeric).norm(), 1e-8 * numeric.norm()) << model << " xi=" << xi;
      // The explicit integrator's matrix-free force is the same force.
      const Vec12 matrix_free = pair_force<6>(c, n, e, x);
      EXPECT_LT((matrix_free - force).norm(), 1e-12 * force.norm()) << model << " xi=" << xi;
      EXPECT_LT((matrix_free - numeric).norm(), 1e-8 * numeric.norm()) << model << " xi=" << xi;
      // The drive alone is the force at X' = 0.
      const Vec12 at_rest = minus_gradient<12>([&](const Vec12& y) { return rayleigh(c, n, e, y); },
                                               Vec12::Zero().eval());
      EXPECT_LT((pr.drive - at_rest).norm(), 1e-8 * at_rest.norm()) << model << " xi=" << xi;
    }
  }
}

// The explicit integrator's matrix-free force for a bubble pair (squeeze only): the blocks' drive - R X'.
// (Spheres: ForceIsMinusGradientOfTheRayleighFunction checks it for every model and gap.)
TEST(PairForce, EqualsTheBlocksForceForBubbles) {
  std::mt19937 rng(19);
  const auto bubble = make_lubrication_model(bubble_case("exact", "bubble", a, mu))->coefficients(2.05 * a, 0.05 * a);
  const Vec3 n = random_unit(rng);
  const Mat3 e = random_strain_rate(rng);
  const Vec6 x = random_vector<6>(rng);
  const auto pr = pair_resistance<3>(bubble, n, e);
  const Vec6 blocks_force = pr.drive - pr.matrix * x;
  EXPECT_LT((pair_force<3>(bubble, n, e, x) - blocks_force).norm(), 1e-12 * blocks_force.norm());
}

TEST(PairResistance, SqueezeOnlyBlockForBubbles) {
  std::mt19937 rng(12);
  for (const std::string squeeze : {"exact", "published"}) {
    auto c = make_lubrication_model(bubble_case(squeeze, "bubble", a, mu))->coefficients(2.05 * a, 0.05 * a);
    const Vec3 n = random_unit(rng);
    const Mat3 e = random_strain_rate(rng);
    const auto pr = pair_resistance<3>(c, n, e);
    const Vec6 x = random_vector<6>(rng);
    const Vec6 numeric =
        minus_gradient<6>([&](const Vec6& y) { return rayleigh_squeeze_only(c, n, e, y); }, x);
    EXPECT_LT((pr.drive - pr.matrix * x - numeric).norm(), 1e-8 * numeric.norm()) << squeeze;
    // Slide, pump and twist do not exist for 3 unknowns per particle.
    c.slide = 5.0;
    c.pump = 3.0;
    c.twist = 1.0;
    const auto with_rotation = pair_resistance<3>(c, n, e);
    EXPECT_EQ(with_rotation.matrix, pr.matrix);
    EXPECT_EQ(with_rotation.drive, pr.drive);
  }
}

TEST(PairResistance, SymmetricPositiveSemiDefinite) {
  std::mt19937 rng(13);
  for (const auto& model : sphere_models) {
    for (const double xi : gaps) {
      const auto pr = pair_resistance<6>(sphere_coefficients(model, xi), random_unit(rng), shear_strain_rate());
      EXPECT_LT((pr.matrix - pr.matrix.transpose()).norm(), 1e-14 * pr.matrix.norm());
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(pr.matrix);
      EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff()) << model;
      EXPECT_GT(eig.eigenvalues().maxCoeff(), 0.0);
    }
  }
  const auto c = make_lubrication_model(bubble_case("exact", "bubble", a, mu))->coefficients(2.01 * a, 0.01 * a);
  const auto pr = pair_resistance<3>(c, random_unit(rng), shear_strain_rate());
  EXPECT_EQ(pr.matrix, pr.matrix.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(pr.matrix);
  EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff());
}

TEST(PairResistance, NewtonsThirdLawAndAngularMomentumBalance) {
  std::mt19937 rng(14);
  for (const auto& model : sphere_models) {
    for (const double xi : gaps) {
      const auto c = sphere_coefficients(model, xi);
      const double r = (2 + xi) * a;
      const Vec3 n = random_unit(rng);
      const auto pr = pair_resistance<6>(c, n, random_strain_rate(rng));
      const auto g = split(pr.drive - pr.matrix * random_vector<12>(rng));
      const double scale = g.f1.norm() * r + g.t1.norm();
      EXPECT_LT((g.f1 + g.f2).norm(), 1e-12 * g.f1.norm()) << model;
      // Total torque about the midpoint: T1 + T2 + (r n) x F2 = (2 l - r) n x F1, zero for l = r/2.
      const Vec3 imbalance = g.t1 + g.t2 + (r * n).cross(g.f2);
      EXPECT_LT((imbalance - (2 * c.lever - r) * n.cross(g.f1)).norm(), 1e-12 * scale) << model;
      if (model == "full") {
        EXPECT_LT(imbalance.norm(), 1e-12 * scale);
      }
      if (model != "full") {
        EXPECT_GT(imbalance.norm(), 1e-6 * scale) << "contact lever breaks it";
      }
    }
  }
}

TEST(PairResistance, SlideTorqueIsLeverTimesNormalCrossForce) {
  std::mt19937 rng(15);
  for (const auto& model : sphere_models) {
    auto c = sphere_coefficients(model, 0.05);
    c.squeeze = c.pump = c.twist = 0;
    const Vec3 n = random_unit(rng);
    const auto pr = pair_resistance<6>(c, n, random_strain_rate(rng));
    const auto g = split(pr.drive - pr.matrix * random_vector<12>(rng));
    EXPECT_LT((g.t1 - c.lever * n.cross(g.f1)).norm(), 1e-12 * c.lever * g.f1.norm()) << model;
    EXPECT_LT((g.t2 - c.lever * n.cross(g.f1)).norm(), 1e-12 * c.lever * g.f1.norm()) << model;
  }
}

TEST(PairResistance, RigidTranslationDissipatesNothingForAnyModel) {
  std::mt19937 rng(16);
  for (const auto& model : sphere_models) {
    const auto pr = pair_resistance<6>(sphere_coefficients(model, 0.02), random_unit(rng), Mat3::Zero());
    const Vec12 x = rigid_motion(Vec3::Zero(), Vec3::Zero(), random_unit(rng), Vec3::Zero());
    EXPECT_LT((pr.matrix * x).norm(), 1e-12 * pr.matrix.norm()) << model;
    EXPECT_EQ(pr.drive.norm(), 0.0);
  }
}

TEST(PairResistance, RigidRotationDissipatesNothingWithTheMidpointLever) {
  std::mt19937 rng(17);
  for (const double xi : gaps) {
    const double r = (2 + xi) * a;
    const Vec3 n = random_unit(rng);
    const Vec3 x1(0.3, -1.1, 2.0), x2 = x1 + r * n;
    const Vec12 x = rigid_motion(x1, x2, random_unit(rng), random_unit(rng));
    const auto full = pair_resistance<6>(sphere_coefficients("full", xi), n, Mat3::Zero());
    EXPECT_LT((full.matrix * x).norm(), 1e-12 * full.matrix.norm() * x.norm()) << xi;
    EXPECT_LT(std::abs(x.dot(full.matrix * x)), 1e-12 * full.matrix.norm() * x.squaredNorm());
    // The contact lever (stock LAMMPS) resists a rigid rotation: O(h) dissipation.
    const auto lammps = pair_resistance<6>(sphere_coefficients("lammps", xi), n, Mat3::Zero());
    EXPECT_GT(x.dot(lammps.matrix * x), 1e-8 * lammps.matrix.norm() * x.squaredNorm()) << xi;
  }
}

// Full velocities of the imposed flow at the two particles: u_inf = gdot y e_x, w_inf = -(gdot/2) e_z.
Vec12 imposed_flow(const Vec3& x1, const Vec3& x2) {
  const Vec3 w_inf(0, 0, -gdot / 2);
  Vec12 x;
  x << Vec3(gdot * x1.y(), 0, 0), w_inf, Vec3(gdot * x2.y(), 0, 0), w_inf;
  return x;
}

TEST(PairResistance, MidpointLeverDriveIsTheImposedFlowSeenInFullVelocities) {
  // With l = r/2, q(X'; E_inf) = q(X' + X_inf; 0): the drive is -R X_inf, whatever the frame origin.
  std::mt19937 rng(18);
  for (const double xi : gaps) {
    const double r = (2 + xi) * a;
    const Vec3 n = random_unit(rng);
    const Vec3 x1 = 3.0 * random_vector<3>(rng), x2 = x1 + r * n;
    const auto c = sphere_coefficients("full", xi);
    const auto pr = pair_resistance<6>(c, n, shear_strain_rate());
    const Vec12 expected = -pair_resistance<6>(c, n, Mat3::Zero()).matrix * imposed_flow(x1, x2);
    EXPECT_LT((pr.drive - expected).norm(), 1e-12 * pr.drive.norm()) << xi;
    EXPECT_GT(pr.drive.norm(), 0.0);
  }
  // Bubbles `exact` (l = r/2): the same statement for the squeeze block.
  const auto c = make_lubrication_model(bubble_case("exact", "bubble", a, mu))->coefficients(2.1 * a, 0.1 * a);
  const Vec3 n = random_unit(rng);
  const Vec3 x1(1.0, 2.0, -0.5), x2 = x1 + 2.1 * a * n;
  const Vec12 flow = imposed_flow(x1, x2);
  Vec6 u_inf;
  u_inf << flow.segment<3>(0), flow.segment<3>(6);
  const auto pr = pair_resistance<3>(c, n, shear_strain_rate());
  const Vec6 expected = -pair_resistance<3>(c, n, Mat3::Zero()).matrix * u_inf;
  EXPECT_LT((pr.drive - expected).norm(), 1e-12 * pr.drive.norm());
}

TEST(PairResistance, SqueezeDrivePullsAnExtendingPairTogether) {
  // Extension along n (n.E n > 0): the flow separates the pair, lubrication pulls 1 towards 2.
  const Vec3 n(1, 0, 0);
  Mat3 e = Mat3::Zero();
  e(0, 0) = 0.4;
  e(1, 1) = -0.4;
  LubricationCoefficients c{.squeeze = 3.0, .lever = 0.9};
  const auto pr = pair_resistance<6>(c, n, e);
  EXPECT_NEAR(pr.drive(0), 2 * 0.9 * 3.0 * 0.4, 1e-14);
  EXPECT_NEAR(pr.drive(6), -2 * 0.9 * 3.0 * 0.4, 1e-14);
}

}  // namespace
}  // namespace froth
