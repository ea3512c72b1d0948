// The pair resistance of unequal spheres (two levers l_1 != l_2): the blocks against an independent
// Rayleigh function, symmetry and positive semi-definiteness, Newton's third law and the pair
// torques, frame invariance of the midpoint models, swap symmetry, and the Rayleigh form of `full`
// against Jeffrey and Onishi's tangential functions Y^A, Y^B, Y^C (docs/polydispersity-laws.md).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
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
using testing::Vec12;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

const double a_ref = 1.3, mu = 2.5, gdot = 0.7;
const double a_small = 0.8, a_large = 2.1;  // ratio 2.625, neither at the reference radius

Mat3 shear_strain_rate() {
  Mat3 e = Mat3::Zero();
  e(0, 1) = e(1, 0) = gdot / 2;
  return e;
}

PairGeometry pair_at(double a_1, double a_2, double xi) {
  const double h = xi * (a_1 + a_2) / 2;
  return {a_1 + a_2 + h, h, a_1, a_2};
}

const std::vector<std::string> sphere_models{"full", "lammps"};
const std::vector<double> gaps{0.01, 0.1, 0.4};

// Coefficients of one model for the unequal pair, twist switched on so that its blocks are tested.
LubricationCoefficients unequal_coefficients(const std::string& model, double xi, double a_1 = a_small,
                                             double a_2 = a_large) {
  auto c = make_lubrication_model(sphere_case(model, a_ref, mu))->coefficients(pair_at(a_1, a_2, xi));
  c.twist = 0.37 * c.pump;
  return c;
}

// Independent Rayleigh function with the levers l_1, l_2 written out.
double rayleigh(const LubricationCoefficients& c, const Vec3& n, const Mat3& e, const Vec12& x) {
  const Vec3 u1 = x.segment<3>(0), w1 = x.segment<3>(3), u2 = x.segment<3>(6), w2 = x.segment<3>(9);
  const Mat3 P = Mat3::Identity() - n * n.transpose();
  const double l1 = c.lever + c.lever_split, l2 = c.lever - c.lever_split;
  const double q_squeeze = n.dot(u1 - u2) - (l1 + l2) * n.dot(e * n);
  const Vec3 q_slide = P * (u1 - u2) + (l1 * w1 + l2 * w2).cross(n) - (l1 + l2) * P * e * n;
  const Vec3 q_pump = P * (w1 - w2);
  const double q_twist = n.dot(w1 - w2);
  return 0.5 * (c.squeeze * q_squeeze * q_squeeze + c.slide * q_slide.squaredNorm() +
                c.pump * q_pump.squaredNorm() + c.twist * q_twist * q_twist);
}

Vec12 minus_gradient(const LubricationCoefficients& c, const Vec3& n, const Mat3& e, const Vec12& x) {
  Vec12 g;
  const double h = 1e-4;  // quadratic: central differences exact up to rounding
  for (int i = 0; i < 12; ++i) {
    Vec12 xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    g(i) = -(rayleigh(c, n, e, xp) - rayleigh(c, n, e, xm)) / (2 * h);
  }
  return g;
}

TEST(UnequalPairResistance, ForceIsMinusGradientOfTheTwoLeverRayleighFunction) {
  std::mt19937 rng(21);
  for (const auto& model : sphere_models) {
    for (const double xi : gaps) {
      const auto c = unequal_coefficients(model, xi);
      ASSERT_NE(c.lever_split, 0.0);
      const Vec3 n = random_unit(rng);
      const Mat3 e = random_strain_rate(rng);
      const auto pr = pair_resistance<6>(c, n, e);
      const Vec12 x = random_vector<12>(rng);
      const Vec12 numeric = minus_gradient(c, n, e, x);
      const Vec12 force = pr.drive - pr.matrix * x;
      EXPECT_LT((force - numeric).norm(), 1e-8 * numeric.norm()) << model << " xi=" << xi;
      const Vec12 matrix_free = pair_force<6>(c, n, e, x);
      EXPECT_LT((matrix_free - force).norm(), 1e-12 * force.norm()) << model << " xi=" << xi;
      const Vec12 at_rest = minus_gradient(c, n, e, Vec12::Zero());
      EXPECT_LT((pr.drive - at_rest).norm(), 1e-8 * at_rest.norm()) << model << " xi=" << xi;
    }
  }
}

TEST(UnequalPairResistance, SymmetricPositiveSemiDefinite) {
  std::mt19937 rng(22);
  for (const auto& model : sphere_models) {
    for (const double xi : gaps) {
      const auto pr = pair_resistance<6>(unequal_coefficients(model, xi), random_unit(rng), shear_strain_rate());
      EXPECT_LT((pr.matrix - pr.matrix.transpose()).norm(), 1e-14 * pr.matrix.norm()) << model;
      const Eigen::SelfAdjointEigenSolver<Mat12> eig(pr.matrix);
      EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff()) << model << " xi=" << xi;
      // Rank: squeeze, two slide and two pump directions, twist; null: translations and rotations.
      int positive = 0;
      for (int k = 0; k < 12; ++k) positive += eig.eigenvalues()(k) > 1e-10 * eig.eigenvalues().maxCoeff();
      EXPECT_EQ(positive, 6) << model << " xi=" << xi;
    }
  }
}

// F1 + F2 = 0; the pair's torque about a fixed point: T1 + T2 + (r n) x F2 = (l_1 + l_2 - r) n x F1,
// zero for the midpoint (Jeffrey-Onishi) levers, not for the contact points.
TEST(UnequalPairResistance, NewtonsThirdLawAndThePairTorques) {
  std::mt19937 rng(23);
  for (const auto& model : sphere_models) {
    for (const double xi : gaps) {
      const auto c = unequal_coefficients(model, xi);
      const double r = pair_at(a_small, a_large, xi).r;
      const Vec3 n = random_unit(rng);
      const auto pr = pair_resistance<6>(c, n, random_strain_rate(rng));
      const auto g = testing::split(pr.drive - pr.matrix * random_vector<12>(rng));
      const double scale = g.f1.norm() * r + g.t1.norm() + g.t2.norm();
      EXPECT_LT((g.f1 + g.f2).norm(), 1e-12 * g.f1.norm()) << model;
      const Vec3 imbalance = g.t1 + g.t2 + (r * n).cross(g.f2);
      EXPECT_LT((imbalance - (c.lever_1() + c.lever_2() - r) * n.cross(g.f1)).norm(), 1e-12 * scale) << model;
      if (model == "full") {
        EXPECT_LT(imbalance.norm(), 1e-12 * scale) << xi;
      } else {
        EXPECT_GT(imbalance.norm(), 1e-6 * scale) << "contact levers break it";
      }
    }
  }
}

// With the slide alone each sphere's torque is its own lever times n x F1: l_1 on 1, l_2 on 2.
TEST(UnequalPairResistance, SlideTorqueOfEachSphereIsItsOwnLever) {
  std::mt19937 rng(24);
  for (const auto& model : sphere_models) {
    auto c = unequal_coefficients(model, 0.05);
    c.squeeze = c.pump = c.twist = 0;
    const Vec3 n = random_unit(rng);
    const auto pr = pair_resistance<6>(c, n, random_strain_rate(rng));
    const auto g = testing::split(pr.drive - pr.matrix * random_vector<12>(rng));
    EXPECT_LT((g.t1 - c.lever_1() * n.cross(g.f1)).norm(), 1e-12 * c.lever * g.f1.norm()) << model;
    EXPECT_LT((g.t2 - c.lever_2() * n.cross(g.f1)).norm(), 1e-12 * c.lever * g.f1.norm()) << model;
    EXPECT_GT(std::abs(c.lever_1() - c.lever_2()), 0.1 * c.lever) << model;
  }
}

// A rigid rotation of a pair of unequal spheres about any point produces no force or torque with the
// midpoint models (`full`; bubble `exact` in its squeeze block); the contact points resist it.
TEST(UnequalPairResistance, RigidRotationOfAnUnequalPairIsForceFreeWithTheMidpointLevers) {
  std::mt19937 rng(25);
  for (const double xi : gaps) {
    const double r = pair_at(a_small, a_large, xi).r;
    const Vec3 n = random_unit(rng);
    const Vec3 x1(0.3, -1.1, 2.0), x2 = x1 + r * n;
    const Vec12 x = rigid_motion(x1, x2, random_unit(rng), random_unit(rng));
    const auto full = pair_resistance<6>(unequal_coefficients("full", xi), n, Mat3::Zero());
    EXPECT_LT((full.matrix * x).norm(), 1e-12 * full.matrix.norm() * x.norm()) << xi;
    const auto lammps = pair_resistance<6>(unequal_coefficients("lammps", xi), n, Mat3::Zero());
    EXPECT_GT((lammps.matrix * x).norm(), 1e-8 * lammps.matrix.norm() * x.norm()) << xi;
    // And the drive is the imposed flow seen in full velocities, whatever the origin.
    const Vec3 w_inf(0, 0, -gdot / 2);
    Vec12 flow;
    flow << Vec3(gdot * x1.y(), 0, 0), w_inf, Vec3(gdot * x2.y(), 0, 0), w_inf;
    const auto sheared = pair_resistance<6>(unequal_coefficients("full", xi), n, shear_strain_rate());
    EXPECT_LT((sheared.drive + full.matrix * flow).norm(), 1e-12 * sheared.drive.norm()) << xi;
  }
  const auto bubble = make_lubrication_model(bubble_case("exact", "bubble", a_ref, mu))->coefficients(pair_at(a_small, a_large, 0.05));
  const Vec3 n = random_unit(rng);
  const Vec3 x1(1.0, 2.0, -0.5), x2 = x1 + pair_at(a_small, a_large, 0.05).r * n;
  const Vec12 x = rigid_motion(x1, x2, random_unit(rng), random_unit(rng));
  Vec6 u;
  u << x.segment<3>(0), x.segment<3>(6);
  const auto pr = pair_resistance<3>(bubble, n, Mat3::Zero());
  EXPECT_LT((pr.matrix * u).norm(), 1e-12 * pr.matrix.norm() * u.norm());
}

// Relabelling the pair (1 <-> 2, n -> -n, radii swapped) gives the mirrored generalised forces.
TEST(UnequalPairResistance, SwappingThePairMirrorsTheForces) {
  std::mt19937 rng(26);
  for (const auto& model : sphere_models) {
    const auto make = make_lubrication_model(sphere_case(model, a_ref, mu));
    for (const double xi : gaps) {
      const PairGeometry g = pair_at(a_small, a_large, xi);
      const Vec3 n = random_unit(rng);
      const Mat3 e = random_strain_rate(rng);
      const Vec12 x = random_vector<12>(rng);
      const auto forward = pair_resistance<6>(make->coefficients(g), n, e);
      const auto backward = pair_resistance<6>(make->coefficients({g.r, g.gap, g.radius_2, g.radius_1}), -n, e);
      Vec12 swapped;
      swapped << x.segment<6>(6), x.segment<6>(0);
      const Vec12 f = forward.drive - forward.matrix * x;
      const Vec12 b = backward.drive - backward.matrix * swapped;
      Vec12 b_back;
      b_back << b.segment<6>(6), b.segment<6>(0);
      EXPECT_LT((f - b_back).norm(), 1e-12 * f.norm()) << model << " xi=" << xi;
    }
  }
}

// ---- the Rayleigh form of `full` against Jeffrey and Onishi -------------------------------------
// Townsend's corrected lambda forms (lambda = a_2/a_1, xi = 2h/(a_1 + a_2), L = ln(1/xi)); the
// singular parts only (log and xi log; FLD drops the constants).
struct Tangential {
  double lam;
  double YA11(double xi, double L) const {
    return 4.0 / 15 * lam * (2 + lam + 2 * lam * lam) / std::pow(1 + lam, 3) * L +
           2.0 / 375 * (16 - 45 * lam + 58 * lam * lam - 45 * std::pow(lam, 3) + 16 * std::pow(lam, 4)) /
               std::pow(1 + lam, 3) * xi * L;
  }
  double YB11(double xi, double L) const {
    return -1.0 / 5 * lam * (4 + lam) / std::pow(1 + lam, 2) * L -
           1.0 / 250 * (32 - 33 * lam + 83 * lam * lam + 43 * std::pow(lam, 3)) / std::pow(1 + lam, 2) * xi * L;
  }
  double YC11(double xi, double L) const {
    return 2.0 / 5 * lam / (1 + lam) * L + 1.0 / 125 * (8 + 6 * lam + 33 * lam * lam) / (1 + lam) * xi * L;
  }
  // (1 + lambda)^3 / 8 Y^C_12
  double YC12_scaled(double xi, double L) const {
    return 1.0 / 10 * lam * lam / (1 + lam) * L + 1.0 / 500 * lam * (43 - 24 * lam + 43 * lam * lam) / (1 + lam) * xi * L;
  }
};

// The tangential sector in the frame n = z, translations along x, spins about y: magnitudes of
// force/U1, force/W1, force/W2, torque/W1, torque1/W2, torque/W2 (viscosity mu).
struct Sector {
  double UU, UW1, UW2, W11, W12, W22;
};

Sector jeffrey_onishi_sector(double a_1, double a_2, double xi) {
  const double L = std::log(1 / xi);
  const Tangential one{a_2 / a_1}, two{a_1 / a_2};
  return {.UU = 6 * pi * mu * a_1 * one.YA11(xi, L),
          .UW1 = 4 * pi * mu * a_1 * a_1 * std::abs(one.YB11(xi, L)),
          .UW2 = 4 * pi * mu * a_2 * a_2 * std::abs(two.YB11(xi, L)),
          .W11 = 8 * pi * mu * std::pow(a_1, 3) * one.YC11(xi, L),
          .W12 = 8 * pi * mu * std::pow(a_1, 3) * one.YC12_scaled(xi, L),
          .W22 = 8 * pi * mu * std::pow(a_2, 3) * two.YC11(xi, L)};
}

Sector froth_sector(const LubricationCoefficients& c) {
  const auto pr = pair_resistance<6>(c, Vec3(0, 0, 1), Mat3::Zero());
  const auto& m = pr.matrix;
  return {.UU = m(0, 0), .UW1 = std::abs(m(0, 4)), .UW2 = std::abs(m(0, 10)), .W11 = m(4, 4), .W12 = m(4, 10), .W22 = m(10, 10)};
}

// Every froth entry is L times a polynomial in xi; Jeffrey and Onishi's singular part is L (c_1 + c_2
// xi). They agree through xi L when the difference divided by L is O(xi^2).
TEST(UnequalSphereFull, RayleighFormReproducesJeffreyOnishisTangentialFunctions) {
  const auto model = make_lubrication_model(sphere_case("full", a_ref, mu));
  for (const auto& [a_1, a_2] : std::vector<std::pair<double, double>>{{1.0, 1.0}, {0.7, 1.4}, {1.4, 0.7}, {0.4, 2.0}}) {
    for (const double xi : {1e-3, 1e-2}) {
      const Sector froth = froth_sector(model->coefficients(pair_at(a_1, a_2, xi)));
      const Sector jo = jeffrey_onishi_sector(a_1, a_2, xi);
      const double bound = 10 * xi * xi;
      const std::string what = "a = (" + std::to_string(a_1) + ", " + std::to_string(a_2) + ") xi " + std::to_string(xi);
      EXPECT_LT(std::abs(froth.UU / jo.UU - 1), bound) << "Y^A " << what;
      EXPECT_LT(std::abs(froth.UW1 / jo.UW1 - 1), bound) << "Y^B_11 " << what;
      EXPECT_LT(std::abs(froth.UW2 / jo.UW2 - 1), bound) << "Y^B_22 " << what;
      EXPECT_LT(std::abs(froth.W11 / jo.W11 - 1), bound) << "Y^C_11 " << what;
      EXPECT_LT(std::abs(froth.W12 / jo.W12 - 1), bound) << "Y^C_12 " << what;
      EXPECT_LT(std::abs(froth.W22 / jo.W22 - 1), bound) << "Y^C_22 " << what;
    }
  }
}

// What the geometric midpoint split l_i = r a_i / (a_1 + a_2) would cost (docs/polydispersity-laws.md):
// with the same a_sh the force/spin coupling Y^B_11 comes out 2 (2 + lam + 2 lam^2) / ((1 + lam)(4 + lam))
// times Jeffrey and Onishi's, 33 % too large at lam = 2.
TEST(UnequalSphereFull, GeometricMidpointSplitWouldMissYB) {
  const auto model = make_lubrication_model(sphere_case("full", a_ref, mu));
  const double a_1 = 0.7, a_2 = 1.4, xi = 1e-3;
  LubricationCoefficients c = model->coefficients(pair_at(a_1, a_2, xi));
  c.lever_split = 0.5 * c.lever * 2 * (a_1 - a_2) / (a_1 + a_2);
  const Sector geometric = froth_sector(c);
  const Sector jo = jeffrey_onishi_sector(a_1, a_2, xi);
  const double lam = a_2 / a_1;
  EXPECT_NEAR(jo.UW1 / geometric.UW1, (1 + lam) * (4 + lam) / (2 * (2 + lam + 2 * lam * lam)), 1e-2);
  EXPECT_GT(std::abs(geometric.UW1 / jo.UW1 - 1), 0.3);
}

}  // namespace
}  // namespace froth
