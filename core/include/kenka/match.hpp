// A match (issue #4): an immutable config (arena, players with their kites and lines, rules,
// seed) turned into the world's Model and initial State, stepped by step(). The standard
// match is defined here once for the tests, the benchmark and `kenka match`.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "kenka/aero_table.hpp"
#include "kenka/arena.hpp"
#include "kenka/scenario.hpp"
#include "kenka/world.hpp"

namespace kenka {

struct LineSpec {
  double length_m = 100.0;
  int segments = 100;
  std::string material = "polyester";
  double diameter_m = 0.8e-3;  // a fighting line: 0.5-1 mm
  double abrasiveness = 0.0;   // 0 plain, 1 glass-coated (manja)
};

struct PlayerConfig {
  std::string name;
  std::string kite = "rectangle";  // a design name or .kite path
  // The design's own text (a .kite file's content), carried with the match (issue #35): a
  // config read from a replay or an announcement that has its `design` record fills it, and the
  // match is built from it, whatever the asset folder holds. Empty: read `kite` from the asset
  // folder (make_match fills it then, so that what is recorded is what was flown).
  std::string kite_text;
  // The sail's picture (issue #35), as PNG bytes, and their FNV-1a hash, which the config's text
  // records (`texture KITE FNV`); the bytes travel beside the text, in the replay's texture
  // chunks and on the host's kite texture topic, not in it (the announcement is rewritten every
  // second). A config read from text has the hash and not yet the bytes: attach_textures puts
  // them in. make_match reads them from the asset folder where the design names a texture and
  // the config carries no design. 0 and no bytes: the sail is washi.
  std::string texture_png;
  std::uint64_t texture_fnv = 0;
  LineSpec line;
  int team = 0;
  std::string bot;  // "flier", "fighter", "chaos", or empty for a person
};

struct MatchConfig {
  Arena arena;
  std::vector<PlayerConfig> players;  // 2 to 16
  RulesModel rules;
  std::uint64_t seed = 1;
  double wind_m_s = 6.0;
  double wind_direction_deg = 0.0;
  double gustiness = 0.1;
  std::vector<WindChange> schedule;
  double wind_spinup_s = 20.0;
  int wind_hz = 10;                                      // how often the wind grid steps
  Eigen::Vector3i grid_cells = Eigen::Vector3i::Zero();  // instead of the arena's cells (cubic: x sets the size)
  int substeps = 2;
  double dt_s = 1.0 / 120.0;
};

struct Match {
  MatchConfig config;
  Model model;
  State state;
  StepWorkspace workspace;  // what its steps work in; not state (a copy of the match starts its own)
};

constexpr int kMinPlayers = 2;
constexpr int kMaxPlayers = 16;
// The match's wind is projected to issue #3's accuracy, max |div u| dx / U <= 1e-3, not to the
// 1e-4 that `kenka wind` and a lone flight over an arena use: the velocity that the divergence
// left over stands for, about a thousandth of the wind (6 mm/s at 6 m/s), is a hundredth of the
// gusts and far below what 3 m cells resolve, and the projection takes about half the
// iterations (bench/RESULTS.md, session 14).
constexpr double kMatchWindDivergence = 1e-3;

// Builds the world: each player stands on a row across the wind in the arena's spawn area,
// its kite launched downwind. Throws std::invalid_argument or AssetError naming the problem.
Match make_match(const MatchConfig& config, const AeroTable& aero);

// The sail pictures a config holds, by kite name (a name's players share one design).
std::map<std::string, std::string> textures_of(const MatchConfig& config);
// Gives each player whose config records a picture the bytes `by_kite` holds for its kite,
// checked against the recorded hash and kenka/design_rules.hpp's texture limits. Returns ""
// or one line naming the first kite whose picture is missing (`require_all`), or whose bytes
// are not the ones recorded; nothing changes then. Pictures no player records are ignored.
std::string attach_textures(MatchConfig& config, const std::map<std::string, std::string>& by_kite, bool require_all);

// Gives `p` the sail picture `png` (PNG bytes; empty: none) with its hash.
void set_texture(PlayerConfig& p, std::string png);

// The standard match of issue #4's benchmark: kites of mixed shapes (rectangle, diamond, yakko,
// rokkaku in turn, with the designs' own tails), 100 m lines in 100 segments, the meadow at
// 64 x 32 x 64 wind cells updated at 30 Hz, fighters and fliers in turn.
MatchConfig standard_match(int players, std::uint64_t seed);

}  // namespace kenka
