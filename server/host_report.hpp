// The host's report (issue #31): the statistics it gathers over the ticks (their periods, the
// steps' times, late and refined ticks) and, at the end, the summary: the result line (or
// object, with --json), its counters and each player's score.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "kenka/match.hpp"
#include "server/match_host.hpp"
#include "server/slot_table.hpp"

namespace kenka::server {

class Publisher;

class HostReport {
 public:
  using Clock = std::chrono::steady_clock;

  // A tick whose step ran from `s0` to `s1`, `s0` a period after `last_tick` (the tick before).
  void tick(Clock::time_point last_tick, Clock::time_point s0, Clock::time_point s1, bool refined);
  // A tick that ended more than a tick late.
  void late_tick() { ++stats_.late_ticks; }
  // Fills in the statistics and writes the summary to the log.
  void finish(bool stopped, const Match& match, const SlotTable& slots, const Publisher& pub, double snapshot_phase_s,
              const HostLog& log);
  const HostStats& stats() const { return stats_; }
  // The p50 and p99 of the last `n` ticks' periods and steps, in ms.
  void recent(std::size_t n, double& period_p50, double& period_p99, double& step_p50, double& step_p99) const;

 private:
  HostStats stats_;
  std::vector<double> periods_, steps_;
};

// The scores, as the end's event says them, the winner or a draw first: "alice wins: alice 3,
// bob 1" or "a draw: alice 0, bob 0", in at most 63 characters.
std::string result_text(const SlotTable& slots, const State& state);

}  // namespace kenka::server
