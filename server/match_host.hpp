// The authoritative match host (issue #5): owns the world, announces the match, admits players,
// steps the world at a fixed tick from the inputs that pass the gate, sends snapshots, events
// and each player's haptic feed, writes the replay as it goes and ends the match by its rules.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kenka/match.hpp"
#include "results/match_result.hpp"

namespace kenka::server {

struct HostSettings {
  std::string match_id;   // the name clients join by
  std::string arena_ref;  // as given (name or path), for the replay
  MatchConfig config;     // players = the slots; bots[i] non-empty for the host's own bots
  int tick_hz = 120;
  int snapshot_hz = 60;
  bool start_when_full = true;  // else start after `start_after_s`
  double start_after_s = 0.0;
  std::string record;  // replay file, or empty
  int domain = 0;
  int threads = 2;
  double budget_kbit_s = 256.0;  // per client: its snapshots and haptic feed (docs/protocol.md)
  bool pace_snapshots = true;    // send them at a steady point of the tick (send_pacer.hpp)
  double linger_s = 1.0;         // after the end, so that the last reliable samples get out
  int max_spectators = 32;       // spectators it admits at once (docs/protocol.md, "Trust")
  std::string secure_dir;        // secure mode: the host's identity folder (kenka certs issue)
  // kenka serve (issue #36):
  std::string label;                   // what players filter on (kenka list --label), announced
  bool own_kites = true;               // players may bring a kite of their own (kenka join --kite)
  std::vector<std::string> fill_bots;  // in-host bots that take the free slots, repeated as
  double fill_after_s = 0.0;           //   needed, this long after the announcement
  dds_entity_t participant = 0;        // one shared with other matches, not owned; 0: its own
  double tick_phase = -1.0;            // 0..1: where in the period its ticks fall; -1: anywhere
  bool wind_in_idle_time = false;      // with threads >= 2: the wind ahead in the cores' idle time
};

// The host's JSON lines: their fields in the order given.
using Json = nlohmann::ordered_json;

// One line of the host's log: `text` for a person, `json` (an object, or null for none) for
// --json, which the caller prints.
using HostLog = std::function<void(const std::string& text, const Json& json)>;

struct HostStats {
  std::uint64_t ticks = 0, late_ticks = 0, snapshots = 0, refined_ticks = 0;
  double tick_period_mean_ms = 0, tick_period_p99_ms = 0, step_mean_ms = 0, step_p99_ms = 0, step_max_ms = 0;
  std::uint64_t inputs_accepted = 0, inputs_rejected = 0, malformed = 0;
  std::uint64_t snapshot_payload_bytes = 0;
};

// What a running match says of itself, for kenka serve's /metrics: refreshed about once a
// second by the match's own thread, read by another.
struct LiveStats {
  std::string match_id, label, phase;         // phase: lobby, running, over or closing
  int slots = 0, players = 0, connected = 0;  // players: slots taken (bots too); connected: people
  std::uint64_t ticks = 0, late_ticks = 0;
  // Over the last 10 s of ticks.
  double tick_period_p50_ms = 0, tick_period_p99_ms = 0, step_p50_ms = 0, step_p99_ms = 0;
  std::uint64_t inputs_accepted = 0;
  std::vector<std::pair<std::string, std::uint64_t>> inputs_refused;  // by the gate's reason
  std::vector<std::uint64_t> bytes_to_player;                         // snapshots and feeds, by slot
  std::uint64_t public_bytes = 0;                                     // the spectators' stream
  std::int64_t refreshed_ms = 0;  // when, on the steady clock: a stuck tick loop stops refreshing
};

class MatchHost {
 public:
  MatchHost(HostSettings settings, const AeroTable& aero, HostLog log);
  ~MatchHost();
  MatchHost(const MatchHost&) = delete;
  MatchHost& operator=(const MatchHost&) = delete;
  // Runs until the match ends or `stop` is set (then announces that it is closing). Once `drain`
  // (where given) is set, it takes no new players, and a match still in its lobby closes; one
  // that runs plays on to its end. Returns the process exit code: 0 the match ran to its end
  // (or was stopped), 1 it failed.
  int run(const std::atomic<bool>& stop, const std::atomic<bool>* drain = nullptr);
  // Whether it ran to its rules' end (else it was stopped, or closed by a drain in its lobby).
  bool finished() const;
  // Safe from any thread while it runs.
  LiveStats live() const;
  const HostStats& stats() const;
  // After run: the finished match as the results store keeps it (issue #36); none where the
  // match was stopped before its end.
  std::optional<results::MatchResult> result() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace kenka::server
