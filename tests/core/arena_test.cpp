// Arenas: the files load, their buildings and hills become solid cells, bad files are refused
// with the line, and a kite feels the ground it is flown over.
#include "kenka/arena.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "kenka/asset_error.hpp"
#include "kenka/match.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

Arena arena(const std::string& name) {
  return load_arena(test::asset("arenas/" + name + ".arena"));
}

int solid_cells(const WindGridModel& g) {
  int n = 0;
  for (auto c : g.solid) n += c;
  return n;
}

std::string error_of(const std::string& text) {
  try {
    parse_arena(text, "a.arena");
  } catch (const AssetError& e) {
    return e.what();
  }
  return "";
}

TEST(Arena, ShippedArenasLoadAndBuildTheirGrids) {
  const Arena field = arena("riverbank"), town = arena("town"), hill = arena("hill");
  const WindGridModel gf = build_arena_grid(field), gt = build_arena_grid(town), gh = build_arena_grid(hill);
  EXPECT_EQ(gf.nx, 60);
  EXPECT_EQ(solid_cells(gf), 0);
  // Two blocks: 25 x 120 x 24 m and 20 x 120 x 30 m in 5 m cells whose centres lie inside.
  EXPECT_EQ(solid_cells(gt), 5 * 24 * 5 + 4 * 24 * 6);
  EXPECT_GT(solid_cells(gh), 0);
  EXPECT_NEAR(hill.ground_height_m(Vec2(120, 100)), 30.0, 1e-12);
  EXPECT_NEAR(hill.ground_height_m(Vec2(200, 100)), 0.0, 1e-12);
  EXPECT_EQ(town.spawn_centre(), Vec2(95, 80));
}

TEST(Arena, TheValleysTerrainComesFromItsHeightMapAndItsOrchardIsPorous) {
  const Arena valley = arena("valley");
  ASSERT_FALSE(valley.terrain.empty());
  // valley.pgm: h = 26 (d/100)^2 + 3 (1 + cos(2 pi x / 160)) d/100, d = |y - 100|, quantised to
  // 30/255 m; at a pixel centre (x = 162.5, y = 22.5: d = 77.5 m):
  const double d = 77.5 / 100.0, h = 26.0 * d * d + 3.0 * (1.0 + std::cos(2.0 * kPi * 162.5 / 160.0)) * d;
  EXPECT_NEAR(valley.ground_height_m(Vec2(162.5, 22.5)), h, 30.0 / 255.0);
  EXPECT_LT(valley.ground_height_m(Vec2(160, 100)), 1.0);  // the valley floor
  const WindGridModel g = build_arena_grid(valley);
  EXPECT_GT(solid_cells(g), 0);
  ASSERT_EQ(g.canopy_drag_per_m.size(), g.solid.size());
  // Inside the orchard, 2.5 m up: Cd LAI / height = 0.2 * 4 / 12 per metre.
  EXPECT_NEAR(g.canopy_drag_per_m[g.cell(85 / 5, 100 / 5, 0)], 0.2 * 4.0 / 12.0, 1e-6);
  EXPECT_EQ(g.canopy_drag_per_m[g.cell(85 / 5, 100 / 5, 3)], 0.0f);  // 17.5 m: above the crowns
}

TEST(Arena, RejectsBadFilesNamingTheProblem) {
  const std::string good = "name a\nsize 100 100 50\nspawn 10 10 20 20\n";
  EXPECT_EQ(error_of(good), "");
  EXPECT_EQ(error_of(good + "tree 1 2 3\n"),
            "a.arena:4: unknown key 'tree' (expected name, size, cell, roughness, spawn, building, hill, trees, "
            "terrain)");
  EXPECT_EQ(error_of(good + "trees 30 30 20 40 10\n"), "a.arena:4: trees need x0 < x1 and y0 < y1");
  EXPECT_EQ(error_of(good + "trees 10 10 20 40 10 50\n"),
            "a.arena:4: a leaf area index above 20 is not a tree (forests: 3-6)");
  EXPECT_EQ(error_of(good + "terrain missing.pgm 10\n"),
            "a.arena:4: terrain: missing.pgm: cannot open file (No such file or directory)");
  EXPECT_EQ(error_of(good + "building 30 30 20 40 10\n"), "a.arena:4: a building needs x0 < x1 and y0 < y1");
  EXPECT_EQ(error_of(good + "cell 0\n"), "a.arena:4: cell (m) must be 0.1 to 1000, got 0");
  EXPECT_EQ(error_of("name a\nsize 100 100 50\nspawn 10 10 200 20\n"),
            "a.arena:3: the spawn area lies outside the arena");
  EXPECT_EQ(error_of("name a\nsize 10 100 50\nspawn 1 10 2 20\n"),
            "a.arena:2: the arena needs at least 4 cells each way (size / cell)");
  EXPECT_EQ(error_of(good + "roughness 3\n"), "a.arena:4: roughness must be well below the cell size");
}

// Hostile arenas (issue #34): each of these made NaN positions, tripped Box2D's assertions,
// started players inside a wall or stalled a match before.
TEST(Arena, RefusesWhatNoMatchCouldBeFlownIn) {
  const std::string good = "name a\nsize 100 100 50\nspawn 10 10 20 20\n";
  EXPECT_EQ(error_of("name a\nsize 1e300 100 50\nspawn 10 10 20 20\n"),
            "a.arena:2: size x (m) must be 1 to 10000, got 1e300");
  EXPECT_EQ(error_of(good + "hill 50 50 20 45\n"),
            "a.arena:4: hill 1 leaves less than two cells of air below the arena's top");
  EXPECT_EQ(error_of(good + "building 15 15 30 30 10\n"),
            "a.arena:4: building 1 stands in the spawn area, where players would start inside it");
  EXPECT_EQ(error_of(good + "building 90 90 130 95 10\n"), "a.arena:4: building 1 lies outside the arena");
  EXPECT_EQ(error_of(good + "terrain ../../etc/shadow 10\n"),
            "a.arena:4: a terrain image is named from the arena's folder, without '..' or a leading '/'");
  EXPECT_EQ(error_of(good + "terrain /dev/zero 10\n"),
            "a.arena:4: a terrain image is named from the arena's folder, without '..' or a leading '/'");
  std::string many = good;
  for (int i = 0; i < 4097; ++i) many += "building 60 60 61 61 1\n";
  EXPECT_EQ(error_of(many), "a.arena:4100: more than 4096 buildings");
  // The file's words in a message are short and printable: never a line of someone's file.
  EXPECT_EQ(error_of(good + "root:x:0:0:root:/root:/bin/bash\n"),
            "a.arena:4: unknown key 'root:x:0:0:root:/root:/b...' (expected name, size, cell, roughness, spawn, "
            "building, hill, trees, terrain)");
  EXPECT_EQ(error_of(good + "\x1b[2Jcell 3\n"),
            "a.arena:4: unknown key '\\x1b[2Jcell' (expected name, size, cell, roughness, spawn, building, hill, "
            "trees, terrain)");
}

// The ground's collision world takes only the buildings a player could reach this tick
// (ground_players.cpp; what that saves is in bench/RESULTS.md, "Hostile input"): 3000 far ones
// leave the players exactly where they were, and one in a player's way still stops it.
TEST(Arena, FarBuildingsLeaveThePlayersAloneAndANearOneStillStopsThem) {
  Match plain = make_match(test::short_match("meadow", {"fighter", "flier"}, 1.0, 1.0), test::aero());
  Match built = plain;
  for (int i = 0; i < 3000; ++i) {
    const Vec2 lo(120.0 + (i % 60) * 1.2, 20.0 + (i / 60) * 1.2);
    built.model.ground_players.obstacles.push_back({lo, lo + Vec2(1.0, 1.0)});
  }
  // A wall 0.4 m behind player 0's back (it walks back, -x, 0.5 m in these 60 ticks).
  const Vec2 start = plain.state.players[0].x;
  const double wall_x = start.x() - 0.4;
  built.model.ground_players.obstacles.push_back({Vec2(wall_x - 2.0, start.y() - 2.0), Vec2(wall_x, start.y() + 2.0)});
  const double radius = built.model.ground_players.players[0].radius_m;
  for (int t = 0; t < 60; ++t) {
    Inputs in;
    in.players.resize(2);
    for (auto& p : in.players) p.walk_m_s = Vec2(-1.0, 0.5);
    step(plain.model, plain.state, in, plain.workspace);
    step(built.model, built.state, in, built.workspace);
  }
  EXPECT_EQ(plain.state.players[1].x, built.state.players[1].x);
  EXPECT_LT(plain.state.players[0].x.x(), wall_x + radius - 0.05);  // without the wall: past it
  EXPECT_GT(built.state.players[0].x.x(), wall_x + radius - 0.02);  // with it: held at its face
}

TEST(Arena, AKiteInTheTownsLeeFliesLowerThanInTheOpenField) {
  // Issue #3: the same kite on 60 m of line, 6 m/s weather, over the riverbank and in the lee
  // of the town's blocks (wind-tunnel wakes of buildings reach a few heights downstream).
  double elevation[2];
  const char* names[2] = {"riverbank", "town"};
  for (int i = 0; i < 2; ++i) {
    FlyScenario sc;
    sc.design = test::design("rectangle");
    sc.arena = arena(names[i]);
    sc.line_m = 60.0;
    sc.segments = 30;
    sc.wind_spinup_s = 10.0;
    Flight f = make_flight(sc, test::aero());
    test::fly_ticks(sc, f, test::seconds_to_ticks(f, 30.0));
    elevation[i] = elevation_deg(f.state.fliers[0]);
  }
  EXPECT_GT(elevation[0], 45.0) << "open field";
  EXPECT_GT(elevation[0], elevation[1] + 10.0) << "field " << elevation[0] << " deg, town " << elevation[1] << " deg";
}

TEST(Arena, AKiteFallsOntoAHillAndNotThroughIt) {
  // Still air over a hill: the kite, its line and tails come down on the hill's slope.
  FlyScenario sc;
  sc.design = test::design("rectangle");
  sc.arena = parse_arena("name mound\nsize 200 200 60\ncell 5\nhill 100 100 80 30\nspawn 60 95 70 105\n", "mound");
  sc.wind_m_s = 0.0;
  sc.wind_spinup_s = 0.0;
  sc.gustiness = 0.0;
  Flight f = make_flight(sc, test::aero());
  EXPECT_NEAR(f.state.fliers[0].hand.z(), sc.arena->ground_height_m(Vec2(65, 100)) + sc.hand_height_m, 1e-9);
  test::fly_ticks(sc, f, test::seconds_to_ticks(f, 15.0));
  const FlierState& s = f.state.fliers[0];
  const GroundModel& ground = f.model.ground;
  double above_flat = 0.0;
  for (const auto& v : f.model.fliers[0].kite.outline_body) {
    const Vec3 p = s.kite.x + s.kite.q * v;
    EXPECT_GE(p.z(), ground.height_at(p.x(), p.y()) - 2e-3);
    above_flat = std::max(above_flat, p.z());
  }
  EXPECT_GT(above_flat, 5.0);  // it lies on the hill, well above the plane z = 0
  for (const auto& p : s.line.x) EXPECT_GE(p.z(), ground.height_at(p.x(), p.y()) - 2e-3);
  for (const auto& t : s.tails) {
    for (const auto& p : t.x) EXPECT_GE(p.z(), ground.height_at(p.x(), p.y()) - 1e-6);
  }
  EXPECT_NEAR(ground.height_at(100, 100), 30.0, 1e-4);
}

}  // namespace
}  // namespace kenka
