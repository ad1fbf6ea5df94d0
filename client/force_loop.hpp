// The client's force loop (issue #6): between the network, at the snapshot rate, and the device,
// at 1 kHz. The network thread hands it each haptic feed and each input it sent; the device's
// servo thread asks it, every tick, for the force to display: the line end's local model, then
// the safety stage. It keeps the newest stylus reading for the player's input and a log of what
// it displayed.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "client/line_end_model.hpp"
#include "kenka/haptics/device.hpp"
#include "kenka/haptics/force_safety.hpp"

namespace kenka::client {

struct ForceLoopSettings {
  LineFeel feel;
  haptics::SafetySettings safety;
  bool keep_log = false;  // one row a servo tick, for --force-log
};

// beta_F presets: the flier of the default hosted match (`kenka host`, the meadow) pulls about
// 50 N, which becomes 0.3 N (child), 0.6 N (adult) or 0.9 N (strong, at the Omni's continuous
// 0.88 N clamp in gusts) at the stylus.
bool force_preset(const std::string& name, double& force_scale);

// Coupling stiffness for a device: half Colgate's bound 2 b / T at 1 kHz, and no more than the
// maker's maximum stiffness.
double coupling_stiffness_for(const haptics::DeviceLimits& limits);

struct ForceLogRow {
  double t_s;
  std::uint64_t feed_tick;
  double feed_tension_n;  // the host's tension at the hand, as fed
  double force_n;         // magnitude displayed
  double wanted_n;        // magnitude the model asked, before the safety stage
};

struct ForceLoopSummary {
  haptics::ServoStats servo;
  haptics::SafetyCounts safety;
  double clamp_n = 0.0, force_scale = 0.0, coupling_stiffness_n_m = 0.0;
  std::uint64_t feeds = 0;
};

class ForceLoop {
 public:
  explicit ForceLoop(ForceLoopSettings s);

  // Network thread: the input sent for `tick` came from the stylus at `stylus_m`.
  void note_sent(std::uint64_t tick, const Vec3& stylus_m);
  // Network thread: a haptic feed (which reflects the input of `input_tick`) arrived at `now_s`.
  void on_feed(double tension_n, double stiffness_n_m, const Vec3& direction, std::uint64_t feed_tick,
               std::uint64_t input_tick, double now_s);
  // Network thread: this player's line is cut (or the kite is down and out): no more pull.
  void on_cut();
  // The servo loop is about to start: force output enabled (the soft start counts from here).
  void enable(double now_s);

  // Servo thread, every tick: the force to display for this reading at `now_s`.
  Vec3 servo(const haptics::DeviceReading& r, double now_s);

  haptics::DeviceReading latest() const;
  // The force displayed at the last servo tick.
  Vec3 displayed() const;
  ForceLoopSummary summary() const;
  // The log (call once the servo loop has stopped).
  const std::vector<ForceLogRow>& log() const { return log_; }

 private:
  ForceLoopSettings set_;
  mutable std::mutex mutex_;  // held for microseconds by either thread
  LineEndModel model_;
  haptics::ForceSafety safety_;
  haptics::DeviceReading latest_;
  struct Sent {
    std::uint64_t tick = ~0ull;
    Vec3 stylus_m = Vec3::Zero();
  };
  std::vector<Sent> sent_;  // a ring by tick
  double last_feed_s_ = -1.0, feed_tension_n_ = 0.0;
  std::uint64_t feed_tick_ = 0, feeds_ = 0;
  bool cut_ = false;
  std::vector<ForceLogRow> log_;
};

}  // namespace kenka::client
