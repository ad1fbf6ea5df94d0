// A client's game loop: at the match's tick rate, take what the host sent, let the controller
// (a bot, or the simulated device) choose the player's input from the local world, and send it
// for the tick the host is about to step. Ends with the match, when the host goes, or on `stop`.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "match_client.hpp"

namespace kenka::net {

using Controller = std::function<PlayerInput(const Model& model, const State& state, int player)>;

struct PlaySummary {
  std::string why_over;
  std::uint64_t snapshots = 0, rejected_snapshots = 0, inputs_sent = 0, events = 0;
  double seconds = 0.0;
  double latency_p50_ms = 0.0, latency_p99_ms = 0.0, latency_max_ms = 0.0;
  double snapshot_bytes_per_s = 0.0;
  double final_score = 0.0;
  bool kite_down = false;
};

// `on_event` is told each match event in order; `on_second` once a second while running.
PlaySummary play(MatchClient& client, const Controller& controller, const std::atomic<bool>& stop,
                 const std::function<void(const ClientEvent&)>& on_event,
                 const std::function<void(const MatchClient&)>& on_second, double leave_after_s = 0.0);

}  // namespace kenka::net
