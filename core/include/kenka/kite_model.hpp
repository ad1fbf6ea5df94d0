// What the physics needs of a kite, derived once from its design: mass properties and the
// rectangles of the paper's section 3.6. Body frame: origin at the centre of mass, x across
// the span, y toward the leading edge (the top), z normal to the sail toward its back (the
// side the wind leaves from); the bridle knot lies at negative z.
#pragma once

#include <vector>

#include "kenka/kite_design.hpp"
#include "kenka/math.hpp"
#include "kenka/spar_bending.hpp"

namespace kenka {

// A rectangle for the pitch analysis (flow projected on the y-z plane): spans [x - w/2,
// x + w/2] and reaches the outline at y_top and y_bottom.
struct PitchStrip {
  double x_m, width_m, y_top_m, y_bottom_m;
};
// A rectangle for the roll analysis (flow projected on the x-z plane): spans [y - h/2,
// y + h/2] and reaches the outline at x_left and x_right.
struct RollStrip {
  double y_m, height_m, x_left_m, x_right_m;
};

struct BowSpar {
  SparBeam beam;
  double y_m;  // body frame
};

struct TailAttachment {
  Vec3 anchor_body;
  double length_m;
  int segments;
  double width_m;
  double density_kg_m2;
};

struct KiteModel {
  std::string name;
  double area_m2 = 0.0;
  double span_m = 0.0;
  double height_m = 0.0;
  double aspect_ratio_pitch = 0.0;  // span^2 / area: AR for the y-z analysis
  double aspect_ratio_roll = 0.0;   // height^2 / area: AR for the x-z analysis
  double mass_kg = 0.0;
  Mat3 inertia_body = Mat3::Identity();  // about the centre of mass
  Mat3 inertia_body_inv = Mat3::Identity();
  Vec2 cg_design = Vec2::Zero();  // centre of mass in the design frame
  std::vector<PitchStrip> pitch_strips;
  std::vector<RollStrip> roll_strips;
  std::vector<BowSpar> bow_spars;
  std::vector<Vec3> outline_body;  // for ground contact
  Vec3 bridle_body = Vec3::Zero();
  std::vector<TailAttachment> tails;
  // Yaw damping, the paper's stand-in for the bent spars' restoring moment (3.3):
  // M_z = -yaw_damping * 1/2 rho |U| S span^2 * omega_z.
  double yaw_damping = 0.0;
};

// Throws AssetError when the design cannot make a kite (e.g. no mass).
KiteModel build_kite_model(const KiteDesign& design);

}  // namespace kenka
