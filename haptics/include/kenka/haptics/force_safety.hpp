// The last stage before the motors: whatever the force model asks, the device displays at most
// the clamp, changes by at most the rate limit each servo tick, starts softly, and falls to zero
// (within 100 ms) when the feed goes stale, the line is cut, or the model returns NaN.
#pragma once

#include <cstdint>

#include "kenka/math.hpp"

namespace kenka::haptics {

struct SafetySettings {
  double clamp_n = 0.88;            // the Omni's continuous force
  double rate_n_per_tick = 0.0352;  // the clamp in 25 ticks: from full to zero in 25 ms
  double soft_start_s = 1.0;        // the clamp ramps up from zero over this
  double stale_after_s = 0.06;      // no feed for this long: towards zero (3.6 snapshots at 60 Hz)
};
// For a device: the clamp its continuous force, the rate the clamp in 25 ticks.
SafetySettings safety_for(double max_continuous_force_n);

enum class Hazard : std::uint8_t { None, Stale, Cut, NotFinite };

struct SafetyCounts {
  std::uint64_t ticks = 0;
  std::uint64_t clamped = 0;                         // ticks the clamp cut the wanted force
  std::uint64_t rate_limited = 0;                    // ticks the rate limit held the change back
  std::uint64_t soft_start = 0;                      // ticks inside the soft start that lowered the force
  std::uint64_t stale = 0, cut = 0, not_finite = 0;  // ticks zeroed for each hazard
  double max_force_n = 0.0;                          // the largest force displayed
};

class ForceSafety {
 public:
  explicit ForceSafety(SafetySettings s = {}) : set_(s) {}
  // Force output enabled at `t_s` (the soft start counts from here).
  void enable(double t_s);
  // The force to display this tick, from the force wanted and what is wrong, if anything.
  Vec3 filter(const Vec3& wanted_n, double t_s, Hazard hazard);
  const SafetyCounts& counts() const { return counts_; }
  const SafetySettings& settings() const { return set_; }
  const Vec3& last() const { return last_; }

 private:
  SafetySettings set_;
  SafetyCounts counts_;
  Vec3 last_ = Vec3::Zero();
  double enabled_at_s_ = 0.0;
  bool enabled_ = false;
};

}  // namespace kenka::haptics
