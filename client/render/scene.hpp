// What a frame shows, as triangles: the arena (ground coloured by its roughness, buildings,
// trees), each kite's washi sail and its spars (the bowed ones as they bend now), the lines
// with their sag, the tails, and the players on the ground. Built on the CPU each frame from the
// world's state; lines and tails are ribbons turned to the camera and at least a pixel and a
// half wide, so that a 1 mm line 60 m away is still seen.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "client/render/camera.hpp"
#include "kenka/kite_design.hpp"
#include "kenka/match.hpp"

namespace kenka::render {

// kSail + N: the sail's own picture, layer N of the renderer's sail textures (issue #35).
enum Material : int { kLit = 0, kGround = 1, kWashi = 2, kUnlit = 3, kSail = 4 };

struct Vertex {
  float p[3];
  float n[3];
  float c[4];
  float uv[2];
  float material;
};

// Washi colours, one a player in turn: vermilion, indigo, ochre, pine, plum, persimmon,
// sky, ink.
Vec3 player_colour(int player);

struct SceneSource {
  const MatchConfig* config = nullptr;  // the arena and the sails' pictures; may be null (a bare field)
  const Model* model = nullptr;
  const State* state = nullptr;
  std::vector<KiteDesign> designs;                                   // one a flier: the spars to draw
  const std::vector<std::pair<Vec3, Vec3>>* wind_streaks = nullptr;  // optional (wind_streaks.hpp)
};

// The static part: ground and arena.
void build_arena(const SceneSource& src, std::vector<Vertex>& out);
// The moving part: kites, lines, tails, players. sail_layers: for each flier, the layer of its
// sail's texture, or -1 (or none given) for washi.
void build_fliers(const SceneSource& src, const Camera& cam, double pixel_at_1m, std::vector<Vertex>& out,
                  const std::vector<int>& sail_layers = {});

// Each player's design for the spars and the sail's picture: the text the config carries, else
// the file it names (by name or path).
std::vector<KiteDesign> designs_of(const MatchConfig& config);

}  // namespace kenka::render
