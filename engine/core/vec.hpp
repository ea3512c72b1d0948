#pragma once
// Small geometric vocabulary shared by the whole engine.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cstddef>
#include <vector>

namespace froth {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Positions = std::vector<Vec3>;

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double euler_gamma = 0.5772156649015329;

// Volume of one sphere of radius a.
inline double sphere_volume(double radius) { return 4.0 / 3.0 * pi * radius * radius * radius; }

}  // namespace froth
