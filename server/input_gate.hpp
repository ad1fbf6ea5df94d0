// What the host lets through from the input topic (issues #5 and #33, docs/protocol.md "Trust").
// A player's inputs count only from the participant that joined as that player, only with a
// MAC under the session key agreed at its join, and only with a serial above the last taken
// (a recorded sample sent again is refused); frames with NaN, values out of range, ticks long
// past or far ahead, and samples beyond the flood limit are dropped and counted, never
// applied. No DDS calls: the host feeds it the samples it takes.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "kenka/fight.hpp"
#include "protocol/kenka.h"
#include "protocol/keys.hpp"

namespace kenka::server {

struct GateCounters {
  std::uint64_t accepted_samples = 0, accepted_frames = 0;
  std::uint64_t unknown_player = 0, wrong_participant = 0, bad_mac = 0, replayed = 0, not_finite = 0, out_of_range = 0,
                stale = 0, future = 0, flood = 0;
  // Each reason a sample was refused, with its count, in one order (the host's result, /metrics).
  std::vector<std::pair<const char*, std::uint64_t>> by_reason() const {
    return {{"unknown_player", unknown_player},
            {"wrong_participant", wrong_participant},
            {"bad_mac", bad_mac},
            {"replayed", replayed},
            {"not_finite", not_finite},
            {"out_of_range", out_of_range},
            {"stale", stale},
            {"future", future},
            {"flood", flood}};
  }
  std::uint64_t rejected() const {
    return unknown_player + wrong_participant + bad_mac + replayed + not_finite + out_of_range + stale + future + flood;
  }
};

// What became of a sample: taken (at least one new frame) or not, and the first reason any of
// it was refused (nullptr when none was), for the host's log.
struct Offer {
  bool accepted = false;
  const char* refused = nullptr;
  explicit operator bool() const { return accepted; }
};

class InputGate {
 public:
  // `tick_hz`: the match tick. A client sends one sample a tick; the flood limit lets through
  // `flood_factor` times that (bursts after a stall) and drops the rest.
  InputGate(int players, int tick_hz, double flood_factor = 3.0);

  // Who may speak for `player`: the participant (its GUID as text) and the session key its
  // inputs are MACed under (the host's rx). Serials start again above 0.
  void bind(int player, const std::string& participant, const net::SessionKey& key);
  void unbind(int player);
  bool bound(int player) const;
  const std::string& participant_of(int player) const;

  // One sample from `participant`. `now_tick` is the tick about to be stepped and `now_s` the
  // host's clock (for the flood limit).
  Offer offer(const kenka_net_PlayerInput& sample, const std::string& participant, std::uint64_t now_tick,
              double now_s);

  // The input for `tick`: the newest accepted frame at or before it (a missed tick repeats the
  // last input, the hand held where it was); `age` is how many ticks old it is (-1: none yet).
  PlayerInput input_for(int player, std::uint64_t tick, int& age);
  // Drops frames older than `tick` that a newer one has replaced.
  void forget_before(std::uint64_t tick);

  const GateCounters& counters() const { return counters_; }
  std::uint64_t newest_tick(int player) const;

  // How far behind or ahead of the tick being stepped a frame may be.
  static constexpr std::uint64_t kStaleTicks = 120;  // a second at 120 Hz
  static constexpr std::uint64_t kFutureTicks = 120;

 private:
  struct Slot {
    std::string participant;
    net::SessionKey key{};
    std::uint64_t serial = 0;  // the last taken
    bool bound = false;
    std::map<std::uint64_t, PlayerInput> frames;  // by tick
    double bucket = 0.0, bucket_s = 0.0;
    std::int64_t newest = -1;
  };
  std::vector<Slot> slots_;
  net::Bytes scratch_;
  double rate_, burst_;
  GateCounters counters_;
};

}  // namespace kenka::server
