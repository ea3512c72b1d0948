#pragma once
// Random geometry and the 12-vector bookkeeping shared by the pair-resistance tests.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>

#include "engine/core/vec.hpp"

namespace froth::testing {

using Vec12 = Eigen::Matrix<double, 12, 1>;

inline Mat3 random_strain_rate(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Mat3 m;
  for (int i = 0; i < 9; ++i) m(i) = g(rng);
  return (m + m.transpose()) / 2;
}

inline Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return Vec3(g(rng), g(rng), g(rng)).normalized();
}

template <int Rows>
Eigen::Matrix<double, Rows, 1> random_vector(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Matrix<double, Rows, 1> v;
  for (int i = 0; i < Rows; ++i) v(i) = g(rng);
  return v;
}

// A sphere pair's generalised force (F1, T1, F2, T2).
struct Generalised {
  Vec3 f1, t1, f2, t2;
};

inline Generalised split(const Vec12& v) { return {v.segment<3>(0), v.segment<3>(3), v.segment<3>(6), v.segment<3>(9)}; }

// Full velocities of a rigid motion of the pair: translation v plus rotation w about the origin.
inline Vec12 rigid_motion(const Vec3& x1, const Vec3& x2, const Vec3& v, const Vec3& w) {
  Vec12 x;
  x << v + w.cross(x1), w, v + w.cross(x2), w;
  return x;
}

}  // namespace froth::testing
