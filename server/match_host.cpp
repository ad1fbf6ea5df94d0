#include "server/match_host.hpp"

#include <sys/prctl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "kenka/replay.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/topics.hpp"
#include "server/host_report.hpp"
#include "server/publisher.hpp"
#include "server/send_pacer.hpp"
#include "server/slot_table.hpp"

namespace kenka::server {

namespace {

using Clock = std::chrono::steady_clock;

HostSettings ticking(HostSettings s) {
  s.config.dt_s = 1.0 / s.tick_hz;
  return s;
}

}  // namespace

// The host's parts: who holds the slots (slot_table), what goes out (publisher), what it
// says at the end (host_report); here, the match, its tick and its replay.
struct MatchHost::Impl {
  HostSettings set;
  HostLog log;
  Match match;
  SlotTable slots;
  Publisher pub;  // checks the budget, before the match is made
  HostReport report;
  SendPacer pacer;
  kenka_net_MatchPhase phase = kenka_net_LOBBY;
  int last_free = -1;  // the free slots last said in the lobby
  Clock::time_point t0;
  net::Owned participant;                   // its own, where it shares none
  std::unique_ptr<net::EntityScope> scope;  // what the match made on the participant
  std::unique_ptr<ReplayWriter> writer;
  const AeroTable& aero;
  std::vector<bool> own_applied;  // the slot's own kite is in the config
  bool rebuild = false;           // the config's kites changed since the match was made
  std::vector<results::CutResult> cuts;
  std::int64_t started_unix_s = 0;
  std::optional<results::MatchResult> result;
  bool finished = false;
  bool bots_filled = false;
  mutable std::mutex live_mutex;
  LiveStats live;
  double live_at_s = -1.0;

  Impl(HostSettings s, const AeroTable& aero, HostLog l)
      : set(ticking(std::move(s))),
        log(std::move(l)),
        slots(set, log),
        pub(set, match, slots, log),
        pacer(1.0 / set.tick_hz),
        aero(aero),
        own_applied(set.config.players.size(), false) {
    make();
    set.config = match.config;  // with each design's text and picture, as announced
  }

  void make() {
    match = make_match(set.config, aero);
    match.model.wind.solver.threads = set.threads;
    match.model.wind.run_ahead = set.threads >= 2;  // the wind off the tick, on the other core
    match.model.wind.ahead_in_idle_time = set.wind_in_idle_time;
  }

  // Players who joined with a kite of their own (kenka join --kite; checked by the slot table):
  // theirs go into the config, which is announced again with its pictures; the world is made
  // again at the start.
  void apply_own_kites() {
    for (std::size_t i = 0; i < slots.size(); ++i) {
      const Slot& sl = slots[i];
      if (!sl.own_kite || own_applied[i]) continue;
      own_applied[i] = true;
      PlayerConfig& p = set.config.players[i];
      // Its name, unless another kite of the match has it already (then suffixed).
      std::string name = sl.kite.name;
      for (std::size_t j = 0; j < set.config.players.size(); ++j) {
        const PlayerConfig& o = set.config.players[j];
        if (j != i && o.kite == name && (o.kite_text != sl.kite.design || o.texture_png != sl.kite.picture))
          name = sl.kite.name.substr(0, 56) + "-p" + std::to_string(i);
      }
      p.kite = name;
      p.kite_text = sl.kite.design;
      set_texture(p, sl.kite.picture);
      rebuild = true;
      pub.restate_config();
      const std::size_t bytes = pub.publish_textures();
      log("kite: " + sl.name + " (player " + std::to_string(i) + ") flies their own kite '" + name + "' (" +
              std::to_string(p.kite_text.size()) + " bytes of design" +
              (p.texture_png.empty() ? std::string()
                                     : ", a picture of " + std::to_string(p.texture_png.size()) + " bytes") +
              ")",
          Json{{"event", "own_kite"},
               {"player", i},
               {"kite", name},
               {"design_bytes", p.kite_text.size()},
               {"picture_bytes", p.texture_png.size()},
               {"sent_bytes", bytes}});
      pub.announce(phase);
    }
  }

  ~Impl() {
    // Before the slot table's listeners go: the readers that call them.
    scope.reset();
    participant.reset();
  }

  double now_s() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  void open() {
    if (set.participant == 0) participant = net::Owned(net::make_participant(set.domain, set.secure_dir));
    scope = std::make_unique<net::EntityScope>(set.participant != 0 ? set.participant : participant.get());
    // The match's own topic entities, so that its topic filters (slot_table.cpp) are its own.
    net::Topics topics = net::make_topics(scope->participant());
    for (dds_entity_t* t : {&topics.announcement, &topics.join_request, &topics.join_reply, &topics.input,
                            &topics.snapshot, &topics.event, &topics.haptic, &topics.kite_offer, &topics.kite_texture})
      scope->adopt(*t);
    slots.open(*scope, topics);
    pub.open(*scope, topics);
    pub.publish_textures();
  }

  // The host's own bots are there from the start; then the match is announced.
  void announce_match() {
    for (int i = 0; i < static_cast<int>(slots.size()); ++i) {
      if (slots[i].bot) pub.event(0, kenka_net_JOINED, i, -1, 0.0, slots[i].name);
    }
    pub.announce(phase);
    const std::string key = net::fingerprint(slots.host_key().public_key);
    log("announced: match " + set.match_id + " on " + set.config.arena.name + ", " + std::to_string(slots.size()) +
            " slots, domain " + std::to_string(set.domain) + "; host key " + key +
            (set.secure_dir.empty() ? std::string() : "; secure mode (DDS Security, " + set.secure_dir + ")"),
        Json{{"event", "announced"},
             {"match", set.match_id},
             {"arena", set.config.arena.name},
             {"slots", slots.size()},
             {"domain", set.domain},
             {"host_key", key},
             {"secure", !set.secure_dir.empty()}});
  }

  // Join requests, inputs and lost or quiet clients, before each tick and in the lobby.
  void listen(double t) {
    slots.handle_joins(pub, phase, match.state.tick, [this] { return now_s(); });
    if (phase == kenka_net_LOBBY) apply_own_kites();
    slots.take_inputs(pub, phase, match.state.tick, t);
    slots.handle_lost(pub, phase, match.state.tick, t);
    pub.watch_rivals();
  }

  // In the lobby, each time the free slots change: how many more the match waits for, and who
  // is in.
  void say_waiting(double t) {
    const int free = slots.free_slots();
    if (free == last_free) return;
    last_free = free;
    std::string in;
    for (std::size_t i = 0; i < slots.size(); ++i)
      if (slots[i].joined) in += (in.empty() ? "" : ", ") + slots[i].name;
    std::string text =
        set.start_when_full
            ? "waiting for " + std::to_string(free) + " more player" + (free == 1 ? "" : "s")
            : "waiting: " + std::to_string(free) + " of " + std::to_string(slots.size()) + " slots free, starting in " +
                  std::to_string(static_cast<int>(std::ceil(std::max(0.0, set.start_after_s - t)))) + " s";
    if (!in.empty()) text += " (in: " + in + ")";
    log(text, Json{{"event", "waiting"}, {"free", free}, {"slots", slots.size()}});
  }

  // The rotation's bots take the free slots once the wait is over (kenka serve).
  void fill_bots(double t) {
    if (bots_filled || set.fill_bots.empty() || t < set.fill_after_s || slots.free_slots() == 0) return;
    bots_filled = true;
    for (int i : slots.fill_with_bots(set.fill_bots, pub, match.state.tick)) {
      set.config.players[i].bot = bot_name(slots[i].kind);
      set.config.players[i].name = slots[i].name;
    }
    pub.announce(phase);
  }

  // What the lobby announces of its start: the most seconds until it.
  double start_in(double t) const {
    if (!set.start_when_full) return std::max(0.0, set.start_after_s - t);
    if (!set.fill_bots.empty() && !bots_filled) return std::max(0.0, set.fill_after_s - t);
    return -1.0;
  }

  bool ready_to_start(double t) const {
    if (set.start_when_full) return slots.free_slots() == 0;
    return t >= set.start_after_s;
  }

  void start() {
    if (rebuild) {
      // The players' own kites: the world made again with them (the wind spins up again, as it
      // did for the first: 0.3 s on the meadow, once, before the first tick; bench/RESULTS.md).
      make();
      rebuild = false;
    }
    phase = kenka_net_RUNNING;
    started_unix_s = static_cast<std::int64_t>(std::time(nullptr));
    slots.start_quiet_clock([this] { return now_s(); });
    for (std::size_t i = 0; i < slots.size(); ++i) {
      set.config.players[i].name = slots[i].joined ? slots[i].name : "empty slot " + std::to_string(i + 1);
      match.model.ground_players.players[i].name = set.config.players[i].name;
    }
    pub.restate_config();
    if (!set.record.empty())
      writer = std::make_unique<ReplayWriter>(set.record, set.config, set.arena_ref, match.state);
    log("started: " + std::to_string(slots.size()) + " players, " + std::to_string(set.tick_hz) + " Hz ticks, " +
            std::to_string(set.snapshot_hz) + " Hz snapshots to players, " + std::to_string(pub.public_hz()) +
            " Hz to spectators, within " + std::to_string(static_cast<int>(set.budget_kbit_s)) + " kbit/s a client",
        Json{{"event", "started"},
             {"players", slots.size()},
             {"snapshot_hz", set.snapshot_hz},
             {"public_hz", pub.public_hz()},
             {"budget_kbit_s", static_cast<int>(set.budget_kbit_s)}});
    pub.announce(phase);
  }

  // One tick, begun at `s0`: the inputs, the step, the world out (the feeds at once, the
  // snapshots at the pacer's steady point), then the replay's chunk and the log.
  void tick(Clock::time_point last_tick, Clock::time_point s0) {
    Inputs in = slots.inputs(match);
    const StepReport r = step(match.model, match.state, in, match.workspace);
    const auto s1 = Clock::now();
    // The world goes out first: the replay's chunk (an fsync now and then) and the log can
    // wait, a player's input-to-snapshot latency cannot. The snapshots leave at a steady
    // point of the tick (send_pacer.hpp), so that a slow step does not make one input's
    // answer later than the one before.
    pub.send_feeds();
    const auto ready = Clock::now();
    pacer.add(std::chrono::duration<double>(ready - s0).count());
    if (set.pace_snapshots)
      std::this_thread::sleep_until(
          s0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(pacer.phase_s())));
    pub.send_snapshots(s0);
    if (writer) writer->record(in, match.state);
    for (const MatchEvent& e : r.events)
      if (e.kind == EventKind::Cut) cuts.push_back({e.other, e.player, e.tick * match.model.dt_s, e.height_m});
    if (!r.ok()) log("engine: " + r.errors.front(), Json{{"event", "engine_error"}, {"what", r.errors.front()}});
    pub.report_events(r);
    report.tick(last_tick, s0, s1, r.refined_ticks > 0);
  }

  void finish_replay() {
    if (!writer) return;
    writer->finish();
    log("replay: " + writer->path(), Json{{"event", "replay"}, {"path", writer->path()}});
    writer.reset();
  }

  // The end (the rules' or a stop): the last announcement, the replay closed, the summary.
  void end(bool stopped) {
    phase = stopped ? kenka_net_CLOSING : kenka_net_OVER;
    // The rules' own end went out with the last step's events; a stop is said here.
    if (stopped) pub.event(match.state.tick, kenka_net_RESTART, -1, -1, 0.0, "the host is closing");
    pub.announce(phase);
    const std::string replay_path = writer ? writer->path() : std::string();
    finish_replay();
    if (!stopped) keep_result(replay_path);
    report.finish(stopped, match, slots, pub, pacer.phase_s(), log);
    // Give the last reliable samples (the end, the final announcement) time to reach everyone.
    std::this_thread::sleep_for(std::chrono::duration<double>(set.linger_s));
  }

  // The match as the results store keeps it: its places from the points, the players by their
  // keys (a bot by its kind), its cuts.
  void keep_result(const std::string& replay_path) {
    results::MatchResult res;
    char run[20];
    std::snprintf(run, sizeof run, "%016llx", static_cast<unsigned long long>(slots.incarnation()));
    res.match_id = set.match_id + "/" + run;
    res.arena = set.arena_ref;
    res.label = set.label;
    res.started_unix_s = started_unix_s;
    res.ended_unix_s = static_cast<std::int64_t>(std::time(nullptr));
    res.seconds = match.state.tick * match.model.dt_s;
    std::vector<double> points(slots.size(), 0.0);
    for (std::size_t i = 0; i < slots.size() && i < match.state.progress.score.size(); ++i)
      points[i] = match.state.progress.score[i];
    const std::vector<int> places = results::places_of(points);
    for (std::size_t i = 0; i < slots.size(); ++i) {
      results::PlayerResult p;
      p.name = set.config.players[i].name;
      p.bot = slots[i].bot ? set.config.players[i].bot : std::string();
      if (!slots[i].bot && slots[i].joined) p.key = net::fingerprint(slots[i].identity);
      p.place = places[i];
      p.points = points[i];
      res.players.push_back(p);
    }
    res.cuts = cuts;
    res.replay = replay_path.empty() ? std::string() : std::filesystem::absolute(replay_path).string();
    std::ostringstream hash;
    hash << std::hex << state_hash(match.state);
    res.state_hash = hash.str();
    res.host_version = build_id();
    result = res;
  }

  // Once a second, from the match's thread.
  void refresh_live(double t, bool now = false) {
    if (!now && t - live_at_s < 1.0) return;
    live_at_s = t;
    LiveStats l;
    l.match_id = set.match_id;
    l.label = set.label;
    l.phase = net::phase_name(phase);
    l.slots = static_cast<int>(slots.size());
    for (std::size_t i = 0; i < slots.size(); ++i) {
      l.players += slots[i].joined ? 1 : 0;
      l.connected += !slots[i].bot && slots[i].connected ? 1 : 0;
    }
    l.ticks = match.state.tick;
    l.late_ticks = report.stats().late_ticks;
    report.recent(static_cast<std::size_t>(10 * set.tick_hz), l.tick_period_p50_ms, l.tick_period_p99_ms, l.step_p50_ms,
                  l.step_p99_ms);
    const GateCounters& g = slots.gate().counters();
    l.inputs_accepted = g.accepted_samples;
    for (const auto& [reason, n] : g.by_reason()) l.inputs_refused.emplace_back(reason, n);
    l.bytes_to_player = pub.bytes_to_player();
    l.public_bytes = pub.public_bytes();
    l.refreshed_ms = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now().time_since_epoch()).count();
    std::lock_guard<std::mutex> lock(live_mutex);
    live = std::move(l);
  }

  // The first tick's time: now, or where the match's phase falls in the tick (kenka serve
  // spreads its matches' ticks over the period, so that they do not all wake at once and wait
  // for each other's steps on the cores).
  Clock::time_point phased(Clock::time_point now) const {
    if (set.tick_phase < 0.0) return now;
    const auto dt = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / set.tick_hz));
    const auto offset = std::chrono::duration_cast<Clock::duration>(dt * set.tick_phase);
    const auto into = (now.time_since_epoch() - offset) % dt;
    return now + (dt - into) % dt;
  }

  int run(const std::atomic<bool>& stop, const std::atomic<bool>* drain) {
    // The tick wakes from a sleep: Linux's default timer slack (50 us) would show in every
    // period; 1 ns asks for the timer itself (this thread's alone).
    prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
    t0 = Clock::now();
    open();
    announce_match();
    const auto dt = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / set.tick_hz));
    auto next = Clock::now();
    auto last_tick = next;
    double last_announce = 0.0;
    bool stopped = false, draining = false;
    while (!match.state.progress.over) {
      if (stop.load()) {
        stopped = true;
        break;
      }
      if (drain && drain->load() && !draining) {
        draining = true;
        slots.set_draining();
        log("draining: no new players" +
                std::string(phase == kenka_net_LOBBY ? "; the lobby closes" : "; the match plays on to its end"),
            Json{{"event", "draining"}, {"lobby", phase == kenka_net_LOBBY}});
        if (phase == kenka_net_LOBBY) {
          stopped = true;
          break;
        }
      }
      const double t = now_s();
      listen(t);
      refresh_live(t);
      if (phase == kenka_net_LOBBY) {
        fill_bots(t);
        pub.set_start_in(start_in(t));
        if (!ready_to_start(t)) {
          say_waiting(t);
          if (t - last_announce > 1.0) pub.announce(phase), last_announce = t;
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          continue;
        }
        start();
        next = phased(Clock::now());
        std::this_thread::sleep_until(next);
        last_tick = next;
      }
      const auto s0 = Clock::now();
      tick(last_tick, s0);
      last_tick = s0;
      if (t - last_announce > 1.0) pub.announce(phase), last_announce = t;
      next += dt;
      const auto now = Clock::now();
      if (now > next + dt) report.late_tick();
      if (now > next + std::chrono::milliseconds(250)) next = now;  // far behind: do not race to catch up
      std::this_thread::sleep_until(next);
    }
    finished = !stopped;
    end(stopped);
    refresh_live(now_s(), true);
    return 0;
  }
};

MatchHost::MatchHost(HostSettings settings, const AeroTable& aero, HostLog log)
    : impl_(new Impl(std::move(settings), aero, std::move(log))) {}
MatchHost::~MatchHost() {
  delete impl_;
}
int MatchHost::run(const std::atomic<bool>& stop, const std::atomic<bool>* drain) {
  return impl_->run(stop, drain);
}
bool MatchHost::finished() const {
  return impl_->finished;
}
LiveStats MatchHost::live() const {
  std::lock_guard<std::mutex> lock(impl_->live_mutex);
  return impl_->live;
}
const HostStats& MatchHost::stats() const {
  return impl_->report.stats();
}
std::optional<results::MatchResult> MatchHost::result() const {
  return impl_->result;
}

}  // namespace kenka::server
