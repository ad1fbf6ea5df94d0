// Vector types used across the core. World frame: x downwind by default, y to the
// left of a player facing downwind, z up; metres, seconds, kilograms.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kenka {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

inline bool all_finite(const Vec3& v) {
  return v.allFinite();
}

}  // namespace kenka
