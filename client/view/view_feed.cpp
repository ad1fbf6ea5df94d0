#include "client/view/view_feed.hpp"

#include <algorithm>

namespace kenka::client {

State view_state(const WorldView& world, int me, double display_tick, const Vec3& workspace_now) {
  const State& w = world.state();
  State s;
  s.tick = w.tick;
  s.fliers = w.fliers;
  s.players = w.players;
  s.progress = w.progress;
  for (int i = 0; i < world.players(); ++i) {
    if (i == me) continue;
    const net::KiteView k = world.kite_at(i, display_tick);
    s.fliers[i].kite.x = k.kite;
    s.fliers[i].kite.q = k.attitude;
  }
  const Model& m = world.model();
  if (me >= 0 && me < static_cast<int>(s.players.size()) && me < static_cast<int>(m.ground_players.players.size())) {
    const PlayerModel& pm = m.ground_players.players[me];
    const Vec2 body = s.players[me].x;
    const double ground = m.ground.height_at(body.x(), body.y());
    Vec3 hand = Vec3(body.x(), body.y(), ground + pm.shoulder_height_m) + pm.workspace_scale * workspace_now;
    hand.z() = std::max(hand.z(), ground + 0.05);
    FlierState& f = s.fliers[me];
    f.hand = hand;
    if (!f.line.x.empty()) f.line.x.front() = hand;
  }
  return s;
}

ViewFacts view_facts(const MatchClient& c, const std::deque<std::string>& events, const std::string& touching,
                     double reel_rate_m_s) {
  ViewFacts f;
  const WorldView& w = c.world();
  const int me = c.player();
  f.phase = c.phase() == kenka_net_LOBBY ? "waiting" : c.running() ? "running" : "over";
  f.waiting_for = c.free_slots();
  f.slot_free = c.slot_free();
  f.clock_s = static_cast<double>(w.state().tick) * w.model().dt_s;
  f.left_s = c.match_s() > 0.0 ? std::max(0.0, c.match_s() - f.clock_s) : -1.0;
  if (me >= 0 && me < w.players()) {
    const net::KiteView& k = w.kite(me);
    f.tension_n = c.haptic().valid ? c.haptic().tension_n : k.tension_n;
    f.breaking_n = w.model().fliers[me].line.breaking_load_n;
    f.line_m = k.line_m;
    f.kite_height_m = k.kite.z() - w.model().ground.height_at(k.kite.x(), k.kite.y());
  }
  f.reel = reel_rate_m_s > 1e-9 ? "out" : reel_rate_m_s < -1e-9 ? "in" : "stop";
  f.wind_m_s = w.last().wind_m_s;
  f.touching = touching;
  f.events.assign(events.begin(), events.end());
  return f;
}

}  // namespace kenka::client
