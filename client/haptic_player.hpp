// A player's hand on a force device (issue #6): the device, the force loop between it and the
// host's haptic feed, and how the stylus becomes the player's input: scaled by the reach, held
// within kWorkspaceClamp_m, its buttons the reel. `kenka join` and `kenka bot --device sim`
// play through it; haptics/README.md has the loop's design.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "client/force_loop.hpp"
#include "client/match_client.hpp"
#include "kenka/fight.hpp"
#include "kenka/haptics/device.hpp"

namespace kenka::haptics {
class SimDevice;
}

namespace kenka::client {

class BrowserDevice;

struct HapticSettings {
  // sim: a simulated Omni held by a virtual hand that the controller aims; phantom: a PHANTOM
  // through OpenHaptics; gamepad, keyboard: no force.
  std::string device = "sim";
  std::string hd_library;                  // phantom: "" for $KENKA_HD_LIBRARY or libHD.so
  std::string gamepad = "/dev/input/js0";  // gamepad: its joystick device
  int servo_priority = 80;                 // sim: the servo thread's SCHED_FIFO priority, 0 for none
  double force_scale = 0.012;              // beta_F: newtons at the stylus per newton of tension
  double reach = 1.0;                      // workspace metres per metre of stylus
  double reel_speed_m_s = 1.0;             // what the buttons reel: the first out, the second in
  bool legs_auto = true;                   // walk as the controller says (else stand)
  bool keep_log = false;                   // the force loop's log, one row a servo tick
};

class HapticPlayer {
 public:
  // Opens the device: before joining, so that a missing PHANTOM is said before a slot is taken.
  // Throws haptics::DeviceError when it cannot be opened, std::invalid_argument for a kind that
  // is none of the above.
  explicit HapticPlayer(const HapticSettings& settings);
  // Stops the device before the force loop it calls goes.
  ~HapticPlayer();
  HapticPlayer(const HapticPlayer&) = delete;
  HapticPlayer& operator=(const HapticPlayer&) = delete;

  // Once `client` has joined: the force loop set for this device and this match (the player's
  // workspace scale times the reach; the coupling for the device; feeds blended over a snapshot
  // interval; the safety stage for its continuous force), then the servo loop started. What
  // follows, but device(), is for after start().
  void start(const MatchClient& client);
  // After each poll (PlayHooks::on_update): a new haptic feed to the force loop, and the cut.
  void update(const MatchClient& client);
  // The input for `tick` from the stylus. `want` is the controller's: it aims the simulated
  // hand, and with legs_auto it walks.
  PlayerInput input(const PlayerInput& want, std::uint64_t tick);
  // Stops the servo loop; the force loop's figures with the device's servo statistics.
  ForceLoopSummary stop();

  const haptics::Device& device() const { return *device_; }
  // The browser device, where it is that one (the player's view feeds it the page's controls).
  BrowserDevice* browser() const { return browser_; }
  const ForceLoopSettings& loop_settings() const { return loop_settings_; }
  const ForceLoop& loop() const { return *loop_; }
  // Each feed's time from the host's write to this client's take (ms).
  const std::vector<double>& feed_transit_ms() const { return transit_ms_; }

 private:
  double now_s() const;

  HapticSettings set_;
  std::unique_ptr<haptics::Device> device_;
  haptics::SimDevice* sim_ = nullptr;  // the device, where it is the simulated one
  BrowserDevice* browser_ = nullptr;   // the device, where it is the browser
  ForceLoopSettings loop_settings_;
  std::unique_ptr<ForceLoop> loop_;
  bool started_ = false;
  double t0_s_ = 0.0;  // the force loop's clock starts at start()
  std::uint64_t feeds_seen_ = 0;
  bool cut_told_ = false;
  std::vector<double> transit_ms_;
};

}  // namespace kenka::client
