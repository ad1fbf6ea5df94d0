// Where the picture is taken from: a spectator's orbit about the fight, behind a kite, or a
// player's own eyes looking up at their kite.
#pragma once

#include <string>

#include "kenka/math.hpp"
#include "kenka/world.hpp"

namespace kenka::render {

enum class CameraKind { Orbit, Follow, Eye, Chase };

struct CameraChoice {
  CameraKind kind = CameraKind::Orbit;
  int player = 0;  // for Follow, Eye and Chase
};
// "orbit", "follow", "follow:2", "eye:1", "chase:0"; false with `why` set when it is none of
// them.
bool parse_camera(const std::string& text, CameraChoice& out, std::string& why);

struct Camera {
  Vec3 eye = Vec3(-60, 0, 20), target = Vec3::Zero(), up = Vec3::UnitZ();
  double fov_y_deg = 50.0, near_m = 0.5, far_m = 3000.0;
  Eigen::Matrix4d view() const;
  Eigen::Matrix4d projection(double aspect) const;
};

// The camera for `choice` at `t_s` over this world (the orbit turns slowly about the fight).
// `aspect` (width over height) is the chase camera's, which frames by it.
Camera place_camera(const CameraChoice& choice, const State& state, double t_s, double aspect = 16.0 / 9.0);

// The chase camera's lens, and where it holds the player's kite: a third of the way down from
// the frame's top edge (so that the line runs up the picture to it, and the sky above has room
// for the kites that come at it).
constexpr double kChaseFovY_deg = 55.0;
constexpr double kChaseKiteFromTop = 1.0 / 3.0;

}  // namespace kenka::render
