// The fight (issue #4, the paper's section 6): lines that touch, hook and saw at each other,
// wear that cuts them, players who walk on the ground, and the rules that score it. These are
// parts of the world's Model and State (world.hpp); a world without them (kenka fly) leaves
// them empty and disabled.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kenka/math.hpp"
#include "kenka/wear_record.hpp"

namespace kenka {

// How lines, tails and kites touch.
struct ContactModel {
  bool enabled = false;
  // Coulomb friction of line on line: dry polymer on polymer is 0.1-0.3 (Hutchings & Shipway,
  // "Tribology", 2nd ed. 2017, table 3.2: nylon on nylon 0.15-0.25); a glass-coated line grips
  // more.
  double line_friction = 0.25;
  // A line or kite on a kite's washi and bamboo: no measurement of paper on line was found; taken
  // as a little above the top of the polymer-on-polymer range of the same table.
  double kite_friction = 0.3;
  double kite_thickness_m = 0.03;  // a kite as a thin box: sail and spars
  // Archard's law, V = K F_n s / H: worn volume from the normal force F_n and the sliding
  // distance s, for a line of indentation hardness H. Dimensionless K: mild adhesive wear of
  // polymers 1e-6 to 1e-4, two-body abrasion 1e-3 to 1e-1 (Hutchings & Shipway 2017, ch. 5-6;
  // the glass grit of a fighting line is an abrasive). K grows linearly with the other line's
  // abrasiveness from plain to glass-coated.
  double wear_plain = 1.0e-5;
  double wear_abrasive = 1.0e-1;
  double wear_bin_m = 0.001;    // wear is kept per this much of a line's length: about a line's width
  double hook_release_m = 1.0;  // lines further apart than this forget that they crossed
};

// A crossing of two lines (or tails) that is being tracked: which side of line a line b lies,
// so that a fast line cannot pass through another between two substeps, and where along each
// (material coordinates) so that the crossing can slide and its wear be laid along the lines.
struct Hook {
  int flier_a = 0, chain_a = 0, flier_b = 0, chain_b = 0;  // chain: 0 the line, 1 + t tail t, -1 the cut-off rest
  double s_a_m = 0.0, s_b_m = 0.0;                         // material coordinates of the crossing on each
  int side = 1;                                            // sign of (b - a) . (t_a x t_b) when first met
  std::uint64_t since_tick = 0;
};

struct ContactState {
  std::vector<Hook> hooks;  // sorted by (flier_a, chain_a, flier_b, chain_b, s_a)
};

// A player on the ground (Box2D body).
struct PlayerModel {
  std::string name;
  int team = 0;
  double radius_m = 0.3;
  double top_speed_m_s = 6.0;  // a fast run backwards over grass
  // The hand: the device's workspace (metres, x right, y forward, z up, origin at its centre)
  // scaled by `workspace_scale` about a point `shoulder_height_m` above the body.
  double shoulder_height_m = 1.4;
  double workspace_scale = 5.0;  // a PHANTOM's ~0.16 m reach becomes an arm's 0.8 m
  Vec2 home_m = Vec2::Zero();    // where the player stood at the start
};

struct Obstacle2D {
  Vec2 lo, hi;  // a building's footprint
};

struct GroundModel2D {
  bool enabled = false;
  std::vector<PlayerModel> players;  // one per flier
  std::vector<Obstacle2D> obstacles;
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  // players stay inside
};

struct PlayerState {
  Vec2 x = Vec2::Zero();
  Vec2 v = Vec2::Zero();
  Vec3 workspace_m = Vec3::Zero();  // last valid device position
  bool connected = true;
};

// What a player sends each tick.
struct PlayerInput {
  Vec3 workspace_m = Vec3::Zero();  // device position in its workspace, metres
  double reel_rate_m_s = 0.0;       // > 0 lets line out
  Vec2 walk_m_s = Vec2::Zero();     // wanted ground velocity (capped at the top speed)
  std::uint32_t buttons = 0;
};
constexpr double kWorkspaceHalf_m = 0.25;  // a device position beyond this is rejected
// Where a bot's hand and a device's stylus are held before they become an input: 1 cm inside
// the workspace's half width, so that a hand pushed to the edge stays a valid input, never one
// beyond kWorkspaceHalf_m that is counted and ignored.
constexpr double kWorkspaceClamp_m = 0.24;
static_assert(kWorkspaceClamp_m < kWorkspaceHalf_m);

// Scoring (free-for-all or two teams).
struct RulesModel {
  bool enabled = false;
  bool teams = false;
  double match_s = 180.0;
  double points_cut = 10.0;
  double points_per_cut_height_m = 0.2;  // a cut high in the sky is prized (Sanjo battles)
  double points_last_flying = 20.0;
  double kite_down_height_m = 0.5;  // a kite whose centre is this low is down
  double launch_grace_s = 10.0;     // a kite that touches down this early is relaunched, not out
};

enum class EventKind : std::uint8_t { Start, Contact, Cut, KiteDown, End };
const char* event_name(EventKind kind);

struct MatchEvent {
  std::uint64_t tick = 0;
  EventKind kind = EventKind::Start;
  int player = -1;        // the cut or downed kite's player; for a contact, one of the two
  int other = -1;         // the cutter; the other line of a contact
  double height_m = 0.0;  // of a cut or contact
};

struct MatchProgress {
  bool started = false, over = false;
  std::vector<double> score;       // per player
  std::vector<std::uint8_t> down;  // per player: kite cut or fallen
};

}  // namespace kenka
