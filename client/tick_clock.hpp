// The host's tick schedule as a client sees it (issue #5): when each of the host's ticks begins,
// on this client's clock, from the snapshots' arrivals, so that an input can be sent a chosen
// lead before the tick that takes it.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>

namespace kenka::client {

class TickClock {
 public:
  using Clock = std::chrono::steady_clock;
  // How many of the newest snapshots the estimate keeps.
  static constexpr std::size_t kWindow = 32;

  explicit TickClock(double tick_hz = 120.0) : period_s_(1.0 / tick_hz) {}
  void set_tick_hz(double tick_hz) { period_s_ = 1.0 / tick_hz; }

  // A snapshot of `tick` came at `arrival`, written `sent_us` after the start of the host's work
  // on tick - 1 (the step that made it). The host's ticks keep a fixed period, so arrival less
  // sent_us less (tick - 1) periods is when its tick 0 began, plus the network's and this
  // client's delays, which only ever make it look later: the earliest of the last kWindow is
  // kept. A host that falls behind and starts its schedule again later is followed once the
  // window has passed (a quarter of a second at 120 snapshots a second): until then inputs go
  // early, not late. (A snapshot of tick 0, which no step made, counts as one of tick 1: only
  // where in the period the starts fall matters.)
  void add(Clock::time_point arrival, std::uint32_t sent_us, std::uint64_t tick);
  bool known() const { return !zero_.empty(); }

  // When the first of the host's ticks to begin after `now` begins, less `lead_s`; `now` where
  // no snapshot has come.
  Clock::time_point due(Clock::time_point now, double lead_s) const;
  // The host's tick whose work begins next after `now` (the one an input sent now is for); 0
  // where no snapshot has come.
  std::uint64_t next_tick(Clock::time_point now) const;

  // Whether an input sent for a tick reached the host before that tick began (a snapshot's
  // input_age says which input the host applied). Counted over windows of kLeadWindow_s: a
  // window with misses (a network or a machine slower than the lead allows) adds kLeadStep_s to
  // the lead for every kMissesPerStep of them, up to a tick; one without takes half a step off,
  // down to the lead asked for. A miss now and then, which costs its input a tick, is left be:
  // a longer lead would cost every input.
  void note_input(bool in_time, Clock::time_point now);
  // The lead to send by: `asked_s` and what the misses added.
  double lead_s(double asked_s) const { return asked_s + extra_s_; }
  // How many inputs missed their tick.
  std::uint64_t late_inputs() const { return late_; }
  static constexpr double kLeadStep_s = 0.5e-3;
  static constexpr double kLeadWindow_s = 1.0;
  static constexpr int kMissesPerStep = 2;

 private:
  Clock::time_point zero() const;  // the earliest of zero_ (which must not be empty)
  double period_s_;
  double extra_s_ = 0.0;
  std::uint64_t late_ = 0;
  Clock::time_point window_began_{};
  bool window_open_ = false;
  int window_misses_ = 0;
  std::deque<Clock::time_point> zero_;  // tick 0's start by each of the newest snapshots
};

}  // namespace kenka::client
