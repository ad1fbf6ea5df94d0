// A kite design as its maker describes it: the outline of the sail, the spars, the bridle
// point and the tails. Loaded from a .kite file (format in assets/kites/README.md); the
// derived model the physics uses is built by build_kite_model() (kite_model.hpp).
#pragma once

#include <string>
#include <vector>

#include "kenka/math.hpp"

namespace kenka {

struct SparSpec {
  std::string name;
  Vec2 from, to;             // design frame (x across the span, y from trailing edge up), metres
  double width_m = 0.0;      // in the sail plane
  double thickness_m = 0.0;  // normal to the sail: the bending direction
  double youngs_pa = 0.0;
  double density_kg_m3 = 0.0;
  bool bows = false;  // a cross spar that bends under the line tension (paper, 3.5)
};

struct TailSpec {
  Vec2 anchor;  // on the sail, design frame
  double length_m = 0.0;
  int segments = 0;
  double width_m = 0.0;
  double density_kg_m2 = 0.0;  // ribbon areal density
};

struct KiteDesign {
  std::string name;
  std::vector<Vec2> outline;  // simple polygon, either winding
  double sail_density_kg_m2 = 0.0;
  std::vector<SparSpec> spars;
  Vec2 bridle = Vec2::Zero();   // where the bridle lines meet, projected on the sail
  double bridle_depth_m = 0.0;  // how far the bridle knot stands in front of the sail
  std::vector<TailSpec> tails;
  int pitch_strips = 1;      // strips across the span, each reaching top and bottom (3.6)
  int roll_strips = 1;       // strips up the height, each reaching left and right
  double yaw_damping = 0.0;  // dimensionless, see kite_model.hpp
  // The sail's picture (issue #35): a PNG named from the design's folder, drawn over the sail's
  // outline box (its top row at the box's top), alpha included. Only the renderer reads it; the
  // physics never does. `texture` as the file says it, `texture_path` found from the file's
  // folder by load_kite_design (parse_kite_design leaves it as `texture`).
  std::string texture;
  std::string texture_path;
};

// Parses a design; `source` names it in errors. Throws AssetError "source:line: problem", or
// "source: problem" for what is missing.
KiteDesign parse_kite_design(const std::string& text, const std::string& source);
KiteDesign load_kite_design(const std::string& path);

// A design file as a player brings it to a match (kenka join --kite): its name (the file's
// stem), its text, the design, and its picture's bytes (empty where it names none). Throws
// AssetError naming the file; the match's limits are the host's to judge.
struct SharedKite {
  std::string name, text, picture;
  KiteDesign design;
};
SharedKite load_shared_kite(const std::string& path);

}  // namespace kenka
