// Closest points of two segments (Ericson, "Real-Time Collision Detection", 2005, section
// 5.1.9), and of the two infinite lines through them: for the line-on-line contacts, and for
// the host's sense of which lines are near a player's (protocol/snapshot_planner).
#pragma once

#include <algorithm>
#include <cmath>

#include "kenka/math.hpp"

namespace kenka {

struct SegmentPair {
  double t = 0.0, u = 0.0;  // closest points a0 + t (a1 - a0), b0 + u (b1 - b0), both in [0, 1]
  double distance = 0.0;
};

inline SegmentPair closest_points(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1) {
  const Vec3 d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-18;
  SegmentPair out;
  if (a <= kTiny && e <= kTiny) {
    out.distance = r.norm();
    return out;
  }
  double s = 0.0, t = 0.0;
  if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kTiny * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  out.t = s;
  out.u = t;
  out.distance = ((a0 + s * d1) - (b0 + t * d2)).norm();
  return out;
}

// The infinite lines' closest parameters; false when the lines are (nearly) parallel.
inline bool line_parameters(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1, double& t, double& u) {
  const Vec3 d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), b = d1.dot(d2);
  const double denom = a * e - b * b;
  if (!(denom > 1e-6 * a * e)) return false;
  const double c = d1.dot(r), f = d2.dot(r);
  t = (b * f - c * e) / denom;
  u = (a * f - b * c) / denom;
  return true;
}

}  // namespace kenka
