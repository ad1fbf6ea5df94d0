// A client's game loop: at the match's tick rate, take what the host sent, let the controller
// (a bot, or the simulated device) choose the player's input from the local world, and send it
// for the tick the host is about to step. Ends with the match, when the host goes, or on `stop`.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "client/match_client.hpp"

namespace kenka::client {

// Chooses the input the client sends for `tick` (the tick the host is about to step).
using Controller = std::function<PlayerInput(const Model& model, const State& state, int player, std::uint64_t tick)>;

struct PlaySummary {
  std::string why_over;
  std::uint64_t snapshots = 0, rejected_snapshots = 0, inputs_sent = 0, events = 0;
  double seconds = 0.0;
  double latency_p50_ms = 0.0, latency_p99_ms = 0.0, latency_max_ms = 0.0;
  std::uint64_t late_inputs = 0;  // inputs that reached the host after their tick began
  double input_lead_ms = 0.0;     // the lead inputs went by at the end (--input-lead and misses)
  double snapshot_bytes_per_s = 0.0;
  double haptic_bytes_per_s = 0.0;
  double final_score = 0.0;
  bool kite_down = false;
};

struct PlayHooks {
  std::function<void(const ClientEvent&)> on_event;   // each match event, in order
  std::function<void(const MatchClient&)> on_second;  // once a second while running
  std::function<void(const MatchClient&)> on_update;  // after each poll (the force loop's feed)
};

PlaySummary play(MatchClient& client, const Controller& controller, const std::atomic<bool>& stop,
                 const PlayHooks& hooks, double leave_after_s = 0.0);

}  // namespace kenka::client
