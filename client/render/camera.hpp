// Where the picture is taken from: a spectator's orbit about the fight, behind a kite, or a
// player's own eyes looking up at their kite.
#pragma once

#include <string>

#include "kenka/math.hpp"
#include "kenka/world.hpp"

namespace kenka::render {

enum class CameraKind { Orbit, Follow, Eye };

struct CameraChoice {
  CameraKind kind = CameraKind::Orbit;
  int player = 0;  // for Follow and Eye
};
// "orbit", "follow", "follow:2", "eye:1"; false with `why` set when it is none of them.
bool parse_camera(const std::string& text, CameraChoice& out, std::string& why);

struct Camera {
  Vec3 eye = Vec3(-60, 0, 20), target = Vec3::Zero(), up = Vec3::UnitZ();
  double fov_y_deg = 50.0, near_m = 0.5, far_m = 3000.0;
  Eigen::Matrix4d view() const;
  Eigen::Matrix4d projection(double aspect) const;
};

// The camera for `choice` at `t_s` over this world (the orbit turns slowly about the fight).
Camera place_camera(const CameraChoice& choice, const State& state, double t_s);

}  // namespace kenka::render
