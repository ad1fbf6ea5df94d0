// The authoritative match host (issue #5): owns the world, announces the match, admits players,
// steps the world at a fixed tick from the inputs that pass the gate, sends snapshots, events
// and each player's haptic feed, writes the replay as it goes and ends the match by its rules.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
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

class MatchHost {
 public:
  MatchHost(HostSettings settings, const AeroTable& aero, HostLog log);
  ~MatchHost();
  MatchHost(const MatchHost&) = delete;
  MatchHost& operator=(const MatchHost&) = delete;
  // Runs until the match ends or `stop` is set (then announces that it is closing). Returns the
  // process exit code: 0 the match ran to its end (or was stopped), 1 it failed.
  int run(const std::atomic<bool>& stop);
  const HostStats& stats() const;
  // After run: the finished match as the results store keeps it (issue #36); none where the
  // match was stopped before its end.
  std::optional<results::MatchResult> result() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace kenka::server
