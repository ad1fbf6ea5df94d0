// Bot controllers (issue #4). Each reads a `View`: what a player on the field could know.
#include "kenka/bots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "contact/line_crossing.hpp"
#include "kenka/rng.hpp"

namespace kenka {

using detail::closest_crossing;
using detail::LineCrossing;

bool parse_bot_kind(const std::string& name, BotKind& out) {
  if (name == "flier") {
    out = BotKind::Flier;
  } else if (name == "fighter") {
    out = BotKind::Fighter;
  } else if (name == "chaos") {
    out = BotKind::Chaos;
  } else {
    return false;
  }
  return true;
}

const char* bot_name(BotKind kind) {
  switch (kind) {
    case BotKind::Flier:
      return "flier";
    case BotKind::Fighter:
      return "fighter";
    case BotKind::Chaos:
      return "chaos";
  }
  return "?";
}

namespace {

// What a player knows: its body, its kite, the pull on its hand, the others' kites and lines
// as seen, the field's edge and the clock.
struct View {
  Vec2 body;
  Vec3 hand, kite, kite_v;
  double line_m = 0.0, tension_n = 0.0, elevation_deg = 0.0;
  bool own_down = false;
  Vec2 downwind;  // from the hand toward the kite, on the ground
  Vec2 field_lo, field_hi;
  double t_s = 0.0;
  double top_speed = 6.0, max_reel = 5.0, max_line = 1000.0;
};

View view_of(const Model& m, const State& s, int i) {
  View v;
  const FlierState& f = s.fliers[i];
  v.body = s.players[i].x;
  v.hand = f.hand;
  v.kite = f.kite.x;
  v.kite_v = f.kite.v;
  v.line_m = f.line.length_m();
  v.tension_n = hand_tension_n(f);
  v.elevation_deg = elevation_deg(f);
  v.own_down = f.line_cut || (i < static_cast<int>(s.progress.down.size()) && s.progress.down[i]);
  Vec2 d = (f.kite.x - f.hand).head<2>();
  v.downwind = d.norm() > 1e-6 ? Vec2(d / d.norm()) : Vec2(1.0, 0.0);
  v.field_lo = m.ground_players.lo;
  v.field_hi = m.ground_players.hi;
  v.t_s = static_cast<double>(s.tick) * m.dt_s;
  v.top_speed = m.ground_players.players[i].top_speed_m_s;
  v.max_reel = m.fliers[i].max_reel_m_s;
  v.max_line = m.fliers[i].max_line_m;
  return v;
}

Vec2 clamp_speed(const Vec2& v, double top) {
  return v.norm() > top ? Vec2(v * (top / v.norm())) : v;
}

// Keeps a body a few metres inside the field: a walk toward the edge is turned back.
Vec2 keep_inside(const View& v, Vec2 walk) {
  constexpr double kMargin_m = 5.0;
  for (int a = 0; a < 2; ++a) {
    if (v.body[a] < v.field_lo[a] + kMargin_m) walk[a] = std::max(walk[a], 1.0);
    if (v.body[a] > v.field_hi[a] - kMargin_m) walk[a] = std::min(walk[a], -1.0);
  }
  return walk;
}

// The flier: holds its kite at a target elevation. A kite sinking in a lull gets airspeed from
// its flier backing away upwind (the classic launch and rescue); one above the target is
// eased back toward the flier's stand. No line out or in.
PlayerInput flier(const View& v, const BotSettings& b, const Vec2& home) {
  PlayerInput in;
  if (v.own_down) return in;
  const double error_deg = b.target_elevation_deg - v.elevation_deg;
  // Elevation rate from the kite's velocity across the line (positive: climbing).
  const Vec3 d = v.kite - v.hand;
  const Vec3 up_across = (Vec3(0, 0, 1) - d.normalized() * d.normalized().z()).normalized();
  const double rate_deg_s = v.kite_v.dot(up_across) / std::max(d.norm(), 1.0) * kDegPerRad;
  const double back = 0.12 * error_deg - 0.08 * rate_deg_s;  // m/s upwind
  Vec2 walk = -std::clamp(back, -1.0, 4.0) * v.downwind;
  // Drift home slowly so that a flier does not wander off its stand.
  walk += 0.3 * (home - v.body);
  in.walk_m_s = keep_inside(v, clamp_speed(walk, v.top_speed));
  return in;
}

// The fighter: picks the nearest opponent kite still flying, moves its own line onto that
// kite's line and saws: the hand pulls and eases along its line while line is paid out
// through the contact, so its own wear spreads along its line while the opponent's, held
// still, wears at one spot.
PlayerInput fighter(const Model& m, const State& s, int self, const View& v, const Vec2& home) {
  PlayerInput in;
  if (v.own_down) return in;
  // The target.
  int target = -1;
  double best = 1e30;
  for (int j = 0; j < static_cast<int>(s.fliers.size()); ++j) {
    if (j == self) continue;
    const bool down = s.fliers[j].line_cut || (j < static_cast<int>(s.progress.down.size()) && s.progress.down[j]);
    if (down) continue;
    const bool team_mate = m.rules.teams && m.ground_players.players[j].team == m.ground_players.players[self].team;
    if (team_mate) continue;
    const double dist = (s.fliers[j].kite.x - v.kite).norm();
    if (dist < best) best = dist, target = j;
  }
  if (target < 0) return flier(v, BotSettings{}, home);
  const ChainState& mine = s.fliers[self].line;
  const ChainState& theirs = s.fliers[target].line;
  const double r_sum = 0.5 * (m.fliers[self].line.width_m + m.fliers[target].line.width_m);
  const Vec2 own_downwind = v.downwind;
  // Where the two lines cross as seen from above, and how far apart they are there in height
  // (a flier sees that one line passes over the other).
  const LineCrossing seen = closest_crossing(mine.x, theirs.x);
  const bool crossing = seen.found;
  const double dz = seen.dz_m, best_gap = seen.gap_m;
  Vec2 walk = Vec2::Zero();
  const double strength = m.fliers[self].line.breaking_load_n;
  if (!crossing) {
    // Step over to the far side of the target's line, a little upwind of its flier (so that
    // one's own line, starting further back, passes over the other), going round the flier.
    const Vec2 ht = s.fliers[target].hand.head<2>(), kt = s.fliers[target].kite.x.head<2>();
    const Vec2 dt = (kt - ht).normalized();
    const Vec2 left(-dt.y(), dt.x());
    const double kite_side = (v.kite.head<2>() - ht).dot(left) >= 0.0 ? 1.0 : -1.0;
    // As far across as the kites are apart, so that the lines cross about halfway up rather
    // than at the fliers' hands.
    const double kites_apart = std::abs((v.kite.head<2>() - kt).dot(left));
    const Vec2 goal = ht - kite_side * std::clamp(kites_apart + 2.0, 4.0, 15.0) * left - 2.0 * dt;
    walk = clamp_speed(1.5 * (goal - v.body), 3.0);
    in.reel_rate_m_s = 0.0;
  } else if (best_gap > r_sum + 0.05) {
    // Bring one's own line down onto the other: stepping toward the other flier's row (downwind)
    // lowers one's line where it crosses, stepping back raises it.
    const double speed = std::clamp(0.5 * std::abs(dz), 0.3, 1.5);
    walk = (dz > 0.0 ? speed : -speed) * own_downwind;
  } else {
    // Saw: stand and press gently, and pull line in and let it out again through the contact
    // (the reel at up to 3 m/s, every 2 s, a little more out than in: the fighters' pull and
    // let-out), so that one's own line slides along itself while the crossing stays where it
    // is on the other line.
    const double phase = std::sin(2.0 * kPi * 0.5 * v.t_s);
    walk = (dz > 0.0 ? 0.2 : -0.2) * own_downwind;
    in.reel_rate_m_s = std::min(3.0, v.max_reel) * phase + 0.3;
    if (v.line_m > 0.95 * v.max_line) in.reel_rate_m_s = std::min(in.reel_rate_m_s, 0.0);
  }
  // Never pull a line near its strength: walk toward the kite and let line out instead.
  if (v.tension_n > 0.5 * strength) {
    walk = 1.5 * v.downwind;
    in.reel_rate_m_s = std::max(in.reel_rate_m_s, 1.0);
  }
  in.walk_m_s = keep_inside(v, clamp_speed(walk, v.top_speed));
  in.workspace_m =
      in.workspace_m.cwiseMax(Vec3::Constant(-kWorkspaceClamp_m)).cwiseMin(Vec3::Constant(kWorkspaceClamp_m));
  return in;
}

// Chaos: random but valid inputs, a new choice every half second, seeded by the match seed, the
// player and the clock only.
PlayerInput chaos(const View& v, int self, std::uint64_t tick, double dt_s, const BotSettings& b) {
  const auto every = static_cast<std::uint64_t>(std::max(1.0, std::round(0.5 / dt_s)));
  Rng rng(b.seed * 0x9e3779b97f4a7c15ull + static_cast<std::uint64_t>(self) * 0x632be59bd9b4e019ull + tick / every);
  PlayerInput in;
  for (int a = 0; a < 3; ++a) in.workspace_m[a] = rng.uniform(-0.9, 0.9) * kWorkspaceHalf_m;
  const double angle = rng.uniform(0.0, 2.0 * kPi), speed = rng.uniform(0.0, v.top_speed);
  in.walk_m_s = keep_inside(v, Vec2(std::cos(angle), std::sin(angle)) * speed);
  in.reel_rate_m_s = rng.uniform(-0.9, 0.9) * v.max_reel;
  in.buttons = static_cast<std::uint32_t>(rng.next() & 0xffu);
  return in;
}

}  // namespace

PlayerInput bot_input(BotKind kind, const Model& model, const State& state, int player, const BotSettings& settings) {
  const View v = view_of(model, state, player);
  const Vec2 home = model.ground_players.players[player].home_m;
  PlayerInput in;
  switch (kind) {
    case BotKind::Flier:
      in = flier(v, settings, home);
      break;
    case BotKind::Fighter:
      in = fighter(model, state, player, v, home);
      break;
    case BotKind::Chaos:
      return chaos(v, player, state.tick, model.dt_s, settings);
  }
  // A hand on a device moves smoothly: at most 0.3 m/s in the workspace (1.5 m/s of the hand).
  const Vec3& was = state.players[player].workspace_m;
  Vec3 step_m = in.workspace_m - was;
  const double most = 0.3 * model.dt_s;
  if (step_m.norm() > most) step_m *= most / step_m.norm();
  in.workspace_m = was + step_m;
  return in;
}

}  // namespace kenka
