#include "kenka/arena.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "io/regular_file.hpp"
#include "io/text_file.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/scenario.hpp"

namespace kenka {

using detail::fail;
using detail::parse_number;
using detail::shown;

double Arena::ground_height_m(const Vec2& p) const {
  double h = terrain.at(p);
  for (const auto& hill : hills) {
    const double r = (p - hill.centre).norm();
    if (r < hill.radius_m) h = std::max(h, 0.5 * hill.height_m * (1.0 + std::cos(kPi * r / hill.radius_m)));
  }
  return h;
}

namespace {

// Bounds (issue #34). A line is at most 500 m (docs/cli.md's --line), so no match needs ground
// beyond a few kilometres, nor air above 2 km; a 1e300 m arena tripped Box2D's assertions.
constexpr double kMaxArenaSide_m = 10000.0;
constexpr double kMaxArenaTop_m = 2000.0;
// Counts: each building is a box in the wind grid and in the ground's collision world, each
// hill and stand of trees a pass over the grid when it is built.
constexpr std::size_t kMaxBuildings = 4096;
constexpr std::size_t kMaxHills = 256;
constexpr std::size_t kMaxTreeStands = 256;

bool boxes_overlap(const Vec2& lo_a, const Vec2& hi_a, const Vec2& lo_b, const Vec2& hi_b) {
  return (lo_a.array() < hi_b.array()).all() && (lo_b.array() < hi_a.array()).all();
}

}  // namespace

Arena parse_arena(const std::string& text, const std::string& source) {
  Arena a;
  bool have_size = false, have_spawn = false;
  // Where each record was said, for the checks after the records.
  int size_line = 0, cell_line = 0, roughness_line = 0, spawn_line = 0;
  std::vector<int> building_lines, hill_lines, tree_lines;
  struct TerrainRecord {
    std::string path;
    double top_m = 0.0;
    int line = 0;
  } terrain;
  for (const auto& line : detail::tokenize(text)) {
    const detail::Record r(line, source);
    const auto& t = line.tokens;
    const auto& k = r.key();
    const int n = r.number();
    auto expect = [&](std::size_t count) { r.expect(count); };
    auto num = [&](std::size_t i, const char* what) { return r.num(i, what); };
    auto positive = [&](std::size_t i, const char* what) { return r.positive(i, what); };
    if (k == "name") {
      expect(1);
      a.name = r.name(1);
    } else if (k == "size") {
      expect(3);
      a.size_m =
          Vec3(r.in_range(1, "size x (m)", 1.0, kMaxArenaSide_m), r.in_range(2, "size y (m)", 1.0, kMaxArenaSide_m),
               r.in_range(3, "size z (m)", 1.0, kMaxArenaTop_m));
      have_size = true;
      size_line = n;
    } else if (k == "cell") {
      expect(1);
      a.cell_m = r.in_range(1, "cell (m)", 0.1, 1000.0);
      cell_line = n;
    } else if (k == "roughness") {
      expect(1);
      a.roughness_m = positive(1, "roughness (m)");
      roughness_line = n;
    } else if (k == "spawn") {
      expect(4);
      a.spawn_lo = Vec2(num(1, "x0"), num(2, "y0"));
      a.spawn_hi = Vec2(num(3, "x1"), num(4, "y1"));
      have_spawn = true;
      spawn_line = n;
    } else if (k == "building") {
      expect(5);
      if (a.buildings.size() == kMaxBuildings)
        fail(source, n, "more than " + std::to_string(kMaxBuildings) + " buildings");
      ArenaBox b{Vec2(num(1, "x0"), num(2, "y0")), Vec2(num(3, "x1"), num(4, "y1")), positive(5, "height (m)")};
      if ((b.hi.array() <= b.lo.array()).any()) fail(source, n, "a building needs x0 < x1 and y0 < y1");
      a.buildings.push_back(b);
      building_lines.push_back(n);
    } else if (k == "hill") {
      expect(4);
      if (a.hills.size() == kMaxHills) fail(source, n, "more than " + std::to_string(kMaxHills) + " hills");
      a.hills.push_back({Vec2(num(1, "x"), num(2, "y")), positive(3, "radius (m)"), positive(4, "height (m)")});
      hill_lines.push_back(n);
    } else if (k == "trees") {
      r.expect(5, 6);
      if (a.trees.size() == kMaxTreeStands)
        fail(source, n, "more than " + std::to_string(kMaxTreeStands) + " stands of trees");
      ArenaTrees tr{Vec2(num(1, "x0"), num(2, "y0")), Vec2(num(3, "x1"), num(4, "y1")), positive(5, "height (m)")};
      if (r.values() == 6) tr.leaf_area_index = positive(6, "leaf area index");
      if ((tr.hi.array() <= tr.lo.array()).any()) fail(source, n, "trees need x0 < x1 and y0 < y1");
      if (tr.leaf_area_index > 20.0) fail(source, n, "a leaf area index above 20 is not a tree (forests: 3-6)");
      a.trees.push_back(tr);
      tree_lines.push_back(n);
    } else if (k == "terrain") {
      expect(2);
      if (!detail::name_below_folder(t[1]))
        fail(source, n, "a terrain image is named from the arena's folder, without '..' or a leading '/'");
      terrain = {t[1], positive(2, "height of white (m)"), n};
    } else {
      fail(source, n,
           "unknown key '" + shown(k) +
               "' (expected name, size, cell, roughness, spawn, building, hill, trees, terrain)");
    }
  }
  if (a.name.empty()) fail(source, 0, "missing 'name'");
  if (!have_size) fail(source, 0, "missing 'size'");
  if (!have_spawn) fail(source, 0, "missing 'spawn'");
  const Vec3 cells = a.size_m / a.cell_m;
  if (cells.minCoeff() < 4.0)
    fail(source, std::max(size_line, cell_line), "the arena needs at least 4 cells each way (size / cell)");
  if (cells.prod() > 4.0e6)
    fail(source, std::max(size_line, cell_line), "the arena has more than 4 million cells (size / cell)");
  if ((a.spawn_lo.array() < 0.0).any() || a.spawn_hi.x() > a.size_m.x() || a.spawn_hi.y() > a.size_m.y() ||
      (a.spawn_hi.array() < a.spawn_lo.array()).any()) {
    fail(source, spawn_line, "the spawn area lies outside the arena");
  }
  if (a.roughness_m >= 0.5 * a.cell_m) fail(source, roughness_line, "roughness must be well below the cell size");
  // Everything stands inside the arena and leaves two cells of air above it (as the terrain
  // must, below), so that the wind has room to pass over and a player never starts inside a wall.
  const Vec2 floor_lo = Vec2::Zero(), floor_hi(a.size_m.x(), a.size_m.y());
  const double top_m = a.size_m.z() - 2.0 * a.cell_m;
  const auto inside = [&](const Vec2& lo, const Vec2& hi) {
    return (lo.array() >= floor_lo.array()).all() && (hi.array() <= floor_hi.array()).all();
  };
  for (std::size_t i = 0; i < a.buildings.size(); ++i) {
    const ArenaBox& b = a.buildings[i];
    const std::string which = "building " + std::to_string(i + 1);
    if (!inside(b.lo, b.hi)) fail(source, building_lines[i], which + " lies outside the arena");
    if (b.height_m > top_m)
      fail(source, building_lines[i], which + " leaves less than two cells of air below the arena's top");
    if (boxes_overlap(b.lo, b.hi, a.spawn_lo, a.spawn_hi))
      fail(source, building_lines[i], which + " stands in the spawn area, where players would start inside it");
  }
  for (std::size_t i = 0; i < a.hills.size(); ++i) {
    const ArenaHill& h = a.hills[i];
    const std::string which = "hill " + std::to_string(i + 1);
    if (!inside(h.centre, h.centre)) fail(source, hill_lines[i], which + "'s centre lies outside the arena");
    if (h.radius_m > kMaxArenaSide_m) fail(source, hill_lines[i], which + " is wider than an arena may be");
    if (h.height_m > top_m)
      fail(source, hill_lines[i], which + " leaves less than two cells of air below the arena's top");
  }
  for (std::size_t i = 0; i < a.trees.size(); ++i) {
    const ArenaTrees& tr = a.trees[i];
    const std::string which = "stand of trees " + std::to_string(i + 1);
    if (!inside(tr.lo, tr.hi)) fail(source, tree_lines[i], which + " lies outside the arena");
    if (tr.height_m > top_m)
      fail(source, tree_lines[i], which + " leaves less than two cells of air below the arena's top");
  }
  if (!terrain.path.empty()) {
    const std::filesystem::path p = std::filesystem::path(source).parent_path() / terrain.path;
    try {
      a.terrain = load_height_map(p.string(), terrain.top_m, Vec2(a.size_m.x(), a.size_m.y()));
    } catch (const AssetError& e) {
      fail(source, terrain.line, std::string("terrain: ") + e.what());
    }
    if (terrain.top_m >= a.size_m.z() - 2.0 * a.cell_m) {
      fail(source, terrain.line, "the terrain's top must leave at least two cells of air below the arena's top");
    }
  }
  return a;
}

Arena load_arena(const std::string& path) {
  return parse_arena(detail::read_text_file(path, detail::kMaxArenaFileBytes, "an arena file"), path);
}

std::string resolve_arena_path(const std::string& name) {
  if (name.find('/') != std::string::npos || std::filesystem::exists(name)) return name;
  return asset_dir() + "/arenas/" + name + ".arena";
}

WindGridModel build_arena_grid(const Arena& a) {
  const int nx = static_cast<int>(std::lround(a.size_m.x() / a.cell_m));
  const int ny = static_cast<int>(std::lround(a.size_m.y() / a.cell_m));
  const int nz = static_cast<int>(std::lround(a.size_m.z() / a.cell_m));
  WindGridModel g = make_wind_grid(nx, ny, nz, a.cell_m);
  for (const auto& b : a.buildings)
    add_solid_box(g, Vec3(b.lo.x(), b.lo.y(), 0.0), Vec3(b.hi.x(), b.hi.y(), b.height_m));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double h = a.ground_height_m(Vec2((i + 0.5) * a.cell_m, (j + 0.5) * a.cell_m));
      for (int k = 0; k < nz && (k + 0.5) * a.cell_m < h; ++k) g.solid[g.cell(i, j, k)] = 1;
    }
  }
  // Tree crowns from the local ground up to the trees' height above it.
  for (const auto& tr : a.trees) {
    const double drag_per_m = kCanopyDragCoefficient * tr.leaf_area_index / tr.height_m;
    if (g.canopy_drag_per_m.empty()) g.canopy_drag_per_m.assign(g.solid.size(), 0.0f);
    // Only the columns whose centres the stand covers: a pass over the whole grid for each
    // stand made 256 stands cost minutes.
    const auto first = [&](double lo_m, int n) {
      return std::clamp(static_cast<int>(std::ceil(lo_m / a.cell_m - 0.5)), 0, n);
    };
    const auto last = [&](double hi_m, int n) {
      return std::clamp(static_cast<int>(std::floor(hi_m / a.cell_m - 0.5)), -1, n - 1);
    };
    for (int j = first(tr.lo.y(), ny); j <= last(tr.hi.y(), ny); ++j) {
      for (int i = first(tr.lo.x(), nx); i <= last(tr.hi.x(), nx); ++i) {
        const Vec2 c((i + 0.5) * a.cell_m, (j + 0.5) * a.cell_m);
        if ((c.array() < tr.lo.array()).any() || (c.array() > tr.hi.array()).any()) continue;
        const double ground = a.ground_height_m(c);
        for (int k = 0; k < nz; ++k) {
          const double z = (k + 0.5) * a.cell_m;
          if (z >= ground && z <= ground + tr.height_m && !g.solid[g.cell(i, j, k)]) {
            g.canopy_drag_per_m[g.cell(i, j, k)] += static_cast<float>(drag_per_m);
          }
        }
      }
    }
  }
  return g;
}

}  // namespace kenka
