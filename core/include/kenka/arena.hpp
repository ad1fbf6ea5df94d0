// Arenas: the ground a match is flown over, as files in assets/arenas/ (format in
// assets/arenas/README.md): extent, grid spacing, ground roughness, buildings, hills, and where
// players stand. Trees as porous drag are still to come (issue #3).
#pragma once

#include <string>
#include <vector>

#include "kenka/math.hpp"
#include "kenka/wind_grid.hpp"

namespace kenka {

struct ArenaBox {
  Vec2 lo, hi;  // footprint, metres
  double height_m;
};
struct ArenaHill {
  Vec2 centre;
  double radius_m, height_m;  // a cosine bump: h (1 + cos(pi r / R)) / 2 inside R
};

struct Arena {
  std::string name;
  Vec3 size_m = Vec3::Zero();  // the grid covers [0, x] x [0, y] x [0, z]
  double cell_m = 5.0;
  double roughness_m = 0.03;
  Vec2 spawn_lo = Vec2::Zero(), spawn_hi = Vec2::Zero();
  std::vector<ArenaBox> buildings;
  std::vector<ArenaHill> hills;

  Vec2 spawn_centre() const { return 0.5 * (spawn_lo + spawn_hi); }
  double ground_height_m(const Vec2& p) const;  // terrain (hills) under a point
};

Arena parse_arena(const std::string& text, const std::string& source);  // throws AssetError
Arena load_arena(const std::string& path);
// A bare name resolves to <assets>/arenas/<name>.arena.
std::string resolve_arena_path(const std::string& name_or_path);

// The wind grid over the arena: buildings and the ground under hills are solid cells.
WindGridModel build_arena_grid(const Arena& arena);

}  // namespace kenka
