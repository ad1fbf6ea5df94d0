// Arenas: the ground a match is flown over, as files in assets/arenas/ (format in
// assets/arenas/README.md): extent, grid spacing, ground roughness, buildings, hills, a terrain
// height map, stands of trees (porous drag for the wind), and where players stand.
#pragma once

#include <string>
#include <vector>

#include "kenka/height_map.hpp"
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

// A stand of trees: porous to the wind, which loses momentum as du/dt = -Cd a |u| u inside
// the crowns, with a = LAI / height the leaf area per volume.
struct ArenaTrees {
  Vec2 lo, hi;
  double height_m;
  double leaf_area_index = 4.0;  // m^2 of leaf per m^2 of ground; temperate broadleaf forest ~3-6
};
// Canopy drag coefficient: about 0.2 (0.1-0.3 across forest canopies; Katul, Mahrt, Poggi &
// Sanz, Boundary-Layer Meteorol. 113, 2004).
constexpr double kCanopyDragCoefficient = 0.2;

struct Arena {
  std::string name;
  Vec3 size_m = Vec3::Zero();  // the grid covers [0, x] x [0, y] x [0, z]
  double cell_m = 5.0;
  double roughness_m = 0.03;
  Vec2 spawn_lo = Vec2::Zero(), spawn_hi = Vec2::Zero();
  std::vector<ArenaBox> buildings;
  std::vector<ArenaHill> hills;
  std::vector<ArenaTrees> trees;
  HeightMap terrain;  // empty: flat but for the hills

  Vec2 spawn_centre() const { return 0.5 * (spawn_lo + spawn_hi); }
  double ground_height_m(const Vec2& p) const;  // terrain (height map, hills) under a point
};

// Throws AssetError. A height map's file name is taken relative to the arena file's folder.
Arena parse_arena(const std::string& text, const std::string& source);
Arena load_arena(const std::string& path);
// A bare name resolves to <assets>/arenas/<name>.arena.
std::string resolve_arena_path(const std::string& name_or_path);

// The wind grid over the arena: buildings and the ground under the terrain are solid cells,
// tree crowns porous ones.
WindGridModel build_arena_grid(const Arena& arena);

}  // namespace kenka
