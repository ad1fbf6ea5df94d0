#include "client/world_view.hpp"

#include <algorithm>

#include "kenka/replay.hpp"

namespace kenka::client {

WorldView::WorldView(const std::string& config_text, const AeroTable& aero) : aero_(&aero) {
  make(config_from_text(config_text, "the host's announced config", arena_ref_), aero);
}

void WorldView::make(MatchConfig c, const AeroTable& aero) {
  // The client's wind is not simulated (the snapshots say what the kites do): no spin-up.
  c.wind_spinup_s = 0.0;
  match_ = make_match(c, aero);
  origin_ = net::quantisation_origin(c.arena.size_m);
  tracks_.assign(players(), Track{});
  last_ = net::SnapshotView{};
  snapshots_ = 0;
}

bool WorldView::adopt(const std::string& config_text) {
  std::string arena;
  MatchConfig c = config_from_text(config_text, "the host's announced config", arena);
  const std::vector<PlayerConfig>& now = match_.config.players;
  bool same = c.players.size() == now.size() && arena == arena_ref_;
  for (std::size_t i = 0; same && i < now.size(); ++i)
    same = c.players[i].kite == now[i].kite && c.players[i].kite_text == now[i].kite_text &&
           c.players[i].texture_fnv == now[i].texture_fnv;
  if (same) return false;
  for (std::size_t i = 0; i < c.players.size() && i < now.size(); ++i)
    if (!now[i].name.empty()) c.players[i].name = now[i].name;
  arena_ref_ = arena;
  make(std::move(c), *aero_);
  return true;
}

bool WorldView::attach_pictures(const std::map<std::string, std::string>& by_kite) {
  bool any = false;
  for (const auto& [kite, png] : by_kite) {
    bool wanted = false;
    for (const PlayerConfig& p : match_.config.players)
      wanted = wanted || (p.kite == kite && p.texture_fnv != 0 && p.texture_png.empty());
    if (wanted && attach_textures(match_.config, {{kite, png}}, false).empty()) any = true;
  }
  return any;
}

namespace {

// A chain from the points a snapshot sent: the rest lengths are the chords, scaled to the
// line paid out where that is known, so that a bot reads the right length.
void fill_chain(ChainState& c, const std::vector<Vec3>& pts, double length_m) {
  const int n = static_cast<int>(pts.size());
  std::vector<Vec3> v(n, Vec3::Zero());
  c.x = pts;
  c.v = v;
  c.rest_m.assign(n - 1, 0.0);
  double chord = 0.0;
  for (int i = 0; i + 1 < n; ++i) chord += (c.rest_m[i] = (pts[i + 1] - pts[i]).norm());
  if (length_m > 0.0 && chord > 1e-9) {
    for (double& r : c.rest_m) r *= length_m / chord;
  }
  c.material_m.assign(n, 0.0);
  for (int i = n - 2; i >= 0; --i) c.material_m[i] = c.material_m[i + 1] + c.rest_m[i];
  c.tension_n.resize(n - 1, 0.0);
}

}  // namespace

std::string WorldView::apply(const kenka_net_Snapshot& s) {
  if (snapshots_ > 0 && s.tick <= last_.tick) return "";  // an old one, overtaken
  net::SnapshotView v;
  try {
    v = net::decode_snapshot(s, origin_, players());
  } catch (const std::exception& e) {
    return e.what();
  }
  State& st = match_.state;
  for (const net::KiteView& k : v.kites) {
    const int i = k.player;
    Track& tr = tracks_[i];
    FlierState& f = st.fliers[i];
    if (i < static_cast<int>(st.players.size())) st.players[i].x = k.body;
    f.hand = k.hand;
    f.kite.x = k.kite;
    f.kite.v = k.kite_v;
    f.kite.q = k.attitude;
    f.line_cut = k.cut;
    // The client's world never steps, so the rules never size these: the snapshots do.
    if (st.progress.down.size() != st.fliers.size()) st.progress.down.resize(st.fliers.size(), 0);
    st.progress.down[i] = k.down;
    // Until its shape arrives, a line runs straight from the hand to the kite.
    if (f.line.x.size() < 2 || !tr.have) fill_chain(f.line, {k.hand, k.kite}, k.line_m);
    // The line keeps its last shape; its rest lengths follow the line paid out.
    double sum = 0.0;
    for (double r : f.line.rest_m) sum += r;
    if (sum > 1e-9 && k.line_m > 0.0) {
      for (double& r : f.line.rest_m) r *= k.line_m / sum;
    }
    if (!f.line.tension_n.empty()) f.line.tension_n.front() = k.tension_n;
    tr.prev = tr.have ? tr.last : k;
    tr.prev_tick = tr.have ? tr.last_tick : v.tick;
    tr.last = k;
    tr.last_tick = v.tick;
    tr.have = true;
  }
  if (!v.score.empty()) {
    st.progress.score.resize(st.fliers.size(), 0.0);
    for (int i = 0; i < static_cast<int>(v.score.size()) && i < players(); ++i) st.progress.score[i] = v.score[i];
  }
  for (const net::ChainView& c : v.chains) {
    FlierState& f = st.fliers[c.player];
    const Track& tr = tracks_[c.player];
    if (c.chain == 0) {
      fill_chain(f.line, c.points, tr.have ? tr.last.line_m : 0.0);
      if (!f.line.tension_n.empty() && tr.have) f.line.tension_n.front() = tr.last.tension_n;
    } else if (c.chain == 1) {
      fill_chain(f.remnant, c.points, 0.0);
    } else if (c.chain - 2 < static_cast<int>(f.tails.size())) {
      fill_chain(f.tails[c.chain - 2], c.points, 0.0);
    }
  }
  st.tick = v.tick;
  last_ = std::move(v);
  ++snapshots_;
  return "";
}

void WorldView::name_player(int player, const std::string& name) {
  if (player < 0 || player >= players() || name.empty()) return;
  if (player < static_cast<int>(match_.config.players.size())) match_.config.players[player].name = name;
  if (player < static_cast<int>(match_.model.ground_players.players.size()))
    match_.model.ground_players.players[player].name = name;
}

net::KiteView WorldView::kite_at(int player, double tick) const {
  if (player < 0 || player >= static_cast<int>(tracks_.size()) || !tracks_[player].have) {
    net::KiteView k;
    k.player = player;
    return k;
  }
  const Track& tr = tracks_[player];
  const net::KiteView& a = tr.prev;
  const net::KiteView& b = tr.last;
  if (tr.last_tick == tr.prev_tick) return b;
  const double u = std::clamp(
      (tick - static_cast<double>(tr.prev_tick)) / static_cast<double>(tr.last_tick - tr.prev_tick), 0.0, 1.0);
  net::KiteView k = u < 0.5 ? a : b;
  k.body = a.body + u * (b.body - a.body);
  k.hand = a.hand + u * (b.hand - a.hand);
  k.kite = a.kite + u * (b.kite - a.kite);
  k.kite_v = a.kite_v + u * (b.kite_v - a.kite_v);
  k.attitude = a.attitude.slerp(u, b.attitude);
  k.line_m = a.line_m + u * (b.line_m - a.line_m);
  k.tension_n = a.tension_n + u * (b.tension_n - a.tension_n);
  return k;
}

}  // namespace kenka::client
