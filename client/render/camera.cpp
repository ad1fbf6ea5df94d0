#include "client/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace kenka::render {

bool parse_camera(const std::string& text, CameraChoice& out, std::string& why) {
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if (kind == "orbit") {
    out.kind = CameraKind::Orbit;
  } else if (kind == "follow") {
    out.kind = CameraKind::Follow;
  } else if (kind == "eye") {
    out.kind = CameraKind::Eye;
  } else if (kind == "chase") {
    out.kind = CameraKind::Chase;
  } else {
    why = "unknown camera '" + text + "' (orbit, follow[:PLAYER], eye[:PLAYER], chase[:PLAYER])";
    return false;
  }
  out.player = 0;
  if (colon != std::string::npos) {
    char* end = nullptr;
    const long p = std::strtol(text.c_str() + colon + 1, &end, 10);
    if (kind == "orbit" || end == text.c_str() + colon + 1 || *end != '\0' || p < 0 || p > 15) {
      why = "camera '" + text + "': the player is a number 0 to 15 after follow:, eye: or chase:";
      return false;
    }
    out.player = static_cast<int>(p);
  }
  return true;
}

Eigen::Matrix4d Camera::view() const {
  const Vec3 f = (target - eye).normalized();
  const Vec3 s = f.cross(up).normalized();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d Camera::projection(double aspect) const {
  const double t = 1.0 / std::tan(0.5 * fov_y_deg * kPi / 180.0);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (far_m + near_m) / (near_m - far_m);
  p(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  p(3, 2) = -1.0;
  return p;
}

namespace {

// Just behind and above the player's hand, looking up the line: turned (about the vertical) as
// little as keeps the nearest opponent's kite inside the frame's middle 80 % while the player's
// own stays there too, and pitched so that the player's kite sits kChaseKiteFromTop of the way
// down from the top edge. Pinhole: a point at angle a above the axis lands at
// tan(a) / tan(fov / 2) of the half-height above the centre.
Camera chase(const State& state, int p, double aspect) {
  const FlierState& f = state.fliers[p];
  Camera c;
  c.fov_y_deg = kChaseFovY_deg;
  Vec3 back = f.hand - f.kite.x;
  back.z() = 0.0;
  back = back.norm() > 1e-6 ? Vec3(back.normalized()) : Vec3(-1, 0, 0);
  c.eye = f.hand + 5.0 * back + Vec3(0, 0, 2.0);
  const auto yaw_of = [&](const Vec3& x) { return std::atan2(x.y() - c.eye.y(), x.x() - c.eye.x()); };
  const auto wrap = [](double a) { return std::remainder(a, 2.0 * kPi); };
  const double half_y = 0.5 * kChaseFovY_deg * kPi / 180.0;
  const double half_x = std::atan(aspect * std::tan(half_y));
  const double room = 0.8 * half_x;  // the frame's middle 80 %, in yaw
  double yaw = yaw_of(f.kite.x);
  // The nearest opponent still flying.
  int near = -1;
  double best = 1e300;
  for (int i = 0; i < static_cast<int>(state.fliers.size()); ++i) {
    if (i == p || state.fliers[i].line_cut) continue;
    const double d = (state.fliers[i].kite.x - f.kite.x).squaredNorm();
    if (d < best) best = d, near = i;
  }
  if (near >= 0) {
    const double off = wrap(yaw_of(state.fliers[near].kite.x) - yaw);
    // Turn towards it by what it is past the room, never so far that the own kite leaves it.
    const double turn = std::clamp(std::abs(off) - room, 0.0, room);
    yaw += off > 0 ? turn : -turn;
  }
  const Vec3 to_kite = f.kite.x - c.eye;
  const double horizontal = std::max(1e-6, std::hypot(to_kite.x(), to_kite.y()));
  const double kite_up = std::atan2(to_kite.z(), horizontal);
  // The kite 1/3 of the way down: 1/3 of the half-height above the centre.
  const double pitch = kite_up - std::atan((1.0 - 2.0 * kChaseKiteFromTop) * std::tan(half_y));
  c.target = c.eye + Vec3(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  return c;
}

}  // namespace

Camera place_camera(const CameraChoice& choice, const State& state, double t_s, double aspect) {
  Camera c;
  if (state.fliers.empty()) return c;
  const int p = std::clamp(choice.player, 0, static_cast<int>(state.fliers.size()) - 1);
  const FlierState& f = state.fliers[p];
  switch (choice.kind) {
    case CameraKind::Orbit: {
      // About the kites (and, less, the hands below them), far enough to hold them all, a little
      // below their height so that they stand against the sky.
      Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9), kites = Vec3::Zero();
      for (const FlierState& g : state.fliers) {
        lo = lo.cwiseMin(g.kite.x).cwiseMin(g.hand);
        hi = hi.cwiseMax(g.kite.x).cwiseMax(g.hand);
        kites += g.kite.x;
      }
      kites /= static_cast<double>(state.fliers.size());
      const Vec3 centre = 0.5 * (lo + hi);
      c.target = 0.8 * kites + 0.2 * centre;
      const double r = std::max(25.0, 0.6 * (hi - lo).norm());
      c.fov_y_deg = 35.0;                       // a spectator's longer lens: kites are small in the sky
      const double a = 0.04 * t_s - 0.5 * kPi;  // starts beside the fight, looking across the wind
      c.eye = c.target + Vec3(r * std::cos(a), r * std::sin(a), 0.0);
      // Looking up at them by about 11 degrees: the horizon, and the fliers, low in the frame.
      c.eye.z() = std::max(c.target.z() - 0.2 * r, 2.0);
      break;
    }
    case CameraKind::Follow: {
      // Behind the kite, on the flier's side, a little above: the kite and its line in view.
      Vec3 back = f.hand - f.kite.x;
      back.z() = 0.0;
      back = back.norm() > 1e-6 ? Vec3(back.normalized()) : Vec3(-1, 0, 0);
      c.target = f.kite.x;
      c.eye = f.kite.x + 18.0 * back + Vec3(0, 0, 4.0);
      break;
    }
    case CameraKind::Eye: {
      c.eye = f.hand + Vec3(0, 0, 0.3);
      c.target = f.kite.x;
      c.fov_y_deg = 60.0;
      break;
    }
    case CameraKind::Chase:
      c = chase(state, p, aspect);
      break;
  }
  if ((c.target - c.eye).norm() < 1e-3) c.target = c.eye + Vec3(1, 0, 0);
  return c;
}

}  // namespace kenka::render
