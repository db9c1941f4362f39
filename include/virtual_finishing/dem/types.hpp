// Basic value types of the DEM core. SI units everywhere: m, kg, s, N, Pa, rad.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vf::dem {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

constexpr double kPi = 3.14159265358979323846;

// a x b with Eigen's arithmetic (the same bits), built from its three coefficients. The force
// loops use it instead of Eigen's cross: compiled there, Eigen's left its coefficients in memory
// one by one and the sum that followed read two of them in one load, which the CPU cannot
// forward from two stores (a fifth of the pair loop's time went to that stall; perf annotate).
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return Vec3(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(), a.x() * b.y() - a.y() * b.x());
}

}  // namespace vf::dem
