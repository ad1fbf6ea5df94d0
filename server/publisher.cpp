#include "server/publisher.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "kenka/hand_feel.hpp"
#include "kenka/replay.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/wire_auth.hpp"
#include "server/host_report.hpp"

namespace kenka::server {

namespace {

kenka_net_EventKind wire_kind(EventKind k) {
  switch (k) {
    case EventKind::Start:
      return kenka_net_START;
    case EventKind::Contact:
      return kenka_net_CONTACT;
    case EventKind::Cut:
      return kenka_net_CUT;
    case EventKind::KiteDown:
      return kenka_net_KITE_DOWN;
    case EventKind::End:
      return kenka_net_END;
  }
  return kenka_net_START;
}

}  // namespace

Publisher::Publisher(const HostSettings& set, const Match& match, const SlotTable& slots, const HostLog& log)
    : set_(set), match_(match), slots_(slots), log_(log) {
  check_budget();
  origin_ = net::quantisation_origin(set_.config.arena.size_m);
  for (std::size_t i = 0; i < set_.config.players.size(); ++i)
    player_plan_.emplace_back(static_cast<int>(i), set_.snapshot_hz);
  public_plan_ = net::SnapshotPlanner(-1, public_hz());
  restate_config();
}

std::size_t Publisher::player_budget_bytes() const {
  const double b = set_.budget_kbit_s * 1000.0 / 8.0 / set_.snapshot_hz - net::haptic_feed_bytes();
  return static_cast<std::size_t>(std::max(0.0, b));
}

std::size_t Publisher::public_budget_bytes() const {
  return static_cast<std::size_t>(set_.budget_kbit_s * 1000.0 / 8.0 / public_hz());
}

void Publisher::check_budget() {
  const auto need = [&](int viewer, int hz, std::size_t have, const char* what) {
    const std::size_t min = net::SnapshotPlanner::min_budget_bytes(static_cast<int>(set_.config.players.size()), viewer,
                                                                   set_.match_id.size());
    if (have >= min) return;
    throw std::invalid_argument("--budget " + std::to_string(static_cast<int>(set_.budget_kbit_s)) + " kbit/s leaves " +
                                std::to_string(have) + " bytes for each of " + what + " at " + std::to_string(hz) +
                                " Hz; it needs " + std::to_string(min) + " (raise --budget or lower --snapshot)");
  };
  need(0, set_.snapshot_hz, player_budget_bytes(), "a player's snapshots");
  const int players = static_cast<int>(set_.config.players.size());
  const std::size_t public_min = net::SnapshotPlanner::min_budget_bytes(players, -1, set_.match_id.size());
  public_hz_ = 0;
  for (int hz = std::min(set_.snapshot_hz, 60); hz >= 1 && public_hz_ == 0; --hz) {
    if (set_.tick_hz % hz == 0 && set_.budget_kbit_s * 1000.0 / 8.0 / hz >= static_cast<double>(public_min))
      public_hz_ = hz;
  }
  if (public_hz_ == 0) {
    throw std::invalid_argument("--budget " + std::to_string(static_cast<int>(set_.budget_kbit_s)) +
                                " kbit/s cannot carry every kite of " + std::to_string(players) +
                                " players even once a second (raise --budget)");
  }
}

void Publisher::open(net::EntityScope& scope, const net::Topics& topics) {
  ann_w_ = net::make_writer(scope.publisher(), topics.announcement, net::QosKind::Announcement);
  ann_r_ = net::make_reader(scope.subscriber(), topics.announcement, net::QosKind::Announcement);
  dds_guid_t g;
  net::check(dds_get_guid(scope.participant(), &g), "reading the host's own GUID");
  own_guid_ = net::guid_text(g);
  snap_w_ = net::make_writer(scope.publisher(), topics.snapshot, net::QosKind::Snapshot);
  event_w_ = net::make_writer(scope.publisher(), topics.event, net::QosKind::Event);
  texture_w_ = net::make_writer(scope.publisher(), topics.kite_texture, net::QosKind::KiteTexture);
  bytes_to_player_.assign(slots_.size(), 0);
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const dds_entity_t pub = scope.publisher_in(net::player_partition(set_.match_id, static_cast<int>(i)));
    haptic_w_.push_back(net::make_writer(pub, topics.haptic, net::QosKind::Haptic));
    player_snap_w_.push_back(net::make_writer(pub, topics.snapshot, net::QosKind::Snapshot));
  }
}

void Publisher::watch_rivals() {
  void* samples[8] = {nullptr};
  dds_sample_info_t infos[8];
  for (;;) {
    const dds_return_t n = dds_take(ann_r_, samples, infos, 8, 8);
    if (n <= 0) break;
    for (int k = 0; k < n; ++k) {
      if (!infos[k].valid_data) {
        if (infos[k].instance_state != DDS_IST_ALIVE) others_.erase(infos[k].instance_handle);
        continue;
      }
      const auto* a = static_cast<const kenka_net_Announcement*>(samples[k]);
      if (std::strncmp(a->match_id, set_.match_id.c_str(), sizeof a->match_id) != 0) {
        // Another match: a suggestion for a player this one has no room for (the player's
        // client checks its signature and key again when it joins).
        if (a->protocol == kenka_net_kProtocolVersion &&
            (others_.size() < 256 || others_.count(infos[k].instance_handle))) {
          OtherMatch& o = others_[infos[k].instance_handle];
          o.id = net::printable_text(a->match_id);
          o.label = net::printable_text(a->label);
          o.arena = net::printable_text(a->arena);
          o.phase = a->phase;
          o.slots = a->slots;
          o.free = std::min<int>(a->free_slots, a->slots);
          o.start_in_s = a->start_in_s;
        }
        continue;
      }
      dds_guid_t g;
      if (!net::writer_participant(ann_r_, infos[k].publication_handle, g)) continue;
      const std::string who = net::guid_text(g);
      if (who == own_guid_ || rivals_.size() >= 64 || !rivals_.insert(who).second) continue;
      const std::string fp = net::fingerprint(net::key_of(a->host_sign_key));
      log_("warning: participant " + who.substr(0, 12) + " also announces match " + set_.match_id + " (key " + fp +
               "); this host's key is " + net::fingerprint(slots_.host_key().public_key) +
               ": clients stay with the host whose key they joined; pick another --id for a second match",
           Json{{"event", "rival_host"}, {"participant", who}, {"key", fp}});
    }
    dds_return_loan(ann_r_, samples, n);
  }
}

std::string Publisher::another_match() const {
  const OtherMatch* best = nullptr;
  auto soon = [](const OtherMatch& o) {
    return o.phase == kenka_net_RUNNING ? 0.0 : o.start_in_s < 0 ? 1e9 : o.start_in_s;
  };
  for (const auto& [h, o] : others_) {
    if (o.free <= 0 || (o.phase != kenka_net_LOBBY && o.phase != kenka_net_RUNNING) || o.id.empty()) continue;
    if (!best) {
      best = &o;
      continue;
    }
    const bool ours = o.label == set_.label, best_ours = best->label == set_.label;
    if (ours != best_ours ? ours : soon(o) != soon(*best) ? soon(o) < soon(*best) : o.id < best->id) best = &o;
  }
  if (!best) return std::string();
  return "match " + best->id + " (" + (best->label.empty() ? std::string() : best->label + ", ") + best->arena + ", " +
         std::to_string(best->free) + " of " + std::to_string(best->slots) + " slots free): kenka join --match " +
         best->id;
}

void Publisher::restate_config() {
  config_text_ = config_to_text(set_.config, set_.arena_ref);
}

std::size_t Publisher::publish_textures() {
  std::size_t bytes = 0;
  for (const PlayerConfig& p : set_.config.players) {
    if (p.texture_png.empty()) continue;
    const auto out = textures_out_.find(p.kite);
    if (out != textures_out_.end() && out->second == p.texture_fnv) continue;
    kenka_net_KiteTexture t{};
    net::put(t.match_id, set_.match_id);
    net::put(t.kite, p.kite);
    t.picture._buffer = reinterpret_cast<std::uint8_t*>(const_cast<char*>(p.texture_png.data()));
    t.picture._length = t.picture._maximum = static_cast<std::uint32_t>(p.texture_png.size());
    t.picture._release = false;
    net::seal(t, slots_.host_key(), scratch_);
    net::check(dds_write(texture_w_, &t), "writing a kite's picture");
    textures_out_[p.kite] = p.texture_fnv;
    bytes += p.texture_png.size();
  }
  return bytes;
}

void Publisher::announce(kenka_net_MatchPhase phase) {
  kenka_net_Announcement a{};
  net::put(a.match_id, set_.match_id);
  a.protocol = kenka_net_kProtocolVersion;
  a.incarnation = slots_.incarnation();
  net::put(a.arena, set_.config.arena.name);
  a.phase = phase;
  a.slots = static_cast<std::uint16_t>(slots_.size());
  a.free_slots = static_cast<std::uint16_t>(slots_.free_slots());
  a.tick_hz = static_cast<std::uint16_t>(set_.tick_hz);
  a.snapshot_hz = static_cast<std::uint16_t>(set_.snapshot_hz);
  a.tick = match_.state.tick;
  a.match_s = set_.config.rules.match_s;
  net::put(a.label, set_.label);
  a.start_in_s = phase == kenka_net_LOBBY ? start_in_s_ : 0.0;
  a.config = config_text_.data();
  std::vector<kenka_net_SlotInfo> info(slots_.size());
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    net::put(info[i].name, slots_[i].joined ? slots_[i].name : std::string());
    info[i].bot = slots_[i].bot;
    info[i].connected = slots_[i].connected;
    info[i].team = static_cast<std::int16_t>(set_.config.players[i].team);
    net::put(info[i].kite, set_.config.players[i].kite);
  }
  a.players._buffer = info.data();
  a.players._length = a.players._maximum = static_cast<std::uint32_t>(info.size());
  a.players._release = false;
  net::put_key(a.host_sign_key, slots_.host_key().public_key);
  net::put_key(a.host_kx_key, slots_.host_kx().public_key);
  net::seal(a, slots_.host_key(), scratch_);
  net::check(dds_write(ann_w_, &a), "writing the announcement");
}

std::uint32_t Publisher::event(std::uint64_t tick, kenka_net_EventKind kind, int player, int other, double height_m,
                               const std::string& text) {
  kenka_net_MatchEvent e{};
  net::put(e.match_id, set_.match_id);
  e.seq = event_seq_++;
  e.tick = tick;
  e.kind = kind;
  e.player = static_cast<std::int16_t>(player);
  e.other = static_cast<std::int16_t>(other);
  e.height_m = static_cast<float>(height_m);
  net::put(e.text, text);
  net::seal(e, slots_.host_key(), scratch_);
  net::check(dds_write(event_w_, &e), "writing an event");
  return e.seq;
}

void Publisher::report_events(const StepReport& r) {
  for (const MatchEvent& e : r.events) {
    if (e.kind == EventKind::Contact) {  // lines that part and touch again within a second: one contact
      const auto key = std::make_pair(std::min(e.player, e.other), std::max(e.player, e.other));
      const auto it = last_contact_.find(key);
      const bool again = it != last_contact_.end() && e.tick - it->second < static_cast<std::uint64_t>(set_.tick_hz);
      last_contact_[key] = e.tick;
      if (again) continue;
    }
    const auto name = [&](int i) { return i < 0 ? std::string("-") : slots_[i].name; };
    std::string text = event_name(e.kind);
    if (e.kind == EventKind::Contact) text = "contact " + name(e.player) + " and " + name(e.other);
    if (e.kind == EventKind::Cut)
      text = "cut " + name(e.player) + "'s line" + (e.other >= 0 ? " by " + name(e.other) : "");
    if (e.kind == EventKind::KiteDown) text = "down " + name(e.player) + "'s kite";
    if (e.kind == EventKind::End) text = result_text(slots_, match_.state);
    char head[32];
    std::snprintf(head, sizeof head, "%7.2f s  ", e.tick * match_.model.dt_s);
    log_(head + text, Json{{"event", event_name(e.kind)},
                           {"tick", e.tick},
                           {"player", e.player},
                           {"other", e.other},
                           {"height_m", e.height_m}});
    event(e.tick, wire_kind(e.kind), e.player, e.other, e.height_m, text);
  }
}

void Publisher::send_snapshots(Clock::time_point tick_began) {
  const State& st = match_.state;
  // The last tick always goes out: it carries the final score, which a client shows at the end.
  const bool last = st.progress.over;
  const bool players_due =
      last || st.tick % static_cast<std::uint64_t>(std::max(1, set_.tick_hz / set_.snapshot_hz)) == 0;
  const bool public_due = last || st.tick % static_cast<std::uint64_t>(std::max(1, set_.tick_hz / public_hz())) == 0;
  if (!players_due && !public_due) return;
  std::vector<bool> connected(slots_.size());
  for (std::size_t i = 0; i < slots_.size(); ++i) connected[i] = slots_[i].connected;
  const Vec3 centre(0.5 * set_.config.arena.size_m.x(), 0.5 * set_.config.arena.size_m.y(), 10.0);
  const Vec3 wind = match_.model.wind.has_grid ? sample_wind(match_.model.wind.grid, st.wind, centre)
                                               : match_.model.wind.velocity_m_s;
  const double left_s = std::max(0.0, set_.config.rules.match_s - st.tick * match_.model.dt_s);
  // A player's stream is MACed under its session key; the public one is signed (anyone may
  // read it, and only the host can have written it).
  const auto send = [&](net::SnapshotPlanner& planner, std::size_t budget, dds_entity_t w, int player) {
    const net::SnapshotPlan plan = planner.next(st, set_.match_id.size(), budget);
    net::encode_snapshot(set_.match_id, origin_, st, slots_.input_age(), connected, wind, left_s, plan, snap_);
    const double since_us = std::chrono::duration<double, std::micro>(Clock::now() - tick_began).count();
    snap_.sample.sent_us = static_cast<std::uint16_t>(std::clamp(since_us, 0.0, 65535.0));
    if (player >= 0)
      net::seal_mac(snap_.sample, slots_[player].session.tx, snap_.scratch, snap_.auth);
    else
      net::seal_signature(snap_.sample, slots_.host_key(), snap_.scratch, snap_.auth);
    net::check(dds_write(w, &snap_.sample), "writing a snapshot");
    ++snapshots_;
    const std::size_t bytes = net::snapshot_payload_bytes(snap_.sample);
    snapshot_payload_bytes_ += bytes;
    (player >= 0 ? bytes_to_player_[player] : public_bytes_) += bytes;
  };
  // The public stream only where someone reads it: a match of in-host bots with no spectator
  // signs no snapshot for nobody (kenka serve's matches; bench/RESULTS.md, "A match service").
  // A spectator's reader that matches later gets the next one.
  dds_publication_matched_status_t readers{};
  if (public_due && dds_get_publication_matched_status(snap_w_, &readers) == DDS_RETCODE_OK &&
      readers.current_count > 0)
    send(public_plan_, public_budget_bytes(), snap_w_, -1);
  if (!players_due) return;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].bot || !slots_[i].connected) continue;
    send(player_plan_[i], player_budget_bytes(), player_snap_w_[i], static_cast<int>(i));
  }
}

void Publisher::send_feeds() {
  const State& st = match_.state;
  if (st.tick % static_cast<std::uint64_t>(std::max(1, set_.tick_hz / set_.snapshot_hz)) != 0) return;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].bot || !slots_[i].connected) continue;
    kenka_net_HapticFeed h{};
    h.player = static_cast<std::int16_t>(i);
    h.tick = st.tick;
    const HandFeel feel = hand_feel(match_.model.fliers[i], st.fliers[i]);
    h.tension_n = static_cast<float>(feel.tension_n);
    h.stiffness_n_m = static_cast<float>(feel.stiffness_n_m);
    for (int a = 0; a < 3; ++a) {
      h.direction[a] = static_cast<float>(feel.direction[a]);
    }
    h.input_tick = slots_.gate().newest_tick(static_cast<int>(i));
    net::seal(h, set_.match_id, slots_[i].session.tx, scratch_);
    net::check(dds_write(haptic_w_[i], &h), "writing a haptic feed");
    bytes_to_player_[i] += net::haptic_feed_bytes();
  }
}

}  // namespace kenka::server
