// The rules (issue #4): a kite is down when it is cut or lies on the ground; a cut scores for
// the cutter, more for a cut high up (the Sanjo battles prize a cut in the sky); the last kite
// flying (or, in teams, the last team) scores at the end; the match ends on its clock or when
// one kite (or team) is left.
#include <algorithm>
#include <cmath>

#include "fight/fight_stages.hpp"

namespace kenka {

const char* event_name(EventKind kind) {
  switch (kind) {
    case EventKind::Start:
      return "start";
    case EventKind::Contact:
      return "contact";
    case EventKind::Cut:
      return "cut";
    case EventKind::KiteDown:
      return "kite_down";
    case EventKind::End:
      return "end";
  }
  return "?";
}

namespace detail {

void apply_rules(const Model& model, State& state, std::vector<MatchEvent>& events) {
  const RulesModel& r = model.rules;
  MatchProgress& m = state.progress;
  const std::size_t n = state.fliers.size();
  if (m.over) return;
  m.score.resize(n, 0.0);
  m.down.resize(n, 0);
  if (!m.started) {
    m.started = true;
    events.push_back({state.tick, EventKind::Start, -1, -1, 0.0});
  }
  auto team = [&](int i) {
    return r.teams && i < static_cast<int>(model.ground_players.players.size()) ? model.ground_players.players[i].team
                                                                                : i;
  };
  // Cuts scored this tick (cut_lines ran just before).
  for (const MatchEvent& e : events) {
    if (e.kind != EventKind::Cut || e.tick != state.tick) continue;
    if (e.other >= 0 && team(e.other) != team(e.player)) {
      m.score[e.other] += r.points_cut + r.points_per_cut_height_m * std::max(0.0, e.height_m);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (m.down[i]) continue;
    const FlierState& f = state.fliers[i];
    const double ground = model.ground.height_at(f.kite.x.x(), f.kite.x.y());
    const bool grace = state.tick * model.dt_s < r.launch_grace_s;
    if (f.line_cut || (!grace && f.kite.x.z() - ground < r.kite_down_height_m)) {
      m.down[i] = 1;
      events.push_back({state.tick, EventKind::KiteDown, static_cast<int>(i), -1, f.kite.x.z()});
    }
  }
  // Who is still flying, by team.
  std::vector<int> teams_up;
  for (std::size_t i = 0; i < n; ++i) {
    if (!m.down[i] && std::find(teams_up.begin(), teams_up.end(), team(static_cast<int>(i))) == teams_up.end()) {
      teams_up.push_back(team(static_cast<int>(i)));
    }
  }
  const double t = (static_cast<double>(state.tick) + 1.0) * model.dt_s;
  const bool last_one = n > 1 && teams_up.size() <= 1;
  if (t >= r.match_s || last_one) {
    if (teams_up.size() == 1) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!m.down[i]) m.score[i] += r.points_last_flying;
      }
    }
    m.over = true;
    events.push_back({state.tick, EventKind::End, -1, -1, 0.0});
  }
}

}  // namespace detail
}  // namespace kenka
