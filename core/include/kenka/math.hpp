// Vector types used across the core. World frame: x downwind by default, y to the
// left of a player facing downwind, z up; metres, seconds, kilograms.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>

namespace kenka {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

// std::clamp for a grid coordinate that may be NaN: a NaN is taken as `lo`, so that it never
// becomes an index (static_cast<int> of a NaN is undefined, and was INT_MIN in practice: a read
// far outside the wind grid). Finite values clamp exactly as std::clamp does.
inline double clamp_coordinate(double v, double lo, double hi) {
  return v != v ? lo : std::clamp(v, lo, hi);
}
inline float clamp_coordinate(float v, float lo, float hi) {
  return v != v ? lo : std::clamp(v, lo, hi);
}

inline bool all_finite(const Vec3& v) {
  return v.allFinite();
}

}  // namespace kenka
