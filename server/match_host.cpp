#include "server/match_host.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "kenka/bots.hpp"
#include "kenka/hand_feel.hpp"
#include "kenka/percentile.hpp"
#include "kenka/replay.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/snapshot_codec.hpp"
#include "protocol/snapshot_planner.hpp"
#include "protocol/topics.hpp"
#include "server/input_gate.hpp"
#include "server/send_pacer.hpp"

namespace kenka::server {

namespace {

using Clock = std::chrono::steady_clock;

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += c;
    }
  }
  return o;
}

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

struct Slot {
  std::string name;
  bool bot = false;
  BotKind kind = BotKind::Flier;
  bool joined = false, connected = false;
  std::uint64_t token = 0;
  std::string participant;
  double last_input_s = 0.0;
  bool heard = false;  // an input has come since it joined
};

}  // namespace

struct MatchHost::Impl {
  HostSettings set;
  HostLog log;
  Match match;
  std::vector<Slot> slots;
  InputGate gate;
  HostStats stats;
  Vec3 origin;
  std::uint64_t incarnation = 0;
  std::mt19937_64 token_rng;
  std::string config_text;  // as announced; the players' names go in at the start

  net::Owned participant;
  net::Topics topics;
  dds_entity_t ann_w = 0, reply_w = 0, snap_w = 0, event_w = 0, join_r = 0, input_r = 0;
  std::vector<dds_entity_t> haptic_w, player_snap_w;
  dds_listener_t* listener = nullptr;

  std::mutex lost_mutex;
  std::vector<dds_instance_handle_t> lost;  // input writers that died or left (DDS threads fill it)
  std::map<dds_instance_handle_t, std::string> writer_owner;
  std::set<std::string> logged_once;
  std::map<std::pair<std::string, std::uint64_t>, kenka_net_JoinReply> replies;  // by participant, nonce

  kenka_net_MatchPhase phase = kenka_net_LOBBY;
  std::uint32_t event_seq = 0;
  Clock::time_point t0;
  Clock::time_point tick_began;  // when this tick's work began: the snapshots say how long after it they left
  std::unique_ptr<ReplayWriter> writer;
  net::SnapshotBuffers snap;
  net::SnapshotPlanner public_plan{-1, 60};
  std::vector<net::SnapshotPlanner> player_plan;
  SendPacer pacer{1.0 / 120};
  std::vector<int> input_age;
  std::map<std::pair<int, int>, std::uint64_t> last_contact;

  Impl(HostSettings s, const AeroTable& aero, HostLog l)
      : set(std::move(s)),
        log(std::move(l)),
        gate(static_cast<int>(set.config.players.size()), set.tick_hz),
        token_rng(std::random_device{}()) {
    set.config.dt_s = 1.0 / set.tick_hz;
    check_budget();
    match = make_match(set.config, aero);
    match.model.wind.solver.threads = set.threads;
    match.model.wind.run_ahead = set.threads >= 2;  // the wind off the tick, on the other core
    origin = net::quantisation_origin(set.config.arena.size_m);
    for (const PlayerConfig& p : set.config.players) {
      Slot sl;
      sl.name = p.name;
      sl.bot = !p.bot.empty();
      if (sl.bot) {
        parse_bot_kind(p.bot, sl.kind);
        sl.joined = sl.connected = true;
      }
      slots.push_back(sl);
    }
    input_age.assign(slots.size(), -1);
    for (std::size_t i = 0; i < slots.size(); ++i) player_plan.emplace_back(static_cast<int>(i), set.snapshot_hz);
    pacer = SendPacer(1.0 / set.tick_hz);
    public_plan = net::SnapshotPlanner(-1, public_hz());
    incarnation = token_rng();
    config_text = config_to_text(set.config, set.arena_ref);
  }

  // Spectators and other tools read the public stream, every kite in every snapshot: at most
  // 60 Hz, enough to watch, and less where every kite would not fit the budget (set by
  // check_budget).
  int public_hz_ = 60;
  int public_hz() const { return public_hz_; }

  // Bytes a snapshot may take in a player's stream: the budget less the haptic feed beside it.
  std::size_t player_budget_bytes() const {
    const double b = set.budget_kbit_s * 1000.0 / 8.0 / set.snapshot_hz - net::haptic_feed_bytes(set.match_id.size());
    return static_cast<std::size_t>(std::max(0.0, b));
  }
  std::size_t public_budget_bytes() const {
    return static_cast<std::size_t>(set.budget_kbit_s * 1000.0 / 8.0 / public_hz());
  }

  void check_budget() {
    const auto need = [&](int viewer, int hz, std::size_t have, const char* what) {
      const std::size_t min = net::SnapshotPlanner::min_budget_bytes(static_cast<int>(set.config.players.size()),
                                                                     viewer, set.match_id.size());
      if (have >= min) return;
      throw std::invalid_argument("--budget " + std::to_string(static_cast<int>(set.budget_kbit_s)) +
                                  " kbit/s leaves " + std::to_string(have) + " bytes for each of " + what + " at " +
                                  std::to_string(hz) + " Hz; it needs " + std::to_string(min) +
                                  " (raise --budget or lower --snapshot)");
    };
    need(0, set.snapshot_hz, player_budget_bytes(), "a player's snapshots");
    const int players = static_cast<int>(set.config.players.size());
    const std::size_t public_min = net::SnapshotPlanner::min_budget_bytes(players, -1, set.match_id.size());
    public_hz_ = 0;
    for (int hz = std::min(set.snapshot_hz, 60); hz >= 1 && public_hz_ == 0; --hz) {
      if (set.tick_hz % hz == 0 && set.budget_kbit_s * 1000.0 / 8.0 / hz >= static_cast<double>(public_min))
        public_hz_ = hz;
    }
    if (public_hz_ == 0) {
      throw std::invalid_argument("--budget " + std::to_string(static_cast<int>(set.budget_kbit_s)) +
                                  " kbit/s cannot carry every kite of " + std::to_string(players) +
                                  " players even once a second (raise --budget)");
    }
  }

  double now_s() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  void note(const std::string& text, const std::string& json) { log(text, json); }

  void once(const std::string& key, const std::string& text) {
    if (logged_once.insert(key).second) {
      ++stats.malformed;
      note("ignored: " + text, "{\"event\":\"ignored\",\"why\":\"" + json_escape(text) + "\"}");
    }
  }

  static void on_liveliness(dds_entity_t, const dds_liveliness_changed_status_t st, void* arg) {
    if (st.not_alive_count_change > 0 || st.alive_count_change < 0) {
      auto* self = static_cast<Impl*>(arg);
      std::lock_guard<std::mutex> g(self->lost_mutex);
      self->lost.push_back(st.last_publication_handle);
    }
  }
  static void on_matched(dds_entity_t, const dds_subscription_matched_status_t st, void* arg) {
    if (st.current_count_change < 0) {
      auto* self = static_cast<Impl*>(arg);
      std::lock_guard<std::mutex> g(self->lost_mutex);
      self->lost.push_back(st.last_publication_handle);
    }
  }

  void open() {
    participant = net::Owned(net::make_participant(set.domain));
    topics = net::make_topics(participant.get());
    ann_w = net::make_writer(participant.get(), topics.announcement, net::QosKind::Announcement);
    reply_w = net::make_writer(participant.get(), topics.join_reply, net::QosKind::Join);
    snap_w = net::make_writer(participant.get(), topics.snapshot, net::QosKind::Snapshot);
    event_w = net::make_writer(participant.get(), topics.event, net::QosKind::Event);
    join_r = net::make_reader(participant.get(), topics.join_request, net::QosKind::Join);
    listener = dds_create_listener(this);
    dds_lset_liveliness_changed(listener, on_liveliness);
    dds_lset_subscription_matched(listener, on_matched);
    input_r = net::make_reader(participant.get(), topics.input, net::QosKind::InputReader, listener);
    for (std::size_t i = 0; i < slots.size(); ++i) {
      const std::string part = net::player_partition(set.match_id, static_cast<int>(i));
      dds_qos_t* q = dds_create_qos();
      dds_qset_partition1(q, part.c_str());
      const dds_entity_t pub = net::check(dds_create_publisher(participant.get(), q, nullptr), "creating a publisher");
      dds_delete_qos(q);
      haptic_w.push_back(net::make_writer(pub, topics.haptic, net::QosKind::Haptic));
      player_snap_w.push_back(net::make_writer(pub, topics.snapshot, net::QosKind::Snapshot));
    }
  }

  int free_slots() const {
    return static_cast<int>(std::count_if(slots.begin(), slots.end(), [](const Slot& s) { return !s.joined; }));
  }

  void announce() {
    kenka_net_Announcement a{};
    net::put(a.match_id, set.match_id);
    a.protocol = kenka_net_kProtocolVersion;
    a.incarnation = incarnation;
    net::put(a.arena, set.config.arena.name);
    a.phase = phase;
    a.slots = static_cast<std::uint16_t>(slots.size());
    a.free_slots = static_cast<std::uint16_t>(free_slots());
    a.tick_hz = static_cast<std::uint16_t>(set.tick_hz);
    a.snapshot_hz = static_cast<std::uint16_t>(set.snapshot_hz);
    a.tick = match.state.tick;
    a.match_s = set.config.rules.match_s;
    a.config = config_text.data();
    std::vector<kenka_net_SlotInfo> info(slots.size());
    for (std::size_t i = 0; i < slots.size(); ++i) {
      net::put(info[i].name, slots[i].joined ? slots[i].name : std::string());
      info[i].bot = slots[i].bot;
      info[i].connected = slots[i].connected;
      info[i].team = static_cast<std::int16_t>(set.config.players[i].team);
      net::put(info[i].kite, set.config.players[i].kite);
    }
    a.players._buffer = info.data();
    a.players._length = a.players._maximum = static_cast<std::uint32_t>(info.size());
    a.players._release = false;
    net::check(dds_write(ann_w, &a), "writing the announcement");
  }

  void publish_event(std::uint64_t tick, kenka_net_EventKind kind, int player, int other, double height_m,
                     const std::string& text) {
    kenka_net_MatchEvent e{};
    net::put(e.match_id, set.match_id);
    e.seq = event_seq++;
    e.tick = tick;
    e.kind = kind;
    e.player = static_cast<std::int16_t>(player);
    e.other = static_cast<std::int16_t>(other);
    e.height_m = static_cast<float>(height_m);
    net::put(e.text, text);
    net::check(dds_write(event_w, &e), "writing an event");
  }

  std::string owner_of(dds_instance_handle_t h, dds_entity_t reader) {
    auto it = writer_owner.find(h);
    if (it != writer_owner.end()) return it->second;
    dds_guid_t g;
    if (!net::writer_participant(reader, h, g)) return std::string();
    return writer_owner[h] = net::guid_text(g);
  }

  void handle_joins() {
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    for (;;) {
      const dds_return_t n = dds_take(join_r, samples, infos, 16, 16);
      if (n <= 0) break;
      for (int k = 0; k < n; ++k) {
        if (!infos[k].valid_data) continue;
        const auto* r = static_cast<const kenka_net_JoinRequest*>(samples[k]);
        if (std::strncmp(r->match_id, set.match_id.c_str(), sizeof r->match_id) != 0) continue;  // another match's
        dds_guid_t g;
        if (!net::writer_participant(join_r, infos[k].publication_handle, g)) continue;
        const std::string who = net::guid_text(g);
        const auto key = std::make_pair(who, r->nonce);
        if (auto it = replies.find(key); it != replies.end()) {  // a repeated request: the same answer
          net::check(dds_write(reply_w, &it->second), "writing a join reply");
          continue;
        }
        kenka_net_JoinReply reply{};
        net::put(reply.match_id, set.match_id);
        reply.nonce = r->nonce;
        reply.incarnation = incarnation;
        reply.player = -1;
        std::string name(r->name, strnlen(r->name, sizeof r->name));
        // A name goes into the replay's config text, a line with fields split at '|'.
        for (char& ch : name) {
          if (ch == '|' || static_cast<unsigned char>(ch) < 0x20) ch = '_';
        }
        const std::string kind(r->client_kind, strnlen(r->client_kind, sizeof r->client_kind));
        std::string why;
        int player = -1;
        if (r->protocol != kenka_net_kProtocolVersion) {
          why = "protocol " + std::to_string(r->protocol) + "; this host speaks " +
                std::to_string(kenka_net_kProtocolVersion);
        } else if (phase == kenka_net_OVER || phase == kenka_net_CLOSING) {
          why = "the match is over";
        } else if (kind == "spectator") {
          reply.accepted = true;
        } else if (r->rejoin_token != 0) {
          const int p = r->rejoin_player;
          if (p < 0 || p >= static_cast<int>(slots.size()) || slots[p].bot || !slots[p].joined ||
              slots[p].token != r->rejoin_token) {
            why = "no player " + std::to_string(p) + " with that token";
          } else {
            player = p;
          }
        } else if (kind != "player" && kind != "bot") {
          why = "unknown client kind '" + kind + "' (player, bot, spectator)";
        } else if (name.empty()) {
          why = "a player needs a name";
        } else {
          for (int i = 0; i < static_cast<int>(slots.size()); ++i) {
            if (!slots[i].joined) {
              player = i;
              break;
            }
          }
          if (player < 0) why = "the match is full (" + std::to_string(slots.size()) + " slots)";
        }
        if (player >= 0) {
          Slot& s = slots[player];
          const bool rejoin = s.joined;
          if (!rejoin) {
            s.token = token_rng() | 1u;  // never 0 (0 asks for a new slot)
            s.name = name;
          }
          s.joined = s.connected = true;
          s.heard = false;
          s.participant = who;
          s.last_input_s = now_s();
          gate.bind(player, who, s.token);
          reply.accepted = true;
          reply.player = static_cast<std::int16_t>(player);
          reply.token = s.token;
          note((rejoin ? "rejoined: " : "joined: ") + s.name + " as player " + std::to_string(player) +
                   (kind == "bot" ? " (bot)" : ""),
               "{\"event\":\"" + std::string(rejoin ? "rejoined" : "joined") +
                   "\",\"player\":" + std::to_string(player) + ",\"name\":\"" + json_escape(s.name) + "\",\"kind\":\"" +
                   json_escape(kind) + "\",\"tick\":" + std::to_string(match.state.tick) + "}");
          publish_event(match.state.tick, kenka_net_JOINED, player, -1, 0.0, s.name);
          announce();
        } else if (!reply.accepted) {
          net::put(reply.reason, why);
          note("refused: " + (name.empty() ? std::string("a client") : name) + ": " + why,
               "{\"event\":\"refused\",\"name\":\"" + json_escape(name) + "\",\"why\":\"" + json_escape(why) + "\"}");
        }
        replies[key] = reply;
        net::check(dds_write(reply_w, &reply), "writing a join reply");
      }
      dds_return_loan(join_r, samples, n);
    }
  }

  void disconnect(int i, const std::string& why) {
    Slot& s = slots[i];
    if (!s.connected) return;
    s.connected = false;
    note("left: " + s.name + " (" + why + ")", "{\"event\":\"left\",\"player\":" + std::to_string(i) + ",\"name\":\"" +
                                                   json_escape(s.name) + "\",\"why\":\"" + json_escape(why) +
                                                   "\",\"tick\":" + std::to_string(match.state.tick) + "}");
    publish_event(match.state.tick, kenka_net_LEFT, i, -1, 0.0, why);
    announce();
  }

  void take_inputs(double t) {
    void* samples[64] = {nullptr};
    dds_sample_info_t infos[64];
    int budget = 4096;  // samples a tick at most: a flood waits in DDS, the tick does not
    while (budget > 0) {
      const dds_return_t n = dds_take(input_r, samples, infos, 64, 64);
      if (n <= 0) break;
      budget -= n;
      for (int k = 0; k < n; ++k) {
        if (!infos[k].valid_data) continue;
        const auto* s = static_cast<const kenka_net_PlayerInput*>(samples[k]);
        if (std::strncmp(s->match_id, set.match_id.c_str(), sizeof s->match_id) != 0) continue;
        const std::string who = owner_of(infos[k].publication_handle, input_r);
        std::vector<GateFrame> frames(s->frames._length);
        for (std::uint32_t j = 0; j < s->frames._length; ++j) {
          const kenka_net_InputFrame& f = s->frames._buffer[j];
          GateFrame& g = frames[j];
          g.tick = f.tick;
          std::memcpy(g.workspace_m, f.workspace_m, sizeof g.workspace_m);
          g.reel_rate_m_s = f.reel_rate_m_s;
          std::memcpy(g.walk_m_s, f.walk_m_s, sizeof g.walk_m_s);
          g.buttons = f.buttons;
        }
        const Offer offer = gate.offer(s->player, who, s->token, frames, match.state.tick, t);
        if (offer.accepted) {
          const int p = s->player;
          slots[p].last_input_s = t;
          slots[p].heard = true;
          if (!slots[p].connected && slots[p].joined) {
            slots[p].connected = true;
            note("back: " + slots[p].name, "{\"event\":\"back\",\"player\":" + std::to_string(p) + "}");
            publish_event(match.state.tick, kenka_net_JOINED, p, -1, 0.0, slots[p].name);
            announce();
          }
        }
        const char* why = offer.refused;
        if (why) {
          once(who + why, std::string(why) + " (player " + std::to_string(s->player) + ", from participant " +
                              who.substr(0, 12) + "; counted, not applied; said once)");
        }
      }
      dds_return_loan(input_r, samples, n);
    }
  }

  void handle_lost(double t) {
    std::vector<dds_instance_handle_t> gone;
    {
      std::lock_guard<std::mutex> g(lost_mutex);
      gone.swap(lost);
    }
    for (dds_instance_handle_t h : gone) {
      auto it = writer_owner.find(h);
      if (it == writer_owner.end()) continue;
      for (int i = 0; i < static_cast<int>(slots.size()); ++i) {
        if (!slots[i].bot && slots[i].participant == it->second) disconnect(i, "its client is gone");
      }
    }
    // A client that stops sending without going away (stalled, or its lease not yet out); one
    // that has not sent yet gets longer (it may still be building its copy of the world).
    for (int i = 0; i < static_cast<int>(slots.size()); ++i) {
      const double quiet_s = slots[i].heard ? 2.0 : 10.0;
      if (!slots[i].bot && slots[i].connected && phase == kenka_net_RUNNING && t - slots[i].last_input_s > quiet_s) {
        disconnect(i, slots[i].heard ? "no input for 2 s" : "no input in the 10 s after joining");
      }
    }
  }

  bool ready_to_start(double t) const {
    if (set.start_when_full) return free_slots() == 0;
    return t >= set.start_after_s;
  }

  void start() {
    phase = kenka_net_RUNNING;
    for (Slot& sl : slots) sl.last_input_s = now_s();  // the quiet clock starts with the match
    for (std::size_t i = 0; i < slots.size(); ++i) {
      set.config.players[i].name = slots[i].joined ? slots[i].name : "empty slot " + std::to_string(i + 1);
      match.model.ground_players.players[i].name = set.config.players[i].name;
    }
    config_text = config_to_text(set.config, set.arena_ref);
    if (!set.record.empty())
      writer = std::make_unique<ReplayWriter>(set.record, set.config, set.arena_ref, match.state);
    note("started: " + std::to_string(slots.size()) + " players, " + std::to_string(set.tick_hz) + " Hz ticks, " +
             std::to_string(set.snapshot_hz) + " Hz snapshots to players, " + std::to_string(public_hz()) +
             " Hz to spectators, within " + std::to_string(static_cast<int>(set.budget_kbit_s)) + " kbit/s a client",
         "{\"event\":\"started\",\"players\":" + std::to_string(slots.size()) +
             ",\"snapshot_hz\":" + std::to_string(set.snapshot_hz) + ",\"public_hz\":" + std::to_string(public_hz()) +
             ",\"budget_kbit_s\":" + std::to_string(static_cast<int>(set.budget_kbit_s)) + "}");
    announce();
  }

  Inputs gather_inputs() {
    Inputs in;
    BotSettings bs;
    bs.seed = set.config.seed;
    for (int i = 0; i < static_cast<int>(slots.size()); ++i) {
      const Slot& s = slots[i];
      if (s.bot) {
        in.players.push_back(bot_input(s.kind, match.model, match.state, i, bs));
        input_age[i] = 0;
      } else if (s.connected) {
        in.players.push_back(gate.input_for(i, match.state.tick, input_age[i]));
      } else {
        // Nobody at the device: the hand stays where it was, nobody walks or reels.
        PlayerInput hold;
        hold.workspace_m = match.state.players[i].workspace_m;
        in.players.push_back(hold);
      }
    }
    gate.forget_before(match.state.tick);
    return in;
  }

  void send_snapshots() {
    const State& st = match.state;
    const bool players_due = st.tick % static_cast<std::uint64_t>(std::max(1, set.tick_hz / set.snapshot_hz)) == 0;
    const bool public_due = st.tick % static_cast<std::uint64_t>(std::max(1, set.tick_hz / public_hz())) == 0;
    if (!players_due && !public_due) return;
    std::vector<bool> connected(slots.size());
    for (std::size_t i = 0; i < slots.size(); ++i) connected[i] = slots[i].connected;
    const Vec3 centre(0.5 * set.config.arena.size_m.x(), 0.5 * set.config.arena.size_m.y(), 10.0);
    const Vec3 wind =
        match.model.wind.has_grid ? sample_wind(match.model.wind.grid, st.wind, centre) : match.model.wind.velocity_m_s;
    const double left_s = std::max(0.0, set.config.rules.match_s - st.tick * match.model.dt_s);
    const auto send = [&](net::SnapshotPlanner& planner, std::size_t budget, dds_entity_t w) {
      const net::SnapshotPlan plan = planner.next(st, set.match_id.size(), budget);
      net::encode_snapshot(set.match_id, origin, st, input_age, connected, wind, left_s, plan, snap);
      const double since_us = std::chrono::duration<double, std::micro>(Clock::now() - tick_began).count();
      snap.sample.sent_us = static_cast<std::uint16_t>(std::clamp(since_us, 0.0, 65535.0));
      net::check(dds_write(w, &snap.sample), "writing a snapshot");
      ++stats.snapshots;
      stats.snapshot_payload_bytes += net::snapshot_payload_bytes(snap.sample);
    };
    if (public_due) send(public_plan, public_budget_bytes(), snap_w);
    if (!players_due) return;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      if (slots[i].bot || !slots[i].connected) continue;
      send(player_plan[i], player_budget_bytes(), player_snap_w[i]);
    }
  }

  // Each player's haptic feed goes with its snapshots, but at once, not at their steady phase:
  // the client's force loop runs its own model of the line's end between feeds (issue #6).
  void send_feeds() {
    const State& st = match.state;
    if (st.tick % static_cast<std::uint64_t>(std::max(1, set.tick_hz / set.snapshot_hz)) != 0) return;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      if (slots[i].bot || !slots[i].connected) continue;
      kenka_net_HapticFeed h{};
      net::put(h.match_id, set.match_id);
      h.player = static_cast<std::int16_t>(i);
      h.tick = st.tick;
      const HandFeel feel = hand_feel(match.model.fliers[i], st.fliers[i]);
      h.tension_n = static_cast<float>(feel.tension_n);
      h.stiffness_n_m = static_cast<float>(feel.stiffness_n_m);
      for (int a = 0; a < 3; ++a) {
        h.direction[a] = static_cast<float>(feel.direction[a]);
      }
      h.input_tick = gate.newest_tick(static_cast<int>(i));
      net::check(dds_write(haptic_w[i], &h), "writing a haptic feed");
    }
  }

  void report_events(const StepReport& r) {
    for (const MatchEvent& e : r.events) {
      if (e.kind == EventKind::Contact) {  // lines that part and touch again within a second: one contact
        const auto key = std::make_pair(std::min(e.player, e.other), std::max(e.player, e.other));
        const auto it = last_contact.find(key);
        const bool again = it != last_contact.end() && e.tick - it->second < static_cast<std::uint64_t>(set.tick_hz);
        last_contact[key] = e.tick;
        if (again) continue;
      }
      const auto name = [&](int i) { return i < 0 ? std::string("-") : slots[i].name; };
      std::string text = event_name(e.kind);
      if (e.kind == EventKind::Contact) text = "contact " + name(e.player) + " and " + name(e.other);
      if (e.kind == EventKind::Cut)
        text = "cut " + name(e.player) + "'s line" + (e.other >= 0 ? " by " + name(e.other) : "");
      if (e.kind == EventKind::KiteDown) text = "down " + name(e.player) + "'s kite";
      if (e.kind == EventKind::End) text = result_text();
      char head[32];
      std::snprintf(head, sizeof head, "%7.2f s  ", e.tick * match.model.dt_s);
      note(head + text, "{\"event\":\"" + std::string(event_name(e.kind)) + "\",\"tick\":" + std::to_string(e.tick) +
                            ",\"player\":" + std::to_string(e.player) + ",\"other\":" + std::to_string(e.other) +
                            ",\"height_m\":" + std::to_string(e.height_m) + "}");
      publish_event(e.tick, wire_kind(e.kind), e.player, e.other, e.height_m, text);
    }
  }

  std::string result_text() const {
    std::ostringstream o;
    o.precision(3);
    for (std::size_t i = 0; i < slots.size(); ++i) {
      o << (i ? ", " : "") << slots[i].name << " "
        << (i < match.state.progress.score.size() ? match.state.progress.score[i] : 0.0);
    }
    return o.str().substr(0, 63);
  }

  void finish_replay() {
    if (!writer) return;
    writer->finish();
    note("replay: " + writer->path(), "{\"event\":\"replay\",\"path\":\"" + json_escape(writer->path()) + "\"}");
    writer.reset();
  }

  int run(const std::atomic<bool>& stop) {
    t0 = Clock::now();
    open();
    for (int i = 0; i < static_cast<int>(slots.size()); ++i) {
      if (slots[i].bot) publish_event(0, kenka_net_JOINED, i, -1, 0.0, slots[i].name);
    }
    announce();
    note("announced: match " + set.match_id + " on " + set.config.arena.name + ", " + std::to_string(slots.size()) +
             " slots, domain " + std::to_string(set.domain),
         "{\"event\":\"announced\",\"match\":\"" + json_escape(set.match_id) + "\",\"arena\":\"" +
             json_escape(set.config.arena.name) + "\",\"slots\":" + std::to_string(slots.size()) +
             ",\"domain\":" + std::to_string(set.domain) + "}");
    const auto dt = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / set.tick_hz));
    auto next = Clock::now();
    auto last_tick = next;
    double last_announce = 0.0;
    std::vector<double> periods, steps;
    bool stopped = false;
    while (!match.state.progress.over) {
      if (stop.load()) {
        stopped = true;
        break;
      }
      const double t = now_s();
      handle_joins();
      take_inputs(t);
      handle_lost(t);
      if (phase == kenka_net_LOBBY) {
        if (ready_to_start(t)) {
          start();
          next = Clock::now();
          last_tick = next;
        } else {
          if (t - last_announce > 1.0) announce(), last_announce = t;
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          continue;
        }
      }
      const auto s0 = Clock::now();
      tick_began = s0;
      Inputs in = gather_inputs();
      const StepReport r = step(match.model, match.state, in, match.workspace);
      const auto s1 = Clock::now();
      stats.refined_ticks += r.refined_ticks > 0 ? 1 : 0;
      // The world goes out first: the replay's chunk (an fsync now and then) and the log can
      // wait, a player's input-to-snapshot latency cannot. The snapshots leave at a steady
      // point of the tick (send_pacer.hpp), so that a slow step does not make one input's
      // answer later than the one before.
      send_feeds();
      const auto ready = Clock::now();
      pacer.add(std::chrono::duration<double>(ready - s0).count());
      if (set.pace_snapshots)
        std::this_thread::sleep_until(
            s0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(pacer.phase_s())));
      send_snapshots();
      if (writer) writer->record(in, match.state);
      if (!r.ok())
        note("engine: " + r.errors.front(),
             "{\"event\":\"engine_error\",\"what\":\"" + json_escape(r.errors.front()) + "\"}");
      report_events(r);
      steps.push_back(std::chrono::duration<double, std::milli>(s1 - s0).count());
      periods.push_back(std::chrono::duration<double, std::milli>(s0 - last_tick).count());
      last_tick = s0;
      if (t - last_announce > 1.0) announce(), last_announce = t;
      next += dt;
      const auto now = Clock::now();
      if (now > next + dt) ++stats.late_ticks;
      if (now > next + std::chrono::milliseconds(250)) next = now;  // far behind: do not race to catch up
      std::this_thread::sleep_until(next);
    }
    periods.erase(periods.begin(), periods.begin() + std::min<std::size_t>(1, periods.size()));
    stats.ticks = match.state.tick;
    if (!periods.empty()) {
      double sum = 0;
      for (double p : periods) sum += p;
      stats.tick_period_mean_ms = sum / periods.size();
      stats.tick_period_p99_ms = percentile(periods, 0.99);
    }
    if (!steps.empty()) {
      double sum = 0;
      for (double p : steps) sum += p;
      stats.step_mean_ms = sum / steps.size();
      stats.step_p99_ms = percentile(steps, 0.99);
      stats.step_max_ms = *std::max_element(steps.begin(), steps.end());
    }
    stats.inputs_accepted = gate.counters().accepted_samples;
    stats.inputs_rejected = gate.counters().rejected();
    phase = stopped ? kenka_net_CLOSING : kenka_net_OVER;
    // The rules' own end went out with the last step's events; a stop is said here.
    if (stopped) publish_event(match.state.tick, kenka_net_RESTART, -1, -1, 0.0, "the host is closing");
    announce();
    finish_replay();
    const GateCounters& c = gate.counters();
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s after %.1f s: tick period %.2f ms mean, %.2f ms p99 (%llu late); step %.2f ms mean, %.2f p99; "
                  "inputs %llu accepted, %llu rejected",
                  stopped ? "closed" : "ended", match.state.tick * match.model.dt_s, stats.tick_period_mean_ms,
                  stats.tick_period_p99_ms, static_cast<unsigned long long>(stats.late_ticks), stats.step_mean_ms,
                  stats.step_p99_ms, static_cast<unsigned long long>(stats.inputs_accepted),
                  static_cast<unsigned long long>(stats.inputs_rejected));
    std::ostringstream js;
    js << "{\"event\":\"" << (stopped ? "closed" : "result") << "\",\"ticks\":" << stats.ticks
       << ",\"seconds\":" << match.state.tick * match.model.dt_s << ",\"state_hash\":\"" << std::hex
       << state_hash(match.state) << std::dec << "\",\"tick_period_mean_ms\":" << stats.tick_period_mean_ms
       << ",\"tick_period_p99_ms\":" << stats.tick_period_p99_ms << ",\"late_ticks\":" << stats.late_ticks
       << ",\"refined_ticks\":" << stats.refined_ticks << ",\"step_mean_ms\":" << stats.step_mean_ms
       << ",\"step_p99_ms\":" << stats.step_p99_ms << ",\"snapshot_phase_ms\":" << 1e3 * pacer.phase_s()
       << ",\"snapshots\":" << stats.snapshots << ",\"snapshot_payload_bytes\":" << stats.snapshot_payload_bytes
       << ",\"inputs\":{\"accepted\":" << c.accepted_samples << ",\"unknown_player\":" << c.unknown_player
       << ",\"wrong_participant\":" << c.wrong_participant << ",\"bad_token\":" << c.bad_token
       << ",\"not_finite\":" << c.not_finite << ",\"out_of_range\":" << c.out_of_range << ",\"stale\":" << c.stale
       << ",\"future\":" << c.future << ",\"flood\":" << c.flood << "},\"malformed\":" << stats.malformed
       << ",\"players\":[";
    for (std::size_t i = 0; i < slots.size(); ++i) {
      js << (i ? "," : "") << "{\"name\":\"" << json_escape(slots[i].name)
         << "\",\"bot\":" << (slots[i].bot ? "true" : "false") << ",\"joined\":" << (slots[i].joined ? "true" : "false")
         << ",\"connected\":" << (slots[i].connected ? "true" : "false")
         << ",\"score\":" << (i < match.state.progress.score.size() ? match.state.progress.score[i] : 0.0) << "}";
    }
    js << "]}";
    note(buf, js.str());
    for (std::size_t i = 0; i < slots.size(); ++i) {
      char line[160];
      std::snprintf(line, sizeof line, "  %-16s %6.1f points%s", slots[i].name.c_str(),
                    i < match.state.progress.score.size() ? match.state.progress.score[i] : 0.0,
                    !slots[i].joined      ? "  (empty)"
                    : !slots[i].connected ? "  (disconnected)"
                                          : "");
      note(line, "");
    }
    // Give the last reliable samples (the end, the final announcement) time to reach everyone.
    std::this_thread::sleep_for(std::chrono::duration<double>(set.linger_s));
    return 0;
  }

  ~Impl() {
    participant.reset();
    if (listener) dds_delete_listener(listener);
  }
};

MatchHost::MatchHost(HostSettings settings, const AeroTable& aero, HostLog log)
    : impl_(new Impl(std::move(settings), aero, std::move(log))) {}
MatchHost::~MatchHost() {
  delete impl_;
}
int MatchHost::run(const std::atomic<bool>& stop) {
  return impl_->run(stop);
}
const HostStats& MatchHost::stats() const {
  return impl_->stats;
}

}  // namespace kenka::server
