#include "server/match_host.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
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
  net::Owned participant;
  std::unique_ptr<ReplayWriter> writer;

  Impl(HostSettings s, const AeroTable& aero, HostLog l)
      : set(ticking(std::move(s))),
        log(std::move(l)),
        slots(set, log),
        pub(set, match, slots, log),
        pacer(1.0 / set.tick_hz) {
    match = make_match(set.config, aero);
    match.model.wind.solver.threads = set.threads;
    match.model.wind.run_ahead = set.threads >= 2;  // the wind off the tick, on the other core
  }

  ~Impl() { participant.reset(); }  // before the slot table's listener goes

  double now_s() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  void open() {
    participant = net::Owned(net::make_participant(set.domain, set.secure_dir));
    const net::Topics topics = net::make_topics(participant.get());
    slots.open(participant.get(), topics);
    pub.open(participant.get(), topics);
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

  bool ready_to_start(double t) const {
    if (set.start_when_full) return slots.free_slots() == 0;
    return t >= set.start_after_s;
  }

  void start() {
    phase = kenka_net_RUNNING;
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
    finish_replay();
    report.finish(stopped, match, slots, pub, pacer.phase_s(), log);
    // Give the last reliable samples (the end, the final announcement) time to reach everyone.
    std::this_thread::sleep_for(std::chrono::duration<double>(set.linger_s));
  }

  int run(const std::atomic<bool>& stop) {
    t0 = Clock::now();
    open();
    announce_match();
    const auto dt = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / set.tick_hz));
    auto next = Clock::now();
    auto last_tick = next;
    double last_announce = 0.0;
    bool stopped = false;
    while (!match.state.progress.over) {
      if (stop.load()) {
        stopped = true;
        break;
      }
      const double t = now_s();
      listen(t);
      if (phase == kenka_net_LOBBY) {
        if (!ready_to_start(t)) {
          say_waiting(t);
          if (t - last_announce > 1.0) pub.announce(phase), last_announce = t;
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          continue;
        }
        start();
        next = Clock::now();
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
    end(stopped);
    return 0;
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
  return impl_->report.stats();
}

}  // namespace kenka::server
